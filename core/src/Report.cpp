#include "dor/core/Report.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dor/core/PointCloudIO.hpp"

namespace dor {
namespace fs = std::filesystem;
namespace {

nlohmann::json vec(const Eigen::Vector3f& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json matrixJson(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    rows.push_back(nlohmann::json::array());
    for (int c = 0; c < 4; ++c) rows.back().push_back(m(r, c));
  }
  return rows;
}

nlohmann::json labelCounts(const PipelineResult& r, const FrameLabels& f) {
  nlohmann::json counts;
  for (auto l : {PointLabel::Static, PointLabel::Ground, PointLabel::Noise, PointLabel::Dynamic})
    counts[labelName(l)] = r.count(f, l);
  counts["total"] = f.labels.size();
  return counts;
}

nlohmann::json cuesJson(const std::vector<Cue>& cues) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : cues)
    out.push_back(
        {{"name", c.name}, {"vote", c.vote}, {"weight", c.weight}, {"score", c.score()}, {"text", c.text}});
  return out;
}

}  // namespace

nlohmann::json resolutionJson(const ScanResolution& r) {
  constexpr double kDeg = 180 / M_PI;
  nlohmann::json beams = nlohmann::json::array();
  for (double b : r.beams) beams.push_back(b * kDeg);
  return {{"azimuth_deg", r.azimuth_rad * kDeg},
          {"elevation_deg", r.elevation_rad * kDeg},
          {"beams_deg", beams},
          {"source", r.source}};
}

nlohmann::json makeReport(const FramePair& pair, const PipelineResult& result, const PipelineParams& params) {
  nlohmann::json report;
  report["inputs"] = {{"a", pair.a.source}, {"b", pair.b.source}};
  report["b_to_a"] = matrixJson(result.b_to_a);
  report["transform_correction"] = matrixJson(result.transform_correction);
  report["transform_source"] = pair.transform.source;
  if (pair.transform.registered)
    report["registration"] = {{"fitness", pair.transform.fitness}, {"rmse", pair.transform.rmse}};
  report["parameters"] = toJson(params);
  report["counts"] = {{"a", labelCounts(result, result.a)}, {"b", labelCounts(result, result.b)}};
  nlohmann::json stages = nlohmann::json::array();
  double total = 0;
  for (const auto& s : result.stages) {
    stages.push_back({{"name", s.name}, {"ms", s.ms}, {"points_a", s.points_a}, {"points_b", s.points_b}});
    total += s.ms;
  }
  report["stages"] = stages;
  report["total_ms"] = total;
  nlohmann::json clusters = nlohmann::json::array();
  for (const auto& c : result.clusters) {
    clusters.push_back({{"id", c.id},
                        {"frame", c.frame == 0 ? "A" : "B"},
                        {"size", c.indices.size()},
                        {"taken_along", c.taken_along.size()},
                        {"part_of", c.part_of},
                        {"centroid", vec(c.centroid)},
                        {"bbox_min", vec(c.min)},
                        {"bbox_max", vec(c.max)},
                        {"range", c.range},
                        {"evidence",
                         {{"matched", c.observed - c.vacated},
                          {"vacated", c.vacated},
                          {"occluded", c.occluded},
                          {"unobserved", c.unobserved}}},
                        {"vacated_share", c.vacated_share},
                        {"observed_share", c.observed_share},
                        {"match", c.match},
                        {"displacement", vec(c.displacement)},
                        {"speed", c.speed},
                        {"aligned_share", c.aligned_share},
                        {"motion", motionClassName(c.motion)},
                        {"decision", c.dynamic ? "dynamic" : "static"},
                        {"ambiguous", c.ambiguous},
                        {"score", c.score},
                        {"cues", cuesJson(c.cues)},
                        {"rule", c.rule},
                        {"reason", c.reason}});
  }
  report["clusters"] = clusters;
  report["warnings"] = result.warnings;
  report["background_shift_m"] = {result.background_shift.x(), result.background_shift.y()};
  report["resolution"] = {{"a", resolutionJson(result.resolution[0])},
                          {"b", resolutionJson(result.resolution[1])}};
  // A rig: each sensor's own, in the order of its sensors.
  for (std::size_t f = 0; f < 2; ++f) {
    if (result.sensor_resolution[f].size() < 2) continue;
    nlohmann::json perSensor = nlohmann::json::array();
    for (const ScanResolution& r : result.sensor_resolution[f]) perSensor.push_back(resolutionJson(r));
    report["resolution"][f == 0 ? "sensors_a" : "sensors_b"] = perSensor;
  }
  return report;
}

