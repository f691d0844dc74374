#include "dor/ui/GroundTruth.hpp"

#include <filesystem>
#include <stdexcept>

#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"

namespace dor::ui {
namespace fs = std::filesystem;

std::optional<std::string> labelFileBeside(const std::string& scan) {
  const fs::path p(scan);
  if (p.parent_path().filename() != "velodyne") return std::nullopt;
  const fs::path label = p.parent_path().parent_path() / "labels" / (p.stem().string() + ".label");
  std::error_code ec;
  if (!fs::is_regular_file(label, ec)) return std::nullopt;
  return label.string();
}

std::vector<std::uint32_t> readFrameTruth(const std::string& path, const dor::Frame& frame) {
  auto labels = dor::readSemanticKittiLabels(path);
  if (labels.size() != frame.size())
    throw std::runtime_error(path + ": " + std::to_string(labels.size()) + " labels for a frame of " +
                             std::to_string(frame.size()) + " points (" + frame.source + ")");
  return labels;
}

TruthScore scoreAgainstTruth(const dor::PipelineResult& result, const GroundTruth& truth) {
  TruthScore score;
  if (!truth.a.empty() && truth.a.size() == result.a.labels.size())
    score.a = dor::evaluate(result.a.labels, truth.a);
  if (!truth.b.empty() && truth.b.size() == result.b.labels.size())
    score.b = dor::evaluate(result.b.labels, truth.b);
  return score;
}

}  // namespace dor::ui
