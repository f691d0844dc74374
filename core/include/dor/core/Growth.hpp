#pragma once

#include <Eigen/Core>
#include <vector>

#include "dor/core/Params.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/SensorRig.hpp"
#include "dor/core/Stages.hpp"

// Whole objects: what a removed cluster takes along.
namespace dor {

// One frame as growth reads it (A's coordinates). A point is in a cluster's shadow as its own
// sensor sees it.
struct GrowthFrame {
  const Cloud& cloud;
  const FrameSensors& sensors;
  const Indices& ground;
  const std::vector<Eigen::Vector4f>& planes;  // of the ground, in this cloud's coordinates
  const Indices& finite;
  const std::vector<ScanResolution>& resolution;  // per sensor
};

// A removed object goes whole. The kept clusters in its shadow as seen from the sensor go with
// it (a car's roof set back from its rear face, a truck's underside: growth.shadow_depth and
// shadow_above) unless their own registration holds them in place (a parked car behind a
// passing truck; a slice of one or two scan lines cannot tell), then the ground points standing
// growth.object_min_height above the plane in its footprint (wheels) and the noise points beside it (within
// `tolerance`) or in its shadow. Works on clusters[first, last) of one frame; their labels in `out` follow.
void growDynamicClusters(std::vector<Cluster>& clusters, std::size_t first, std::size_t last,
                         const GrowthFrame& frame, FrameLabels& out, float tolerance,
                         const GrowthParams& params);

// A cluster removed as moving, whose registration onto its match in the other frame found that
// motion (its motion cue votes moving) and aligned at least motion.min_aligned_share of its
// points, shows where the same object is in the other frame: a kept match is removed too when it
// was tracked, and neither its own registration holds it in place nor the other frame saw its
// points stay (its motion and vacated cues score no lower than -decision.ambiguity). An object
// seen from
// behind the place it left (a car following the ego) leaves nothing seen vacated in one frame,
// while the other frame sees the place it came to empty. Both frames' labels follow.
void removeWhereMoversWere(std::vector<Cluster>& clusters, FrameLabels& a, FrameLabels& b,
                           const DecisionParams& params);

}  // namespace dor
