#include "dor/core/Inputs.hpp"

#include <Eigen/LU>
#include <stdexcept>

#include "dor/core/Kitti.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Transforms.hpp"

namespace dor {

FramePair loadFramePair(const InputSpec& spec) {
  FramePair pair;
  std::optional<KittiSequence> sequence;
  if (!spec.kitti.empty()) {
    if (!spec.a.empty() || !spec.b.empty())
      throw std::runtime_error("give either a sequence folder or two files, not both");
    sequence = openKittiSequence(spec.kitti);
    pair.a = readKittiBin(sequence->scanPath(spec.index_a));
    pair.b = readKittiBin(sequence->scanPath(spec.index_b));
    if (sequence->times.size() > std::max(spec.index_a, spec.index_b)) {
      pair.a.timestamp = sequence->times[spec.index_a];
      pair.b.timestamp = sequence->times[spec.index_b];
    }
  } else {
    if (spec.a.empty() || spec.b.empty()) throw std::runtime_error("two input frames are needed (A and B)");
    pair.a = readFrame(spec.a);
    pair.b = readFrame(spec.b);
  }
  if (spec.sensor_origin) pair.a.sensor_origin = pair.b.sensor_origin = *spec.sensor_origin;

  if (!spec.pose_b_to_a.empty()) {
    pair.b_to_a = readMatrixFile(spec.pose_b_to_a);
  } else if (sequence && sequence->hasPoses()) {
    pair.b_to_a = sequence->transform(spec.index_a, spec.index_b);
  } else if (pair.a.viewpoint && pair.b.viewpoint) {
    pair.b_to_a = pair.a.viewpoint->inverse() * *pair.b.viewpoint;
    // The VIEWPOINT poses already place each cloud; its sensor sits at the pose's origin.
  } else {
    pair.warnings.push_back(
        "no transform given (pose file, sequence poses or PCD VIEWPOINTs): identity used, as for a "
        "stationary sensor");
  }
  return pair;
}

}  // namespace dor
