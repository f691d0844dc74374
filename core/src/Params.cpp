#include "dor/core/Params.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace dor {
namespace {

// The one table of parameters: group, key, field, range, unit. Everything else derives from it.
template <typename Params, typename Visitor>
void visitParams(Params& p, Visitor&& v) {
  v("outliers", "enabled", p.outliers.enabled, 0, 1, "");
  v("outliers", "k", p.outliers.k, 1, 200, "");
  v("outliers", "stddev_mul", p.outliers.stddev_mul, 0.1, 20, "");
  v("ground", "enabled", p.ground.enabled, 0, 1, "");
  v("ground", "distance_threshold", p.ground.distance_threshold, 0.01, 2, "m");
  v("ground", "max_iterations", p.ground.max_iterations, 1, 100000, "");
  v("ground", "max_planes", p.ground.max_planes, 0, 20, "");
  v("ground", "min_plane_points", p.ground.min_plane_points, 3, 1e7, "points");
  v("ground", "horizontal_only", p.ground.horizontal_only, 0, 1, "");
  v("ground", "max_tilt_deg", p.ground.max_tilt_deg, 0, 90, "deg");
  v("cluster", "tolerance", p.cluster.tolerance, 0.01, 10, "m");
  v("cluster", "min_size", p.cluster.min_size, 1, 1e7, "points");
  v("cluster", "max_size", p.cluster.max_size, 1, 1e7, "points");
  v("change", "visibility", p.change.visibility, 0, 1, "");
  v("change", "octree_resolution", p.change.octree_resolution, 0.01, 10, "m");
  v("change", "neighbour_voxels", p.change.neighbour_voxels, 0, 1, "");
  v("change", "min_range", p.change.min_range, 0, 100, "m");
  v("change", "max_range", p.change.max_range, 0, 1000, "m");
  v("change", "match_tolerance", p.change.match_tolerance, 0.01, 5, "m");
  v("change", "image_azimuth_deg", p.change.image_azimuth_deg, 0.01, 5, "deg");
  v("change", "image_elevation_deg", p.change.image_elevation_deg, 0.01, 5, "deg");
  v("change", "image_window", p.change.image_window, 0, 10, "cells");
  v("change", "visibility_margin", p.change.visibility_margin, 0, 10, "m");
  v("change", "visibility_margin_per_m", p.change.visibility_margin_per_m, 0, 1, "m/m");
  v("change", "max_speed", p.change.max_speed, 0, 200, "m/s");
  v("change", "default_gap", p.change.default_gap, 0.001, 10, "s");
  v("change", "min_track_points", p.change.min_track_points, 1, 1e7, "points");
  v("change", "max_track_extent", p.change.max_track_extent, 0, 1000, "m");
  v("change", "min_track_thickness", p.change.min_track_thickness, 0, 10, "m");
  v("change", "min_face_length", p.change.min_face_length, 0, 100, "m");
  v("decision", "displaced_share", p.decision.displaced_share, 0, 1, "");
  v("decision", "min_cluster_points", p.decision.min_cluster_points, 1, 1e7, "points");
  v("decision", "min_observed_share", p.decision.min_observed_share, 0, 1, "");
  v("decision", "stationary_speed", p.decision.stationary_speed, 0, 100, "m/s");
  v("decision", "fast_speed", p.decision.fast_speed, 0, 100, "m/s");
  v("decision", "motion_cue", p.decision.motion_cue, 0, 1, "");
  v("decision", "moving_speed", p.decision.moving_speed, 0, 100, "m/s");
  v("decision", "motion_noise_factor", p.decision.motion_noise_factor, 0, 100, "");
  v("decision", "min_motion_inliers", p.decision.min_motion_inliers, 0, 1, "");
  v("decision", "grow_objects", p.decision.grow_objects, 0, 1, "");
  v("decision", "object_min_height", p.decision.object_min_height, 0, 2, "m");
  v("decision", "shadow_depth", p.decision.shadow_depth, 0, 20, "m");
  v("decision", "shadow_above", p.decision.shadow_above, 0, 5, "m");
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

}  // namespace

std::vector<std::string> PipelineParams::validate() const {
  std::vector<std::string> problems;
  visitParams(*this, [&](const char* group, const char* key, const auto& value, double lo, double hi,
                         const char* unit) {
    const double v = static_cast<double>(value);
    if (!std::isfinite(v) || v < lo || v > hi) {
      problems.push_back(fullKey(group, key) + " = " + formatNumber(v) + " is out of range [" +
                         formatNumber(lo) + ", " + formatNumber(hi) + "]" +
                         (*unit ? std::string(" ") + unit : ""));
    }
  });
  if (cluster.max_size < cluster.min_size) {
    problems.push_back("cluster.max_size (" + std::to_string(cluster.max_size) +
                       ") is smaller than cluster.min_size (" + std::to_string(cluster.min_size) + ")");
  }
  return problems;
}

nlohmann::json toJson(const PipelineParams& params) {
  nlohmann::json json = nlohmann::json::object();
  visitParams(params,
              [&](const char* group, const char* key, const auto& value, double, double, const char*) {
                if (*group)
                  json[group][key] = value;
                else
                  json[key] = value;
              });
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
  auto isKnown = [&](const std::string& k) {
    return std::find(known.begin(), known.end(), k) != known.end();
  };
  for (const auto& [name, value] : json.items()) {
    if (value.is_object()) {
      for (const auto& [sub, subValue] : value.items()) {
        (void)subValue;
        if (!isKnown(name + "." + sub))
          throw std::invalid_argument("unknown parameter '" + name + "." + sub + "'");
      }
    } else if (!isKnown(name)) {
      throw std::invalid_argument("unknown parameter '" + name + "'");
    }
  }
  visitParams(params, [&](const char* group, const char* key, auto& field, double, double, const char*) {
    using T = std::decay_t<decltype(field)>;
    const nlohmann::json* node = &json;
    if (*group) {
      if (!json.contains(group)) return;
      node = &json.at(group);
    }
    if (!node->contains(key)) return;
    const auto& value = node->at(key);
    const std::string name = fullKey(group, key);
    if constexpr (std::is_same_v<T, bool>) {
      if (!value.is_boolean()) throw std::invalid_argument("parameter '" + name + "' must be true or false");
      field = value.get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      if (!value.is_number_integer())
        throw std::invalid_argument("parameter '" + name + "' must be an integer");
      field = value.get<T>();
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
  if (params.change.visibility) return {"change.octree_resolution", "change.neighbour_voxels"};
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
