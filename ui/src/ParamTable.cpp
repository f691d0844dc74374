#include "dor/ui/ParamTable.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace dor::ui {
namespace {

struct Entry {
  const char* label;
  double min, max, step;
  int decimals;
  bool logScale;
  const char* tooltip;
};

const std::map<std::string, Entry>& table() {
  static const std::map<std::string, Entry> entries = {
      {"outliers.enabled", {"enabled", 0, 1, 1, 0, false, "Statistical outlier removal on or off"}},
      {"outliers.k", {"k (neighbours)", 1, 64, 1, 0, false, "Neighbours for the mean distance"}},
      {"outliers.stddev_mul",
       {"stddev multiplier", 0.5, 10, 0.1, 1, false, "Points beyond mean + mul * stddev are noise"}},
      {"ground.enabled", {"enabled", 0, 1, 1, 0, false, "RANSAC ground removal on or off"}},
      {"ground.distance_threshold",
       {"distance threshold", 0.02, 1.0, 0.01, 2, false, "Inlier distance to the ground plane"}},
      {"ground.max_iterations", {"iterations", 10, 5000, 10, 0, true, "RANSAC iterations per plane"}},
      {"ground.seed_cell",
       {"seed cell", 0.1, 5, 0.1, 1, false, "RANSAC samples the lowest point of each cell this wide"}},
      {"ground.max_planes", {"planes", 0, 6, 1, 0, false, "Planes removed one after another"}},
      {"ground.min_plane_points",
       {"min plane points", 50, 100000, 50, 0, true, "A smaller plane is not removed"}},
      {"ground.horizontal_only",
       {"horizontal only", 0, 1, 1, 0, false, "Only remove planes near-perpendicular to up (keeps walls)"}},
      {"ground.max_tilt_deg",
       {"max tilt", 0, 45, 0.5, 1, false, "Allowed angle between plane normal and up"}},
      {"cluster.tolerance", {"tolerance", 0.05, 2.0, 0.01, 2, false, "Neighbour distance within a cluster"}},
      {"cluster.min_size", {"min size", 1, 5000, 1, 0, true, "Smaller clusters are noise"}},
      {"cluster.max_size",
       {"max size", 100, 1000000, 100, 0, true, "Larger clusters are split off as noise"}},
      {"cluster.split_tolerance",
       {"split tolerance", 0, 1.0, 0.01, 2, false,
        "Clusters are also cut at this distance and judged in parts where those disagree (0: off)"}},
      {"change.octree.resolution",
       {"octree resolution", 0.05, 2.0, 0.01, 2, false, "Leaf size of the change-detection octree"}},
      {"change.octree.neighbour_voxels",
       {"neighbour voxels", 0, 1, 1, 0, false, "A leaf counts as occupied when a neighbour leaf is"}},
      {"change.min_range",
       {"min range", 0, 10, 0.1, 1, false, "Nearer points are the vehicle itself and not judged"}},
      {"change.max_range", {"max range", 0, 200, 1, 0, false, "Points beyond are not judged (0: no limit)"}},
      {"change.visibility.enabled",
       {"visibility evidence", 0, 1, 1, 0, false,
        "Visibility-aware evidence (off: octree leaf occupancy alone)"}},
      {"change.visibility.match_tolerance",
       {"match tolerance", 0.05, 1.5, 0.01, 2, false, "A point with a counterpart this near is matched"}},
      {"change.visibility.image_azimuth_deg",
       {"range image azimuth", 0, 1.0, 0.01, 2, false,
        "Range image cell width (0: estimated from the data)"}},
      {"change.visibility.image_elevation_deg",
       {"range image elevation", 0, 2.0, 0.01, 2, false,
        "Range image cell height, uniform rows (0: the sensor's beams, estimated from the data)"}},
      {"change.visibility.image_window",
       {"image window", 0, 5, 1, 0, false,
        "Cells searched around a ray in each direction (their returns where the rays pass within the "
        "match tolerance)"}},
      {"change.visibility.margin",
       {"visibility margin", 0, 2, 0.01, 2, false, "A return this much farther means 'seen through'"}},
      {"change.visibility.margin_per_m",
       {"margin per metre", 0, 0.05, 0.001, 3, false, "Added to the visibility margin per metre of range"}},
      {"change.tracking.max_speed",
       {"max speed", 0, 80, 1, 0, false, "Farther clusters are not the same object"}},
      {"change.tracking.default_gap",
       {"default frame gap", 0.01, 1, 0.01, 2, false,
        "Time between the frames when they carry no timestamps"}},
      {"change.tracking.min_points",
       {"min track points", 1, 2000, 1, 0, true, "Smaller clusters are not tracked"}},
      {"change.tracking.min_part_points",
       {"min track part points", 1, 2000, 1, 0, true,
        "Smaller parts of a cluster (cut at the split tolerance) are not tracked"}},
      {"change.tracking.max_extent",
       {"max track extent", 1, 50, 0.5, 1, false, "Larger clusters (facades) are not tracked"}},
      {"change.tracking.min_thickness",
       {"min track thickness", 0, 1, 0.01, 2, false,
        "Thinner clusters (faces) count motion along themselves only as their swept points confirm"}},
      {"change.tracking.registration_points",
       {"registration points", 8, 1000, 1, 0, true, "Points of a cluster registered onto its partner"}},
      {"change.tracking.registration_gate",
       {"registration gate", 0.1, 5, 0.05, 2, false, "Correspondence distance of the first iterations"}},
      {"change.tracking.min_gain",
       {"min gain", 0, 0.5, 0.01, 2, false, "Share of points a shift must align beyond no shift"}},
      {"change.tracking.min_inlier_distance",
       {"min inlier distance", 0.02, 1, 0.01, 2, false, "A registered point aligns within this"}},
      {"change.tracking.max_size_ratio",
       {"max size ratio", 1, 20, 0.5, 1, false, "A partner has at most this many times the points"}},
      {"change.tracking.correct_transform",
       {"correct transform", 0, 1, 1, 0, false,
        "Judge B again through the transform corrected from the static background when that moved"}},
      {"change.tracking.ground_cell",
       {"ground cell", 0.2, 5, 0.1, 1, false,
        "Cells in which both frames' ground heights are compared to correct the transform's height and "
        "tilt"}},
      {"decision.evidence.vacated_share",
       {"vacated-share threshold", 0, 1, 0.01, 2, false,
        "Share of a cluster's observed points the other frame left empty from which it votes dynamic"}},
      {"decision.evidence.min_cluster_points",
       {"min cluster points", 1, 2000, 1, 0, true, "Smaller clusters are never removed"}},
      {"decision.evidence.min_observed_share",
       {"min observed share", 0, 1, 0.01, 2, false,
        "Share of points observed by the other frame from which the vacated share counts fully"}},
      {"decision.motion.stationary_speed",
       {"stationary below", 0, 10, 0.1, 1, false, "Speed class: stationary below"}},
      {"decision.motion.fast_speed",
       {"fast from", 0, 30, 0.5, 1, false, "Speed class: fast-moving from here"}},
      {"decision.motion.enabled",
       {"motion cue", 0, 1, 1, 0, false,
        "A tracked cluster that moved is dynamic even with little vacated space"}},
      {"decision.motion.moving_speed",
       {"moving speed", 0, 20, 0.1, 1, false, "Registered speed from which a cluster moves"}},
      {"decision.motion.noise_factor",
       {"motion noise factor", 0, 10, 0.1, 1, false,
        "Times the spread of the tracked clusters' shifts around the background's"}},
      {"decision.motion.min_aligned_share",
       {"min aligned share", 0.25, 1, 0.01, 2, false,
        "Share of points aligned by the registration from which the tracked motion counts fully"}},
      {"decision.ambiguity",
       {"ambiguity margin", 0, 1, 0.01, 2, false, "A score this near zero marks the cluster ambiguous"}},
      {"decision.growth.enabled",
       {"grow objects", 0, 1, 1, 0, false,
        "Take wheels, underside and nearby noise along with a removed object"}},
      {"decision.growth.object_min_height",
       {"object min height", 0, 0.5, 0.01, 2, false, "Above the ground plane"}},
      {"decision.growth.shadow_depth",
       {"shadow depth", 0, 5, 0.1, 1, false, "Kept clusters this far behind a removed one go with it"}},
      {"decision.growth.shadow_above",
       {"shadow above", 0, 2, 0.05, 2, false, "How far over a removed cluster's top"}},
      {"align.voxel", {"voxel", 0.1, 2, 0.05, 2, false, "Finest voxel size of the registration"}},
      {"align.levels", {"levels", 1, 5, 1, 0, false, "Coarse-to-fine levels"}},
      {"align.max_iterations", {"iterations", 1, 200, 1, 0, false, "Gauss-Newton iterations per level"}},
      {"align.max_correspondence",
       {"max correspondence", 0.1, 5, 0.05, 2, false, "Finest-level correspondence distance"}},
      {"align.kernel_share",
       {"kernel share", 0.05, 1, 0.01, 2, false,
        "Robust kernel scale, share of the correspondence distance"}},
      {"align.convergence_rotation",
       {"convergence rotation", 1e-7, 1e-3, 1e-6, 7, true, "A rotation update below this ends a level"}},
      {"align.convergence_translation",
       {"convergence translation", 1e-6, 1e-2, 1e-5, 6, true,
        "A translation update below this ends a level"}},
      {"align.remove_ground", {"remove ground", 0, 1, 1, 0, false, "Register without the ground plane"}},
      {"align.ground_threshold",
       {"ground threshold", 0.02, 1, 0.01, 2, false, "Inlier distance to the registration's ground plane"}},
      {"align.ground_max_tilt_deg",
       {"ground max tilt", 0, 45, 0.5, 1, false, "Allowed tilt of the registration's ground plane"}},
      {"align.min_fitness",
       {"min fitness", 0, 1, 0.01, 2, false, "A lower share of matched points is warned about"}},
      {"align.max_rmse", {"max residual", 0.01, 1, 0.01, 2, false, "A larger residual is warned about"}},
      {"keep_noise", {"keep noise", 0, 1, 1, 0, false, "Noise points stay in the static scene"}},
  };
  return entries;
}

}  // namespace

