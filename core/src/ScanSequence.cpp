#include "dor/core/ScanSequence.hpp"

#include <filesystem>

#include "dor/core/Kitti.hpp"
#include "dor/core/PointCloudIO.hpp"

namespace dor {
namespace {

class KittiScans final : public ScanSequence {
 public:
  explicit KittiScans(KittiSequence sequence) : sequence_(std::move(sequence)) {}

  std::size_t size() const override { return sequence_.size(); }
  std::string scanName(std::size_t i) const override {
    return std::filesystem::path(sequence_.scanPath(i)).stem().string();
  }
  Frame read(std::size_t i, std::size_t maxPoints) const override {
    Frame frame = readKittiBin(sequence_.scanPath(i), maxPoints);
    frame.timestamp = time(i);
    return frame;
  }
  std::optional<Eigen::Matrix4d> pose(std::size_t i) const override {
    if (!sequence_.hasPoses()) return std::nullopt;
    return sequence_.lidarPoses.at(i);
  }
  std::optional<double> time(std::size_t i) const override {
    if (i >= sequence_.times.size()) return std::nullopt;
    return sequence_.times[i];
  }
  std::optional<std::vector<std::uint32_t>> groundTruth(std::size_t i) const override {
    const auto path = sequence_.labelPath(i);
    if (!path) return std::nullopt;
    return readSemanticKittiLabels(*path);
  }
  std::string source() const override { return sequence_.dir; }

 private:
  KittiSequence sequence_;
};

}  // namespace

std::shared_ptr<const ScanSequence> openKittiScans(const std::string& dir) {
  return std::make_shared<KittiScans>(openKittiSequence(dir));
}

}  // namespace dor
