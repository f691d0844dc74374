#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace dor {

// Every pipeline parameter, grouped by stage. Each stage receives only its own group.
// Units and valid ranges are given next to each field; PipelineParams::validate() checks them.

struct OutlierParams {
  bool enabled = true;
  int k = 16;               // neighbours for the mean distance, [1, 200]
  double stddev_mul = 3.0;  // points beyond mean + mul * stddev are noise, [0.1, 20]
};

// The ground: the largest plane whose points lie mostly below every sensor (see removeGround).
struct GroundParams {
  bool enabled = true;
  double distance_threshold = 0.20;  // m, inlier distance to the plane, [0.01, 2]
  int max_iterations = 300;          // RANSAC iterations per plane, [1, 100000]
  int max_planes = 1;                // planes removed one after another, [0, 20]
  int min_plane_points = 2000;       // a smaller plane is not removed, [3, 1e7]
  bool horizontal_only = true;       // only planes near-perpendicular to the up axis (keeps walls)
  double max_tilt_deg = 12.0;        // deg, allowed angle between plane normal and up, [0, 90]
  // m, RANSAC samples the lowest point of each cell this wide across the up axis: mostly ground
  // wherever it was seen (a car's underside or a kerb fills few cells), [0.05, 20]
  double seed_cell = 1.0;
};

struct ClusterParams {
  double tolerance = 0.5;   // m, neighbour distance within a cluster, [0.01, 10]
  int min_size = 10;        // points, smaller clusters are noise, [1, 1e7]
  int max_size = 10000000;  // points, [1, 1e7]; must be >= min_size (a truck alongside has 50,000)
  // m, [0, 10], below `tolerance`; 0: off, clusters are judged whole. A cluster is also cut at
  // this finer distance, and judged in those parts where they disagree clearly (a car passing
  // 0.3 m from a wall or a parked car is one cluster at `tolerance`). Used with the visibility
  // mode only.
  double split_tolerance = 0.2;
};

// Change detection between the frames. Points nearer than min_range or beyond max_range are
// not judged, in either mode.
struct OctreeParams {            // the paper's: a point is vacated when its leaf is empty in the other frame
  double resolution = 0.3;       // m, leaf size, [0.01, 10]
  bool neighbour_voxels = true;  // a leaf counts as occupied when a neighbour is
};

struct VisibilityParams {  // a point without a counterpart is looked up in the other frame's range image
  bool enabled = true;     // off: the paper's octree leaf occupancy alone
  double match_tolerance = 0.3;  // m, a point with a counterpart this near is matched, [0.01, 5]
  // The sensor's resolution: range image cell width and height (uniform rows). 0: estimated from
  // each frame (its beams as rows), see ScanResolution.
  double image_azimuth_deg = 0;    // deg, [0, 5]
  double image_elevation_deg = 0;  // deg, [0, 5]
  // cells searched around a ray in each direction (of their returns, those whose rays pass
  // within match_tolerance of the point in elevation), [0, 10]
  int image_window = 1;
  double margin = 0.3;          // m, a return this much farther means "seen through", [0, 10]
  double margin_per_m = 0.003;  // m per m of range added to the margin, [0, 1]
};

struct TrackingParams {      // each cluster registered onto its partner in the other frame
  double max_speed = 40.0;   // m/s, farther clusters are not the same object, [0, 200]
  double default_gap = 0.1;  // s, time between the frames when they carry no timestamps, [0.001, 10]
  int min_points = 16;       // points, smaller clusters are not tracked, [1, 1e7]
  // points, smaller parts of a cluster (cut at cluster.split_tolerance) are not tracked: a part
  // seen moving cuts its cluster apart, and few points of a parked car's part register onto the
  // moving car beside it, [1, 1e7]
  int min_part_points = 20;
  double max_extent = 15;  // m, larger clusters (facades) are not tracked, [0, 1000]
  // m, a cluster thinner than this (spread across its main horizontal axis) is a face: its
  // motion along itself counts only as far as the points it left behind confirm it, [0, 10]
  double min_thickness = 0.1;
  // The registration of a cluster onto its partner (see registerCluster).
  int registration_points = 64;  // points, the even sample registered, [4, 10000]
  double registration_gate =
      1.0;                // m, correspondence distance of the first iterations (then 0.4 of it), [0.05, 10]
  double min_gain = 0.1;  // share of points a shift must align beyond no shift, [0, 1]
  double min_inlier_distance =
      0.15;                   // m, a point aligns within this, or the line spacing at its range, [0.01, 2]
  double max_size_ratio = 4;  // a partner has between 1/ratio and ratio times the points, [1, 100]
  // When the static background moved as a whole (an error of the B-to-A transform), B is judged
  // through the transform corrected from it (visibility evidence only): its height and tilt from
  // the ground both frames saw, its motion in the ground plane from the tracked clusters.
  bool correct_transform = true;
  double ground_cell = 1.0;  // m, cells in which both frames' ground heights are compared, [0.1, 20]
};

struct ChangeParams {
  double min_range = 2.5;  // m, nearer points are the vehicle itself and not judged, [0, 100]
  double max_range = 0.0;  // m, points beyond are not judged (0: no limit), [0, 1000]
  OctreeParams octree;
  VisibilityParams visibility;
  TrackingParams tracking;
};

