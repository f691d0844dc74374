// The matrix's Markdown tables and JSON.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "MatrixScores.hpp"
#include "dor/sim/Matrix.hpp"
#include "dor/sim/Scenarios.hpp"
#include "dor/sim/SensorProfile.hpp"

namespace dor::sim {
namespace {

// Acceptance targets of the generalisation issue, checked in the report.
constexpr double kCellSa = 99.5, kCellDa = 90.0, kOverallSa = 99.7, kOverallDa = 97.0, kOverallObjects = 97.0;

std::string fixed(double v, int decimals = 2) {
  if (std::isnan(v)) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string joined(const std::vector<std::string>& items, const char* separator = ", ") {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : separator) + i;
  return out;
}

template <typename T>
std::string joinedNumbers(const std::vector<T>& items) {
  std::vector<std::string> text;
  for (const auto& i : items) {
    std::ostringstream s;
    s << i;
    text.push_back(s.str());
  }
  return joined(text);
}

using Cell = MatrixCell;

const char* scoreHeader() {
  return "SA | DA (>= 1 m/s) | DA slow | AA | IoU | objects";
}
std::string scoreColumns(double sa, double da, double slow, double aa, double iou, double objects) {
  return fixed(sa) + " | " + fixed(da) + " | " + fixed(slow) + " | " + fixed(aa) + " | " + fixed(iou) +
         " | " + fixed(objects, 1);
}
std::string scoreColumns(const Summary& s) {
  return scoreColumns(s.sa, s.da, s.slow_da, s.aa, s.iou, s.object_accuracy);
}
std::string scoreColumns(const Score& s) {
  return scoreColumns(s.sa(), s.da(), s.slowDa(), s.aa(), s.iou(), s.objectAccuracy());
}

// Points on the wrong side: a mover's kept points, a static object's removed ones.
int wrongPoints(const ObjectRun& o) {
  return o.moving ? o.points - o.removed : o.removed;
}

// The cell's objects that cost it most, each object once (its worst run): movers when
// `movers`, else static objects.
std::string worstObjects(const Cell& cell, bool movers, double slow_speed, int count = 3) {
  std::map<std::string, std::pair<const ObjectRun*, const MatrixRun*>> worst;
  for (const MatrixRun* run : cell.runs)
    for (const auto& o : run->objects) {
      if (o.moving != movers || (movers && o.speed < slow_speed) || wrongPoints(o) == 0) continue;
      auto& w = worst[o.name];
      if (!w.first || wrongPoints(o) > wrongPoints(*w.first)) w = {&o, run};
    }
  std::vector<std::pair<const ObjectRun*, const MatrixRun*>> list;
  for (const auto& [name, w] : worst) list.push_back(w);
  std::sort(list.begin(), list.end(),
            [](const auto& a, const auto& b) { return wrongPoints(*a.first) > wrongPoints(*b.first); });
  std::vector<std::string> text;
  for (std::size_t i = 0; i < list.size() && static_cast<int>(i) < count; ++i) {
    const auto& [o, run] = list[i];
    std::ostringstream s;
    s << o->name << " (";
    if (o->moving) s << fixed(o->speed, 1) << " m/s, ";
    s << o->points << " pts, " << fixed(100.0 * o->removed / o->points, 0) << "% removed; seed " << run->seed
      << ", gap " << run->gap << " s)";
    text.push_back(s.str());
  }
  return text.empty() ? "–" : joined(text, "; ");
}

void worstTable(std::ostringstream& md, const std::vector<Cell>& all, bool by_da, int worst,
                double slow_speed) {
  std::vector<const Cell*> sorted;
  for (const auto& c : all)
    if (!by_da || !std::isnan(c.score.da())) sorted.push_back(&c);
  std::stable_sort(sorted.begin(), sorted.end(), [&](const Cell* a, const Cell* b) {
    return by_da ? a->score.da() < b->score.da() : a->score.sa() < b->score.sa();
  });
  md << "| # | sensor | case | pose noise | SA | DA | DA slow | worst "
     << (by_da ? "movers" : "static objects") << " |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < sorted.size() && static_cast<int>(i) < worst; ++i) {
    const Cell& c = *sorted[i];
    md << "| " << i + 1 << " | " << c.sensor << " | " << c.scenario << " | " << c.noise << " | "
       << fixed(c.score.sa()) << " | " << fixed(c.score.da()) << " | " << fixed(c.score.slowDa()) << " | "
       << worstObjects(c, by_da, slow_speed) << " |\n";
  }
}

// Mean over the cells grouped by one of their names.
void sliceTable(std::ostringstream& md, const std::string& title, const std::vector<Cell>& all,
                const std::vector<std::string>& names, std::string Cell::*field) {
  md << "| " << title << " | cells | " << scoreHeader() << " |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& name : names) {
    std::vector<const Score*> scores;
    for (const auto& c : all)
      if (c.*field == name) scores.push_back(&c.score);
    md << "| " << name << " | " << scores.size() << " | " << scoreColumns(summarizeScores(scores)) << " |\n";
  }
  md << "\n";
}