ParamUi paramUi(const ParamInfo& info) {
  ParamUi p;
  p.key = info.key;
  const auto dot = info.key.rfind('.');
  p.group = dot == std::string::npos ? "" : info.key.substr(0, dot);
  p.label = dot == std::string::npos ? info.key : info.key.substr(dot + 1);
  p.type = info.type;
  p.unit = info.unit;
  p.validMin = info.min;
  p.validMax = info.max;
  const auto it = table().find(info.key);
  if (it != table().end()) {
    const Entry& e = it->second;
    p.label = e.label;
    p.min = std::max(e.min, info.min);
    p.max = std::min(e.max, info.max);
    p.step = e.step;
    p.decimals = e.decimals;
    p.logScale = e.logScale;
    p.tooltip = e.tooltip;
  } else {
    p.min = info.min;
    p.max = info.max;
    const bool integer = info.type != ParamInfo::Type::Double;
    p.decimals = integer ? 0 : 3;
    p.step = integer ? 1 : std::max((info.max - info.min) / 1000.0, 0.001);
    p.logScale = info.min > 0 && info.max / info.min > 1000;
  }
  if (p.max <= p.min) p.max = p.min + 1;
  if (p.logScale && p.min <= 0) p.logScale = false;
  if (p.tooltip.empty()) p.tooltip = info.key;
  p.tooltip += " [" + info.key + "]";
  return p;
}

