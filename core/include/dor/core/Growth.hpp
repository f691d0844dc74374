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
// `tolerance`) or in its shadow. Works on clusters[first, end) of one frame; their labels in `out` follow.
void growDynamicClusters(std::vector<Cluster>& clusters, std::size_t first, const GrowthFrame& frame,
                         FrameLabels& out, float tolerance, const GrowthParams& params);

}  // namespace dor
