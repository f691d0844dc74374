#pragma once

#include <optional>
#include <string>

#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/ScanSequence.hpp"

namespace dor {

// Where a frame pair comes from, as the front ends (dor, dor-gui) describe it.
struct InputSpec {
  std::string a, b;                              // point cloud files
  std::string kitti;                             // KITTI-style sequence folder (instead of a, b)
  std::shared_ptr<const ScanSequence> sequence;  // an opened sequence (a ROS bag), instead of a, b
  std::size_t index_a = 0, index_b = 1;          // scans of the sequence
  std::string pose_b_to_a;                       // text file with a 3x4 or 4x4 row-major matrix
  std::optional<Eigen::Vector3f> sensor_origin;  // m, overrides the frames' own origin
  // A rig file (SensorRig.hpp): the frames come from several sensors, each point judged from its
  // own. Not together with sensor_origin.
  std::string rig;
  std::string imu;                       // CSV of angular rate and velocity (see readImuCsv)
  std::optional<double> time_a, time_b;  // s, frame times for the IMU (default: times.txt)
  // Registration of B to A: Auto registers when no transform, pose or IMU is given (instead of
  // identity); Refine also refines a given one; Off never registers (the given transform, or
  // identity); Register registers from identity, ignoring a given transform; Identity takes
  // identity whatever is given (a stationary sensor).
  enum class Align { Auto, Refine, Off, Register, Identity } align = Align::Auto;
  // What a PCD VIEWPOINT means. Pose: the sensor's pose in a world frame both files share, the
  // points being in sensor coordinates (B-to-A follows from the two). Origin: the sensor's place
  // in the file's own coordinates (a cloud in a vehicle frame, the LiDAR 1.6 m up and 1.35 m
  // forward), which becomes that frame's sensor origin; B-to-A then comes from elsewhere.
  enum class Viewpoint { Pose, Origin } viewpoint = Viewpoint::Pose;
  std::size_t max_points = kDefaultMaxPoints;  // a larger frame is refused before it is read
};

// Reads both frames and works out the B-to-A transform: the pose file, else the IMU, else the sequence's
// poses, else both PCD VIEWPOINTs, else registration with `align` (or identity, with a warning,
// when registration is off). Points at (0, 0, 0) (no return) become NaN; they and non-finite
// points are counted in the pair's warnings. Throws std::runtime_error naming the file on bad
// input, an empty frame or one without usable points.
FramePair loadFramePair(const InputSpec& spec, const AlignParams& align = {});

}  // namespace dor