std::vector<ParamUi> paramUiList() {
  std::vector<ParamUi> list;
  for (const auto& info : paramInfos()) list.push_back(paramUi(info));
  return list;
}

std::string groupTitle(const std::string& group) {
  static const std::map<std::string, std::string> titles = {{"outliers", "kNN outlier removal"},
                                                            {"ground", "RANSAC ground"},
                                                            {"cluster", "Clustering"},
                                                            {"change", "Change detection"},
                                                            {"change.octree", "Change: octree (paper)"},
                                                            {"change.visibility", "Change: visibility"},
                                                            {"change.tracking", "Change: tracking"},
                                                            {"decision", "Decision"},
                                                            {"decision.evidence", "Decision: evidence"},
                                                            {"decision.motion", "Decision: motion"},
                                                            {"decision.growth", "Decision: whole objects"},
                                                            {"align", "Registration (B to A)"},
                                                            {"", "Output"}};
  const auto it = titles.find(group);
  return it == titles.end() ? group : it->second;
}

int sliderPosition(const ParamUi& p, double value, int ticks) {
  double t;
  if (p.logScale)
    t = std::log(std::max(value, p.min) / p.min) / std::log(p.max / p.min);
  else
    t = (value - p.min) / (p.max - p.min);
  return static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * ticks));
}

double sliderValue(const ParamUi& p, int position, int ticks) {
  const double t = std::clamp(static_cast<double>(position) / ticks, 0.0, 1.0);
  double v = p.logScale ? p.min * std::pow(p.max / p.min, t) : p.min + t * (p.max - p.min);
  if (p.step > 0) v = p.min + std::round((v - p.min) / p.step) * p.step;
  if (p.type != ParamInfo::Type::Double) v = std::round(v);
  return std::clamp(v, p.min, p.max);
}

}  // namespace dor::ui
