#pragma once
// The pipeline's per-frame state, shared by its orchestration (Pipeline.cpp) and the judging of
// its clusters (ClusterJudging.cpp). Internal to dor_core.

#include <memory>
#include <vector>

#include "dor/core/PointIndex.hpp"
#include "dor/core/RangeImage.hpp"
#include "dor/core/ScanResolution.hpp"
#include "dor/core/SensorRig.hpp"
#include "dor/core/Stages.hpp"
#include "dor/core/Tracking.hpp"

namespace dor {

struct FrameStages {
  Cloud::Ptr cloud;  // in A's frame
  Eigen::Vector3f origin =
      Eigen::Vector3f::Zero();            // the frame's reference point (a rig's: between its sensors)
  FrameSensors sensors;                   // each sensor's origin, each point's sensor
  std::vector<ScanResolution> estimated;  // per sensor, from its own points
  Indices finite;
  OutlierResult outliers;
  GroundResult ground;
  std::vector<Indices> clusters;
  // The change stage's view: the cloud, sensors and ground planes after the correction of the
  // B-to-A transform from the static background (the same as above for A, or without one).
  Cloud::Ptr judged;
  FrameSensors judgedSensors;
  std::vector<Eigen::Vector4f> judgedPlanes;
  std::vector<ScanResolution> resolution;  // per sensor, what the change stage used (estimate or parameters)
  std::shared_ptr<const SensorImages> image;  // of `judged`'s returns: what the other frame is judged against
  std::vector<char> matched;       // per point of `ground.rest`: the other frame has one within the tolerance
  std::vector<Evidence> evidence;  // per point of `ground.rest`, by position
  std::shared_ptr<const PointIndex> restIndex;  // of `judged`'s `ground.rest`: nearest-point questions
  std::vector<ClusterTrack> tracks;             // per cluster
  // The clusters cut at cluster.split_tolerance (none when it is 0), and their tracks.
  std::vector<Indices> parts;
  std::vector<ClusterTrack> partTracks;
};

// One frame's clusters at one scale (whole clusters or their parts) with their tracks.
struct ClusterSet {
  const FrameStages& frame;
  const std::vector<Indices>& clusters;
  const std::vector<ClusterTrack>& tracks;
  int min_points;  // tracked from this many points: tracking.min_points, or min_part_points for parts
  const std::vector<int>& clusterOf;  // the cluster of each point of frame.judged, -1: none
};

}  // namespace dor