std::string paramsLine(const MatrixSpec& spec) {
  std::vector<std::string> changed;
  const PipelineParams defaults;
  for (const auto& info : paramInfos()) {
    const double value = getParam(spec.params, info.key);
    if (value != getParam(defaults, info.key)) {
      std::ostringstream s;
      s << "`" << info.key << " = " << value << "`";
      changed.push_back(s.str());
    }
  }
  return changed.empty() ? "the defaults" : "the defaults but " + joined(changed);
}

nlohmann::json numberOrNull(double v) {
  return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
}

nlohmann::json summaryJson(const Summary& s) {
  return {{"sa", numberOrNull(s.sa)},
          {"da", numberOrNull(s.da)},
          {"slow_da", numberOrNull(s.slow_da)},
          {"aa", numberOrNull(s.aa)},
          {"iou", numberOrNull(s.iou)},
          {"object_accuracy", numberOrNull(s.object_accuracy)},
          {"cells", s.cells}};
}

// What the cells are made of.
void sensorsAndCases(std::ostringstream& md, const MatrixSpec& spec) {
  md << "## Sensors\n\n| sensor | beams | azimuth step (deg) | range noise (m) | dropout | mount height (m) "
        "| "
        "|\n|---|---|---|---|---|---|---|\n";
  bool rig = false;
  for (const auto& name : spec.sensors) {
    const SensorProfile& p = sensorProfile(name);
    std::size_t beams = beamElevations(p.lidar).size();
    for (const auto& s : p.rig) beams += beamElevations(s.lidar).size();
    rig = rig || !p.rig.empty();
    md << "| " << p.name << " | " << beams << " | " << fixed(p.lidar.azimuth_res_deg, 3) << " | "
       << fixed(p.lidar.range_noise, 3) << " | " << fixed(p.lidar.dropout, 2) << " | "
       << fixed(p.lidar.mount_height, 2) << " | " << p.description << " |\n";
  }
  md << "\n";
  if (rig)
    md << "A rig's sensors are each cast from their own origin and merged into one cloud in the upper "
          "sensor's frame; each point keeps its sensor and each sensor its origin, so that every "
          "visibility judgement (a range image per sensor) is made along the ray from the point's own "
          "sensor.\n\n";
  md << "## Cases\n\nEach a street (or a junction) with parked cars, trees, poles and buildings, its movers "
        "jittered per seed (positions, speeds, sizes).\n\n| case | |\n|---|---|\n";
  for (const auto& info : scenarios())
    if (std::find(spec.cases.begin(), spec.cases.end(), info.name) != spec.cases.end())
      md << "| " << info.name << " | " << info.description << " |\n";
  md << "\nPose noise: the B-to-A transform handed to the pipeline is the true one moved by exactly the "
        "level's translation and rotation, about directions drawn per run:";
  for (const auto& name : spec.noises) {
    const PoseNoise& n = poseNoise(name);
    md << " " << n.name << " (" << n.translation << " m, " << n.rotation_deg << " deg)";
  }
  md << ".\n\n";
}

}  // namespace

