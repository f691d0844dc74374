#include "dor/core/Params.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "dor/core/JsonInteger.hpp"

namespace dor {
namespace {

// The one table of parameters: group ("group" or "group.subgroup"), key, field, range, unit.
// Everything else derives from it.
template <typename Align, typename Visitor>
void visitAlign(Align& a, Visitor&& v) {
  v("align", "voxel", a.voxel, 0.05, 10, "m");
  v("align", "levels", a.levels, 1, 5, "");
  v("align", "max_iterations", a.max_iterations, 1, 1000, "");
  v("align", "max_correspondence", a.max_correspondence, 0.01, 50, "m");
  v("align", "kernel_share", a.kernel_share, 0.01, 1, "");
  v("align", "convergence_rotation", a.convergence_rotation, 1e-9, 0.1, "rad");
  v("align", "convergence_translation", a.convergence_translation, 1e-9, 1, "m");
  v("align", "remove_ground", a.remove_ground, 0, 1, "");
  v("align", "ground_threshold", a.ground_threshold, 0.01, 2, "m");
  v("align", "ground_max_tilt_deg", a.ground_max_tilt_deg, 0, 90, "deg");
  v("align", "min_fitness", a.min_fitness, 0, 1, "");
  v("align", "max_rmse", a.max_rmse, 0.001, 10, "m");
}

template <typename Params, typename Visitor>
void visitParams(Params& p, Visitor&& v) {
  v("outliers", "enabled", p.outliers.enabled, 0, 1, "");
  v("outliers", "k", p.outliers.k, 1, 200, "");
  v("outliers", "stddev_mul", p.outliers.stddev_mul, 0.1, 20, "");
  v("ground", "enabled", p.ground.enabled, 0, 1, "");
  v("ground", "distance_threshold", p.ground.distance_threshold, 0.01, 2, "m");
  v("ground", "max_iterations", p.ground.max_iterations, 1, 100000, "");
  v("ground", "seed_cell", p.ground.seed_cell, 0.05, 20, "m");
  v("ground", "max_planes", p.ground.max_planes, 0, 20, "");
  v("ground", "min_plane_points", p.ground.min_plane_points, 3, 1e7, "points");
  v("ground", "horizontal_only", p.ground.horizontal_only, 0, 1, "");
  v("ground", "max_tilt_deg", p.ground.max_tilt_deg, 0, 90, "deg");
  v("cluster", "tolerance", p.cluster.tolerance, 0.01, 10, "m");
  v("cluster", "min_size", p.cluster.min_size, 1, 1e7, "points");
  v("cluster", "max_size", p.cluster.max_size, 1, 1e7, "points");
  v("cluster", "split_tolerance", p.cluster.split_tolerance, 0, 10, "m");
  v("change", "min_range", p.change.min_range, 0, 100, "m");
  v("change", "max_range", p.change.max_range, 0, 1000, "m");
  v("change.octree", "resolution", p.change.octree.resolution, 0.01, 10, "m");
  v("change.octree", "neighbour_voxels", p.change.octree.neighbour_voxels, 0, 1, "");
  v("change.visibility", "enabled", p.change.visibility.enabled, 0, 1, "");
  v("change.visibility", "match_tolerance", p.change.visibility.match_tolerance, 0.01, 5, "m");
  v("change.visibility", "image_azimuth_deg", p.change.visibility.image_azimuth_deg, 0, 5, "deg");
  v("change.visibility", "image_elevation_deg", p.change.visibility.image_elevation_deg, 0, 5, "deg");
  v("change.visibility", "image_window", p.change.visibility.image_window, 0, 10, "cells");
  v("change.visibility", "margin", p.change.visibility.margin, 0, 10, "m");
  v("change.visibility", "margin_per_m", p.change.visibility.margin_per_m, 0, 1, "m/m");
  v("change.tracking", "max_speed", p.change.tracking.max_speed, 0, 200, "m/s");
  v("change.tracking", "default_gap", p.change.tracking.default_gap, 0.001, 10, "s");
  v("change.tracking", "min_points", p.change.tracking.min_points, 1, 1e7, "points");
  v("change.tracking", "min_part_points", p.change.tracking.min_part_points, 1, 1e7, "points");
  v("change.tracking", "max_extent", p.change.tracking.max_extent, 0, 1000, "m");
  v("change.tracking", "min_thickness", p.change.tracking.min_thickness, 0, 10, "m");
  v("change.tracking", "registration_points", p.change.tracking.registration_points, 4, 10000, "points");
  v("change.tracking", "registration_gate", p.change.tracking.registration_gate, 0.05, 10, "m");
  v("change.tracking", "min_gain", p.change.tracking.min_gain, 0, 1, "");
  v("change.tracking", "min_inlier_distance", p.change.tracking.min_inlier_distance, 0.01, 2, "m");
  v("change.tracking", "max_size_ratio", p.change.tracking.max_size_ratio, 1, 100, "");
  v("change.tracking", "correct_transform", p.change.tracking.correct_transform, 0, 1, "");
  v("change.tracking", "ground_cell", p.change.tracking.ground_cell, 0.1, 20, "m");
  v("decision.evidence", "vacated_share", p.decision.evidence.vacated_share, 0, 1, "");
  v("decision.evidence", "min_observed_share", p.decision.evidence.min_observed_share, 0, 1, "");
  v("decision.evidence", "min_cluster_points", p.decision.evidence.min_cluster_points, 1, 1e7, "points");
  v("decision.motion", "enabled", p.decision.motion.enabled, 0, 1, "");
  v("decision.motion", "moving_speed", p.decision.motion.moving_speed, 0, 100, "m/s");
  v("decision.motion", "noise_factor", p.decision.motion.noise_factor, 0, 100, "");
  v("decision.motion", "min_aligned_share", p.decision.motion.min_aligned_share, 0.25, 1, "");
  v("decision.motion", "stationary_speed", p.decision.motion.stationary_speed, 0, 100, "m/s");
  v("decision.motion", "fast_speed", p.decision.motion.fast_speed, 0, 100, "m/s");
  v("decision.growth", "enabled", p.decision.growth.enabled, 0, 1, "");
  v("decision.growth", "object_min_height", p.decision.growth.object_min_height, 0, 2, "m");
  v("decision.growth", "shadow_depth", p.decision.growth.shadow_depth, 0, 20, "m");
  v("decision.growth", "shadow_above", p.decision.growth.shadow_above, 0, 5, "m");
  v("decision", "ambiguity", p.decision.ambiguity, 0, 3, "");
  visitAlign(p.align, v);
  v("", "keep_noise", p.keep_noise, 0, 1, "");
}

std::string fullKey(const char* group, const char* key) {
  return *group ? std::string(group) + "." + key : std::string(key);
}

template <typename T>
constexpr ParamInfo::Type typeOf() {
  if constexpr (std::is_same_v<T, bool>)
    return ParamInfo::Type::Bool;
  else if constexpr (std::is_integral_v<T>)
    return ParamInfo::Type::Int;
  else
    return ParamInfo::Type::Double;
}

std::string formatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Range problems of the fields `visit` reaches, one readable message each.
template <typename Params, typename Visit>
std::vector<std::string> rangeProblems(const Params& p, Visit&& visit) {
  std::vector<std::string> problems;
  visit(p,
        [&](const char* group, const char* key, const auto& value, double lo, double hi, const char* unit) {
          const double v = static_cast<double>(value);
          if (!std::isfinite(v) || v < lo || v > hi) {
            problems.push_back(fullKey(group, key) + " = " + formatNumber(v) + " is out of range [" +
                               formatNumber(lo) + ", " + formatNumber(hi) + "]" +
                               (*unit ? std::string(" ") + unit : ""));
          }
        });
  return problems;
}

// "change.visibility.match_tolerance" -> "/change/visibility/match_tolerance"
nlohmann::json::json_pointer pointerTo(const std::string& dottedKey) {
  std::string path = "/" + dottedKey;
  std::replace(path.begin(), path.end(), '.', '/');
  return nlohmann::json::json_pointer(path);
}

// The dotted keys of every leaf (non-object value) of `json`.
void leafKeys(const nlohmann::json& json, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [name, value] : json.items()) {
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (value.is_object())
      leafKeys(value, key, out);
    else
      out.push_back(key);
  }
}

}  // namespace