namespace {
const char* const kRunOutputs[] = {"static_a.pcd", "dynamic_a.pcd", "labels_a.bin", "labels_b.bin",
                                   "report.json"};
}  // namespace

void refuseOutputsOverInputs(const std::string& dir, const std::vector<std::string>& inputs) {
  for (const char* name : kRunOutputs) {
    const fs::path out = fs::path(dir) / name;
    std::error_code ec;
    for (const auto& input : inputs)
      if (!input.empty() && fs::equivalent(out, input, ec))
        throw std::runtime_error(out.string() + ": is one of the inputs; choose another output folder");
  }
}

void writeRunOutputs(const std::string& dir, const FramePair& pair, const PipelineResult& result,
                     const PipelineParams& params, ProgressObserver* progress) {
  refuseOutputsOverInputs(dir, {pair.a.source, pair.b.source});
  if (progress) {
    if (progress->cancelRequested()) throw Cancelled{};
    progress->stageStarted("writing");
  }
  std::error_code ec;
  const bool created = fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": cannot create output folder");
  // A folder made for outputs that were never written goes again.
  struct RemoveIfEmpty {
    const std::string& dir;
    bool armed;
    ~RemoveIfEmpty() {
      std::error_code ec;
      if (armed && fs::is_empty(dir, ec)) fs::remove(dir, ec);
    }
  } cleanup{dir, created};
  const auto staticCloud = result.staticScene(pair.a, params.keep_noise);
  const auto dynamicCloud = result.removedPoints(pair.a, params.keep_noise);
  const std::string report = makeReport(pair, result, params).dump(2) + "\n";
  const auto path = [&](const char* name) { return (fs::path(dir) / name).string(); };
  writeFilesAtomically({{path(kRunOutputs[0]), [&](std::ostream& out) { writePcd(out, *staticCloud); }},
                        {path(kRunOutputs[1]), [&](std::ostream& out) { writePcd(out, *dynamicCloud); }},
                        {path(kRunOutputs[2]), [&](std::ostream& out) { writeLabels(out, result.a.labels); }},
                        {path(kRunOutputs[3]), [&](std::ostream& out) { writeLabels(out, result.b.labels); }},
                        {path(kRunOutputs[4]), [&](std::ostream& out) { out << report; }}},
                       progress);
}

void overrideClusterDecision(PipelineResult& result, int clusterId, bool dynamic) {
  const auto found = std::find_if(result.clusters.begin(), result.clusters.end(),
                                  [&](const Cluster& c) { return c.id == clusterId; });
  if (found == result.clusters.end()) throw std::out_of_range("no cluster " + std::to_string(clusterId));
  for (auto& c : result.clusters) {
    // The parts taken in an object's shadow follow it.
    if (c.id != clusterId && c.part_of != clusterId) continue;
    c.dynamic = dynamic;
    c.ambiguous = false;
    c.rule = "hand override";
    c.reason = dynamic ? "removed by hand" : "kept by hand";
    if (c.id != clusterId) c.reason += " with cluster " + std::to_string(clusterId);
    FrameLabels& labels = c.frame == 0 ? result.a : result.b;
    const auto label = static_cast<std::uint8_t>(dynamic ? PointLabel::Dynamic : PointLabel::Static);
    for (int i : c.indices) labels.labels[static_cast<std::size_t>(i)] = label;
    for (const auto& [i, before] : c.taken_along)
      labels.labels[static_cast<std::size_t>(i)] =
          static_cast<std::uint8_t>(dynamic ? PointLabel::Dynamic : before);
  }
}

}  // namespace dor