std::string matrixMarkdown(const MatrixResult& result, int worst) {
  const MatrixSpec& spec = result.spec;
  const auto all = matrixCells(result);
  const Summary overall = summarize(result);
  std::ostringstream md;
  md << "Sensors: " << joined(spec.sensors) << ". Cases: " << joined(spec.cases)
     << ". Pose noise: " << joined(spec.noises) << ".\n\n"
     << "Seeds " << joinedNumbers(spec.seeds) << ", gaps " << joinedNumbers(spec.gaps) << " s: " << all.size()
     << " cells, " << result.runs.size() << " frame pairs, " << fixed(result.wall_seconds, 0)
     << " s wall time (" << fixed(result.cpu_seconds, 0)
     << " s of CPU). Pipeline parameters: " << paramsLine(spec)
     << ", the same for every sensor (each frame's resolution estimated from its points).\n\n"
     << "SA: share of static points kept; DA: share of the points of movers at >= " << spec.slow_speed
     << " m/s (over the gap) removed, DA slow the same for slower movers (not in SA, DA, IoU or objects); "
        "AA = sqrt(SA DA); IoU of the moving points; objects: instances with >= 15 points within 30 m in "
        "frame A, correct when at least half of their points are on the right side. A cell pools its runs' "
        "points; overall and slice figures are means over cells.\n\n";

  sensorsAndCases(md, spec);
  md << "## Overall\n\n| " << scoreHeader() << " | cells |\n|---|---|---|---|---|---|---|\n| "
     << scoreColumns(overall) << " | " << overall.cells << " |\n\n";
  int sa_pass = 0, da_pass = 0, da_cells = 0;
  for (const auto& c : all) {
    sa_pass += c.score.sa() >= kCellSa;
    if (!std::isnan(c.score.da())) {
      ++da_cells;
      da_pass += c.score.da() >= kCellDa;
    }
  }
  auto verdict = [](bool ok) { return ok ? "met" : "**not met**"; };
  md << "Targets: every cell SA >= " << kCellSa << " (" << sa_pass << " of " << all.size()
     << " cells) and DA >= " << kCellDa << " (" << da_pass << " of " << da_cells
     << "): " << verdict(sa_pass == static_cast<int>(all.size()) && da_pass == da_cells)
     << "; overall SA >= " << kOverallSa << ", DA >= " << kOverallDa << ", objects >= " << kOverallObjects
     << " %: "
     << verdict(overall.sa >= kOverallSa && overall.da >= kOverallDa &&
                overall.object_accuracy >= kOverallObjects)
     << ".\n\n";

  md << "## By sensor\n\n";
  sliceTable(md, "sensor", all, spec.sensors, &Cell::sensor);
  md << "## By case\n\n";
  sliceTable(md, "case", all, spec.cases, &Cell::scenario);
  md << "## By pose noise\n\n";
  sliceTable(md, "pose noise", all, spec.noises, &Cell::noise);

  md << "## Worst cells by DA\n\n";
  worstTable(md, all, true, worst, spec.slow_speed);
  md << "\n## Worst cells by SA\n\n";
  worstTable(md, all, false, worst, spec.slow_speed);

  md << "\n## Every cell\n\n| sensor | case | pose noise | runs | " << scoreHeader()
     << " |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : all)
    md << "| " << c.sensor << " | " << c.scenario << " | " << c.noise << " | " << c.score.runs << " | "
       << scoreColumns(c.score) << " |\n";
  return md.str();
}

