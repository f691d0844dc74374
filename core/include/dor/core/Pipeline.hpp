#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dor/core/Decision.hpp"
#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/Progress.hpp"
#include "dor/core/ScanResolution.hpp"

namespace dor {

enum class PointLabel : std::uint8_t { Static = 0, Ground = 1, Noise = 2, Dynamic = 3 };
const char* labelName(PointLabel label);

enum class MotionClass { Unknown, Stationary, SlowMoving, FastMoving };
const char* motionClassName(MotionClass motion);

// Two frames and the transform that brings B into A's frame.
struct FramePair {
  Frame a, b;
  Eigen::Matrix4d b_to_a = Eigen::Matrix4d::Identity();
  std::vector<std::string> warnings;  // from assembling the pair (e.g. identity transform used)
  struct Provenance {
    std::string source;  // "pose file", "sequence poses", "IMU", "PCD viewpoints", "registration", ...
    bool registered = false;
    double fitness = 0, rmse = 0;  // of the registration, when it ran (share, m)
  } transform;
};

struct Cluster {
  int id = -1;               // unique over both frames
  int frame = 0;             // 0: A, 1: B
  std::vector<int> indices;  // ORIGINAL point indices in that frame's input
  // Ground and noise points removed along with it (wheels, stray points), with their label
  // before; a hand override back to "keep" gives them that label again.
  std::vector<std::pair<int, PointLabel>> taken_along;
  int part_of = -1;  // id of the removed cluster whose shadow it was taken in, -1 for none
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  // m, in A's frame
  Eigen::Vector3f min = Eigen::Vector3f::Zero(), max = Eigen::Vector3f::Zero();
  float range = 0;  // m, centroid distance from A's sensor origin
  // Evidence from the other frame, in points (see dor::Evidence): observed = matched + vacated.
  int observed = 0;           // the other frame observed them: matched or vacated
  int vacated = 0;            // of those, the other frame saw through where they are
  int occluded = 0;           // hidden behind something nearer in the other frame
  int unobserved = 0;         // outside what the other frame saw
  double vacated_share = 0;   // vacated / observed
  double observed_share = 0;  // observed / points
  // Motion between the frames: its registration onto the matching cluster of the other frame.
  int match = -1;  // id of that cluster, -1 when none was found
  // m, from t1 to t2, in A's frame, relative to the static background (see background_shift)
  Eigen::Vector3f displacement = Eigen::Vector3f::Zero();
  double speed = 0;          // m/s
  double aligned_share = 0;  // share of its points the registration onto the match aligned, [0, 1]
  MotionClass motion = MotionClass::Unknown;
  // The decision (see decideCluster): removed or kept, whether its cues disagreed, its score, each
  // cue, the rule that decided and the reason in words.
  bool dynamic = false;
  bool ambiguous = false;
  double score = 0;
  std::vector<Cue> cues;
  std::string rule;
  std::string reason;
};

struct FrameLabels {
  std::vector<std::uint8_t> labels;  // PointLabel per ORIGINAL point
  std::vector<int> cluster;          // cluster id per ORIGINAL point, -1 for none
};

struct StageStats {
  std::string name;
  double ms = 0;
  std::size_t points_a = 0, points_b = 0;  // points left after the stage
};

struct PipelineResult {
  FrameLabels a, b;
  std::vector<Cluster> clusters;
  std::vector<StageStats> stages;
  std::vector<std::string> warnings;
  // The transform B was judged through: the pair's, corrected from the static background when
  // that moved as a whole (transform_correction, applied to B's points in A's frame).
  Eigen::Matrix4d b_to_a = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d transform_correction = Eigen::Matrix4d::Identity();
  Cloud::Ptr b_in_a;  // every point of B, motion-compensated into A's frame, original order
  // m, how the static background appears to move from A to B (the median shift of the clusters
  // tracked between the frames): near zero when B-to-A is right.
  Eigen::Vector2f background_shift = Eigen::Vector2f::Zero();
  std::array<ScanResolution, 2>
      resolution;  // of A and B (a rig's first sensor), as the change stage used them
  std::array<std::vector<ScanResolution>, 2> sensor_resolution;  // of each sensor of A and of B

  std::size_t count(const FrameLabels& f, PointLabel label) const;
  // The static scene of A (every non-dynamic point, noise unless keep_noise is off) and the rest.
  Cloud::Ptr staticScene(const Frame& a, bool keepNoise) const;
  Cloud::Ptr removedPoints(const Frame& a, bool keepNoise) const;
};

// The one entry point: a frame pair and parameters in, a result out. Throws
// std::invalid_argument when the parameters do not validate.
PipelineResult runPipeline(const FramePair& pair, const PipelineParams& params,
                           ProgressObserver* progress = nullptr);

// The same pipeline, keeping each stage's output so that a parameter change recomputes only
// the stages downstream of it (used by the GUI for live tuning).
class IncrementalPipeline {
 public:
  static constexpr std::array<const char*, 6> kStages = {"motion",   "outliers", "ground",
                                                         "clusters", "change",   "decision"};
  explicit IncrementalPipeline(std::shared_ptr<const FramePair> pair);
  ~IncrementalPipeline();
  IncrementalPipeline(IncrementalPipeline&&) noexcept;
  IncrementalPipeline& operator=(IncrementalPipeline&&) noexcept;

  PipelineResult run(const PipelineParams& params, ProgressObserver* progress = nullptr);
  // Stages the last run() recomputed, in order.
  const std::vector<std::string>& lastRecomputed() const;
  const FramePair& pair() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace dor