std::vector<std::string> AlignParams::validate() const {
  return rangeProblems(*this, [](const AlignParams& a, auto&& v) { visitAlign(a, v); });
}

std::vector<std::string> PipelineParams::validate() const {
  std::vector<std::string> problems =
      rangeProblems(*this, [](const PipelineParams& p, auto&& v) { visitParams(p, v); });
  if (cluster.max_size < cluster.min_size) {
    problems.push_back("cluster.max_size (" + std::to_string(cluster.max_size) +
                       ") is smaller than cluster.min_size (" + std::to_string(cluster.min_size) + ")");
  }
  if (cluster.split_tolerance >= cluster.tolerance)
    problems.push_back("cluster.split_tolerance (" + formatNumber(cluster.split_tolerance) +
                       " m) must be below cluster.tolerance (" + formatNumber(cluster.tolerance) +
                       " m), or 0 for no split");
  return problems;
}

nlohmann::json toJson(const PipelineParams& params) {
  nlohmann::json json = nlohmann::json::object();
  visitParams(params, [&](const char* group, const char* key, const auto& value, double, double,
                          const char*) { json[pointerTo(fullKey(group, key))] = value; });
  return json;
}

PipelineParams paramsFromJson(const nlohmann::json& json, const PipelineParams& base) {
  if (!json.is_object()) throw std::invalid_argument("parameters must be a JSON object");
  PipelineParams params = base;
  // Collect the known keys first so that unknown ones can be named.
  std::vector<std::string> known;
  visitParams(params, [&](const char* group, const char* key, auto&, double, double, const char*) {
    known.push_back(fullKey(group, key));
  });
  std::vector<std::string> given;
  leafKeys(json, "", given);
  for (const auto& key : given)
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw std::invalid_argument("unknown parameter '" + key + "' (`dor params` lists them all)");
  visitParams(params, [&](const char* group, const char* key, auto& field, double, double, const char*) {
    using T = std::decay_t<decltype(field)>;
    const std::string name = fullKey(group, key);
    const auto pointer = pointerTo(name);
    if (!json.contains(pointer)) return;
    const auto& value = json.at(pointer);
    if constexpr (std::is_same_v<T, bool>) {
      if (!value.is_boolean()) throw std::invalid_argument("parameter '" + name + "' must be true or false");
      field = value.get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      field = integerFrom<T>(value, "parameter '" + name + "'");
    } else {
      if (!value.is_number()) throw std::invalid_argument("parameter '" + name + "' must be a number");
      field = value.get<T>();
    }
  });
  const auto problems = params.validate();
  if (!problems.empty()) throw std::invalid_argument("parameter " + problems.front());
  return params;
}

