#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "../sim/SimTestUtil.hpp"

namespace dor::test {

// A cleaned sequence's JSON without its times ("ms", "total_ms"), which differ run to run.
inline void dropTimes(nlohmann::json& json) {
  if (json.is_object()) {
    json.erase("ms");
    json.erase("total_ms");
  }
  if (json.is_structured())
    for (auto& child : json) dropTimes(child);
}

// Every file of a cleaned sequence's folder by relative path, JSON files without their times.
inline std::map<std::string, std::string> cleanOutputs(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string bytes = sim::test::readBytes(entry.path());
    if (entry.path().extension() == ".json") {
      auto json = nlohmann::json::parse(bytes);
      dropTimes(json);
      bytes = json.dump();
    }
    files[std::filesystem::relative(entry.path(), dir).string()] = bytes;
  }
  return files;
}

}  // namespace dor::test
