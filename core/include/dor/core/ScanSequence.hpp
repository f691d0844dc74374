#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/PointCloudIO.hpp"

namespace dor {

// An ordered run of scans from one sensor, with each scan's pose and time where the source has
// them: a KITTI-style folder here, a ROS bag topic in dor_bag. Scans are addressed by index.
class ScanSequence {
 public:
  virtual ~ScanSequence() = default;
  virtual std::size_t size() const = 0;
  // A name unique within the sequence, usable as a file stem ("000042").
  virtual std::string scanName(std::size_t i) const = 0;
  // Safe to call from several threads at once. Throws std::runtime_error naming the source, also
  // for a scan of more than `maxPoints` points.
  Frame readScan(std::size_t i, std::size_t maxPoints = kDefaultMaxPoints) const {
    return read(i, maxPoints);
  }
  // The sensor's pose in a world frame all scans share, when the source has one for scan i; an
  // error naming the scan when the source's pose is no rigid motion.
  virtual std::optional<Eigen::Matrix4d> pose(std::size_t i) const = 0;
  virtual std::optional<double> time(std::size_t i) const = 0;  // s
  // SemanticKITTI labels of scan i, when the source has ground truth for it.
  virtual std::optional<std::vector<std::uint32_t>> groundTruth(std::size_t /*i*/) const { return {}; }
  // The folder or file it reads, for messages.
  virtual std::string source() const = 0;

 protected:
  virtual Frame read(std::size_t i, std::size_t maxPoints) const = 0;
};

// A KITTI odometry folder (see openKittiSequence): scans named by their file stem, poses from
// poses.txt and calib.txt, times from times.txt, ground truth from labels/.
std::shared_ptr<const ScanSequence> openKittiScans(const std::string& dir);

}  // namespace dor