nlohmann::json matrixJson(const MatrixResult& result) {
  using nlohmann::json;
  const MatrixSpec& spec = result.spec;
  json runs = json::array();
  for (const auto& r : result.runs) {
    json objects = json::array();
    for (const auto& o : r.objects)
      objects.push_back({{"name", o.name},
                         {"semantic", o.semantic},
                         {"moving", o.moving},
                         {"speed", o.speed},
                         {"points", o.points},
                         {"removed", o.removed}});
    const auto& e = r.eval;
    runs.push_back({{"sensor", r.sensor},
                    {"case", r.scenario},
                    {"noise", r.noise},
                    {"seed", r.seed},
                    {"gap", r.gap},
                    {"points_a", r.points_a},
                    {"pipeline_ms", r.pipeline_ms},
                    {"sa", e.sa},
                    {"da", e.gt_dynamic ? json(e.da) : json(nullptr)},
                    {"slow_da", e.gt_slow ? json(e.slow_da) : json(nullptr)},
                    {"iou", e.iou},
                    {"object_accuracy", e.object_accuracy},
                    {"gt_static", e.gt_static},
                    {"static_removed", e.static_removed},
                    {"gt_dynamic", e.gt_dynamic},
                    {"dynamic_found", e.dynamic_found},
                    {"gt_slow", e.gt_slow},
                    {"slow_found", e.slow_found},
                    {"objects_counted", e.objects},
                    {"objects_correct", e.objects_correct},
                    {"objects", objects},
                    {"warnings", r.warnings}});
  }
  json cell_list = json::array();
  for (const auto& c : matrixCells(result))
    cell_list.push_back({{"sensor", c.sensor},
                         {"case", c.scenario},
                         {"noise", c.noise},
                         {"runs", c.score.runs},
                         {"sa", numberOrNull(c.score.sa())},
                         {"da", numberOrNull(c.score.da())},
                         {"slow_da", numberOrNull(c.score.slowDa())},
                         {"aa", numberOrNull(c.score.aa())},
                         {"iou", numberOrNull(c.score.iou())},
                         {"object_accuracy", numberOrNull(c.score.objectAccuracy())}});
  return {{"spec",
           {{"sensors", spec.sensors},
            {"cases", spec.cases},
            {"noises", spec.noises},
            {"seeds", spec.seeds},
            {"gaps", spec.gaps},
            {"params", toJson(spec.params)},
            {"slow_speed", spec.slow_speed}}},
          {"wall_seconds", result.wall_seconds},
          {"cpu_seconds", result.cpu_seconds},
          {"overall", summaryJson(summarize(result))},
          {"cells", cell_list},
          {"runs", runs}};
}

std::string sensitivityMarkdown(const MatrixSpec& spec, const SensitivityResult& result) {
  std::ostringstream md;
  md << "Each parameter scaled from " << paramsLine(spec) << " on the matrix of " << joined(spec.sensors)
     << " x " << spec.cases.size() << " cases x " << joined(spec.noises) << ", seeds "
     << joinedNumbers(spec.seeds) << ", gaps " << joinedNumbers(spec.gaps) << " s ("
     << fixed(result.wall_seconds, 0) << " s). Base: overall SA " << fixed(result.base.sa) << ", DA "
     << fixed(result.base.da)
     << ". Changes of more than 3 points are in bold; – : the scaled value equals the default.\n\n| "
        "parameter | "
        "default";
  for (const double f : result.factors) md << " | x" << f << " | ΔSA | ΔDA";
  md << " |\n|---|---";
  for (std::size_t i = 0; i < result.factors.size(); ++i) md << "|---|---|---";
  md << "|\n";
  auto delta = [](double v, double base) {
    const double d = v - base;
    const std::string text = (d >= 0 ? "+" : "") + fixed(d);
    return std::abs(d) > 3.0 ? "**" + text + "**" : text;
  };
  for (const auto& row : result.rows) {
    std::ostringstream base;
    base << row.base_value;
    md << "| " << row.key << " | " << base.str();
    for (std::size_t i = 0; i < row.values.size(); ++i) {
      if (std::isnan(row.values[i])) {
        md << " | – | – | –";
        continue;
      }
      std::ostringstream value;
      value << row.values[i];
      md << " | " << value.str() << " | " << delta(row.scores[i].sa, result.base.sa) << " | "
         << delta(row.scores[i].da, result.base.da);
    }
    md << " |\n";
  }
  return md.str();
}

}  // namespace dor::sim
