#pragma once
// The decision stage's judging of clusters: each cluster decided on its evidence, and cut apart
// where its parts clearly disagree (a mover touching a wall, a hedge or a parked car). Internal
// to dor_core.

#include <array>
#include <vector>

#include "FrameStages.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/Tracking.hpp"

namespace dor {

// A decided cluster, with the first point of the cluster it was tracked onto (-1: none).
struct JudgedCluster {
  Cluster cluster;
  int partnerPoint = -1;
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();  // registered onto the other frame
};

// What the clusters of both frames are judged on, once the change stage is done.
struct JudgingInputs {
  const std::array<FrameStages, 2>& frames;
  // Per point of each frame's input: its evidence, and the evidence a place a tracked shift left
  // gives (see sweptEvidencePerPoint in Pipeline.cpp).
  const std::array<std::vector<Evidence>, 2>& evidence;
  const std::array<std::vector<Evidence>, 2>& sweptEvidence;
  const BackgroundMotion& background;
  double gap = 0;  // s, between the frames
  const PipelineParams& params;
};

// Every cluster of frame `f` (0: A, 1: B) decided, in cluster order; one whose parts disagree
// becomes its parts, each decided with a reason that says where it was cut from.
std::vector<JudgedCluster> judgeClusters(int f, const JudgingInputs& in);

}  // namespace dor