// The per-cluster decision.
struct EvidenceParams {             // what the other frame saw where the cluster's points are
  double vacated_share = 0.5;       // share of a cluster's observed points that the other frame
                                    // left empty at which it is dynamic, [0, 1]
  double min_observed_share = 0.3;  // share of a cluster's points observed by the other frame
                                    // (matched or vacated) from which the vacated share counts
                                    // fully (from half of it, partly), [0, 1]
  int min_cluster_points = 10;      // points, smaller clusters are never removed, [1, 1e7]
};

// A tracked cluster that moved is dynamic even when its surface slides along itself (a long
// truck passing) and so leaves little space vacated.
struct MotionParams {
  bool enabled = true;
  double moving_speed = 0.8;  // m/s, registered speed from which a cluster moves, [0, 100]
  // ...and its shift (against the static background's) must be this many times the median
  // distance of all tracked clusters' shifts from the background's, [0, 100].
  double noise_factor = 3.0;
  // Share of points aligned by the registration from which the tracked motion counts fully (it
  // fades out over the 25 points below), [0.25, 1]
  double min_aligned_share = 0.85;
  // Speed classes, from the cluster's registered translation between the frames.
  double stationary_speed = 1.0;  // m/s, below: stationary, [0, 100]
  double fast_speed = 8.0;        // m/s, from here: fast-moving (between: slow-moving), [0, 100]
};

// A removed cluster takes along the ground points inside its footprint that stand this high above
// the plane (wheels, underside) and the noise points within the cluster tolerance. It also takes
// the kept clusters hidden in its shadow that their own registration does not hold in place:
// seen from the sensor within its azimuths, at most `shadow_depth` behind its farthest point and
// `shadow_above` over its top (the roof or the far end of a car whose near face was removed, a
// truck's underside).
struct GrowthParams {
  bool enabled = true;
  double object_min_height = 0.04;  // m, [0, 2]
  double shadow_depth = 2.0;        // m, [0, 20]
  double shadow_above = 0.7;        // m, [0, 5]
};

// Each cue (vacated share, tracked motion, swept points) votes from -1 (static) to +1 (dynamic)
// with a weight for how much it can tell; a cluster whose summed score is above zero is removed.
struct DecisionParams {
  EvidenceParams evidence;
  MotionParams motion;
  GrowthParams growth;
  // A cluster is marked ambiguous when its score is within this of zero (or its strongest cues
  // disagree), [0, 3]
  double ambiguity = 0.25;
};

// Registration of B to A (robust point-to-plane ICP, see alignFrames), when the input asks for it.
struct AlignParams {
  // Coarse-to-fine schedule: level l (0 = coarsest) uses voxel * 2^(levels-1-l) and
  // max_correspondence * 2^(levels-1-l).
  double voxel = 0.5;                  // m, finest voxel size, [0.05, 10]
  int levels = 3;                      // coarse-to-fine levels, [1, 5]
  int max_iterations = 30;             // Gauss-Newton iterations per level, [1, 1000]
  double max_correspondence = 1.0;     // m, finest-level correspondence distance, [0.01, 50]
  double kernel_share = 0.3;           // Geman-McClure scale, share of the correspondence distance, [0.01, 1]
  double convergence_rotation = 1e-5;  // rad, an update below this and ..., [1e-9, 0.1]
  double convergence_translation = 1e-4;  // m, ... this ends a level, [1e-9, 1]
  // Ground: one near-horizontal RANSAC plane, removed from both clouds before registering.
  bool remove_ground = true;
  double ground_threshold = 0.25;   // m, inlier distance to the plane, [0.01, 2]
  double ground_max_tilt_deg = 10;  // deg, between the plane normal and the sensor's z axis, [0, 90]
  // Quality: a result below min_fitness or above max_rmse carries a warning.
  double min_fitness = 0.5;  // share of B points with a correspondence, [0, 1]
  double max_rmse = 0.2;     // m, point-to-plane residual, [0.001, 10]

  std::vector<std::string> validate() const;  // "align.<key> ..." per bad field, empty when valid
};

struct PipelineParams {
  OutlierParams outliers;
  GroundParams ground;
  ClusterParams cluster;
  ChangeParams change;
  DecisionParams decision;
  AlignParams align;       // registration of B to A, when the input asks for it
  bool keep_noise = true;  // noise points stay in the static scene

  // Readable messages, one per problem, naming the key ("cluster.min_size ..."); empty when valid.
  std::vector<std::string> validate() const;
};

// JSON mirrors the struct: {"outliers": {"k": 16, ...}, "change": {"visibility": {...}, ...}, ...,
// "keep_noise": true}. Keys are written "group.key" or "group.subgroup.key" elsewhere.
nlohmann::json toJson(const PipelineParams& params);
// Starts from `base` and overrides the keys present. Throws std::invalid_argument naming the key
// for unknown keys, wrong types and values out of range.
PipelineParams paramsFromJson(const nlohmann::json& json, const PipelineParams& base = {});
// The file's keys over `base` (a preset); throws std::runtime_error "<path>: <problem>".
PipelineParams loadParamsFile(const std::string& path, const PipelineParams& base = {});

// A flat description of every numeric parameter ("group.key"), for front ends that list them.
struct ParamInfo {
  std::string key;  // "cluster.tolerance"
  enum class Type { Bool, Int, Double } type;
  double min, max;
  std::string unit;
};
const std::vector<ParamInfo>& paramInfos();
double getParam(const PipelineParams& params, const std::string& key);
// Keys that do not affect the result with these parameters: the octree's when visibility
// evidence is on.
std::vector<std::string> unusedParams(const PipelineParams& params);
void setParam(PipelineParams& params, const std::string& key, double value);

}  // namespace dor