PipelineParams loadParamsFile(const std::string& path, const PipelineParams& base) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open parameter file");
  nlohmann::json json;
  try {
    in >> json;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": invalid JSON: " + e.what());
  }
  try {
    return paramsFromJson(json, base);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

const std::vector<ParamInfo>& paramInfos() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> list;
    PipelineParams p;
    visitParams(
        p, [&](const char* group, const char* key, auto& field, double lo, double hi, const char* unit) {
          list.push_back({fullKey(group, key), typeOf<std::decay_t<decltype(field)>>(), lo, hi, unit});
        });
    return list;
  }();
  return infos;
}

std::vector<std::string> unusedParams(const PipelineParams& params) {
  if (params.change.visibility.enabled) return {"change.octree.resolution", "change.octree.neighbour_voxels"};
  return {};
}

double getParam(const PipelineParams& params, const std::string& name) {
  double result = 0;
  bool found = false;
  visitParams(params,
              [&](const char* group, const char* key, const auto& field, double, double, const char*) {
                if (fullKey(group, key) == name) {
                  result = static_cast<double>(field);
                  found = true;
                }
              });
  if (!found) throw std::invalid_argument("unknown parameter '" + name + "'");
  return result;
}

void setParam(PipelineParams& params, const std::string& name, double value) {
  bool found = false;
  visitParams(params, [&](const char* group, const char* key, auto& field, double, double, const char*) {
    if (fullKey(group, key) != name) return;
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, bool>)
      field = value != 0;
    else if constexpr (std::is_integral_v<T>)
      field = static_cast<T>(std::lround(value));
    else
      field = value;
    found = true;
  });
  if (!found) throw std::invalid_argument("unknown parameter '" + name + "'");
}

}  // namespace dor
