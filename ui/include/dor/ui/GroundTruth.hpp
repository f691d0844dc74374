#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dor/core/Evaluation.hpp"

namespace dor {
struct FramePair;
struct PipelineResult;
}  // namespace dor

namespace dor::ui {

// SemanticKITTI labels of the frames (one uint32 per ORIGINAL point), empty when unknown.
struct GroundTruth {
  std::vector<std::uint32_t> a, b;
  std::string source_a, source_b;
  bool any() const { return !a.empty() || !b.empty(); }
  const std::vector<std::uint32_t>& of(int frame) const { return frame == 0 ? a : b; }
};

// The label file of a scan by the KITTI layout, SEQ/velodyne/000007.bin ->
// SEQ/labels/000007.label, when it exists.
std::optional<std::string> labelFileBeside(const std::string& scan);
// Reads one frame's label file; throws std::runtime_error naming the file when it does not
// hold one label per point of `frame`.
std::vector<std::uint32_t> readFrameTruth(const std::string& path, const dor::Frame& frame);

// The shown result scored against the truth of each frame that has one (dor::evaluate).
struct TruthScore {
  std::optional<dor::Evaluation> a, b;
};
TruthScore scoreAgainstTruth(const dor::PipelineResult& result, const GroundTruth& truth);

}  // namespace dor::ui
