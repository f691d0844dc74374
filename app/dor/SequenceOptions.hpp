#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "dor/core/ScanSequence.hpp"

// A sequence of scans on the command line: --kitti DIR, or --bag FILE --topic T [--pose-topic P].
struct SequenceOptions {
  std::string kitti, bag, topic, poseTopic;

  void addKittiOption(CLI::App& app);
  void addBagOptions(CLI::App& app);
  bool given() const { return !kitti.empty() || !bag.empty(); }
  // Throws std::runtime_error on a bad combination or input.
  std::shared_ptr<const dor::ScanSequence> open() const;
  // What open() needs, with absolute paths, as clean.json keeps it; and back.
  nlohmann::json toJson() const;
  static SequenceOptions fromJson(const nlohmann::json& json);
};
