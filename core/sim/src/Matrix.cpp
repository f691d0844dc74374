#include "dor/sim/Matrix.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "FindByName.hpp"
#include "MatrixScores.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/sim/Random.hpp"
#include "dor/sim/Scenarios.hpp"

namespace dor::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double share(std::size_t part, std::size_t whole) {
  return whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : kNaN;
}

Eigen::Vector3d randomDirection(Rng& rng) {
  Eigen::Vector3d d;
  do d = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  while (d.norm() < 1e-6);
  return d.normalized();
}

void checkNames(const MatrixSpec& spec) {
  for (const auto& s : spec.sensors) sensorProfile(s);
  for (const auto& n : spec.noises) poseNoise(n);
  for (const auto& c : spec.cases) findByName(scenarios(), c, "case");
  if (spec.sensors.empty() || spec.cases.empty() || spec.noises.empty() || spec.seeds.empty() ||
      spec.gaps.empty())
    throw std::invalid_argument("the matrix needs at least one sensor, case, noise level, seed and gap");
  for (const double g : spec.gaps)
    if (!(g > 0.0 && g <= 2.0)) throw std::invalid_argument("gaps must be in (0, 2] s");
}

// Runs one frame pair and scores frame A.
MatrixRun runPair(const GeneratedSequence& seq, int frame_b, const Eigen::Matrix4d& b_to_a,
                  const PipelineParams& params, double slow_speed) {
  FramePair pair;
  pair.a = seq.frames[0].frame;
  pair.b = seq.frames[static_cast<std::size_t>(frame_b)].frame;
  pair.b_to_a = b_to_a;
  const auto start = std::chrono::steady_clock::now();
  const PipelineResult result = runPipeline(pair, params);
  MatrixRun run;
  run.pipeline_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  run.points_a = pair.a.size();
  run.warnings = result.warnings;

  const double gap = seq.frames[static_cast<std::size_t>(frame_b)].time - seq.frames[0].time;
  std::map<uint16_t, std::pair<const ObjectInfo*, double>> objects;  // instance -> object, speed
  EvaluationOptions options;
  for (const auto& o : seq.objects) {
    const double speed = (o.poseAt(gap).block<3, 1>(0, 3) - o.poseAt(0.0).block<3, 1>(0, 3)).norm() / gap;
    objects[o.instance] = {&o, speed};
    if (o.moving && speed < slow_speed) options.slow_instances.push_back(o.instance);
  }
  run.eval = evaluate(result.a.labels, seq.frames[0].labels, pair.a.cloud.get(), options);
  // Every mover seen, and the static objects that count or lost points.
  for (const auto& inst : run.eval.instances) {
    if (!isMovingClass(inst.label) && inst.points < options.min_object_points && inst.removed == 0) continue;
    const auto it = objects.find(static_cast<uint16_t>(inst.label >> 16));
    if (it == objects.end()) continue;
    const auto& [object, speed] = it->second;
    run.objects.push_back({object->name, object->semantic, object->moving, speed, inst.points, inst.removed});
  }
  return run;
}

}  // namespace

const std::vector<uint32_t>& tuningSeeds() {
  static const std::vector<uint32_t> seeds = {1, 2, 3};
  return seeds;
}

const std::vector<uint32_t>& reportSeeds() {
  static const std::vector<uint32_t> seeds = {101, 102, 103};
  return seeds;
}

const std::vector<PoseNoise>& poseNoiseLevels() {
  static const std::vector<PoseNoise> levels = {
      {"none", 0.0, 0.0}, {"5cm-0.1deg", 0.05, 0.1}, {"20cm-0.3deg", 0.2, 0.3}};
  return levels;
}

const PoseNoise& poseNoise(const std::string& name) {
  return findByName(poseNoiseLevels(), name, "pose noise");
}

Eigen::Matrix4d perturbTransform(const Eigen::Matrix4d& b_to_a, const PoseNoise& noise, uint64_t seed) {
  if (noise.translation == 0.0 && noise.rotation_deg == 0.0) return b_to_a;
  Rng rng(seed);
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.translation() = noise.translation * randomDirection(rng);
  error.linear() = Eigen::AngleAxisd(noise.rotation_deg * kDeg, randomDirection(rng)).toRotationMatrix();
  return error.matrix() * b_to_a;
}

MatrixSpec MatrixSpec::full() {
  MatrixSpec spec;
  for (const auto& p : sensorProfiles()) spec.sensors.push_back(p.name);
  for (const auto& c : scenarios()) spec.cases.push_back(c.name);
  for (const auto& n : poseNoiseLevels()) spec.noises.push_back(n.name);
  return spec;
}

MatrixSpec MatrixSpec::quick() {
  MatrixSpec spec;
  spec.sensors = {"hdl-64e", "vlp-16"};
  spec.cases = {"ego-fast", "oncoming", "pedestrian-group"};
  spec.noises = {"none"};
  spec.seeds = {tuningSeeds().front()};
  spec.gaps = {0.1};
  return spec;
}

std::vector<MatrixResult> runMatrix(const MatrixSpec& spec, const std::vector<PipelineParams>& variants,
                                    const MatrixProgress& progress) {
  checkNames(spec);
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  // Every parameter set checked before anything runs.
  for (const auto& variant : variants) {
    const auto problems = variant.validate();
    if (!problems.empty()) throw std::invalid_argument(problems.front());
  }
  std::vector<double> gaps = spec.gaps;
  std::sort(gaps.begin(), gaps.end());
  gaps.erase(std::unique(gaps.begin(), gaps.end()), gaps.end());
  std::vector<double> times = {0.0};
  times.insert(times.end(), gaps.begin(), gaps.end());

  const std::size_t n_sensors = spec.sensors.size(), n_cases = spec.cases.size(),
                    n_noises = spec.noises.size(), n_seeds = spec.seeds.size(), n_gaps = gaps.size();
  const std::size_t per_variant = n_sensors * n_cases * n_noises * n_seeds * n_gaps;
  std::vector<MatrixResult> out(variants.size());
  for (std::size_t v = 0; v < variants.size(); ++v) {
    out[v].spec = spec;
    out[v].spec.params = variants[v];
    out[v].spec.gaps = gaps;
    out[v].runs.resize(per_variant);
  }
  std::atomic<std::size_t> done{0};
  const std::size_t total = per_variant * variants.size();

  const std::size_t tasks = n_sensors * n_cases * n_seeds;
  tbb::parallel_for(std::size_t{0}, tasks, [&](std::size_t task) {
    const std::size_t sensor = task / (n_cases * n_seeds), scenario = task / n_seeds % n_cases,
                      seed = task % n_seeds;
    const std::string& sensor_name = spec.sensors[sensor];
    const std::string& case_name = spec.cases[scenario];
    const GeneratedSequence seq =
        generateScenario(case_name, spec.seeds[seed], sensorProfile(sensor_name), times);
    tbb::parallel_for(std::size_t{0}, variants.size() * n_noises * n_gaps, [&](std::size_t job) {
      const std::size_t v = job / (n_noises * n_gaps), noise = job / n_gaps % n_noises, gap = job % n_gaps;
      const PoseNoise& level = poseNoise(spec.noises[noise]);
      const uint64_t key = hashKeys(spec.seeds[seed], hashName(sensor_name + "|" + case_name), noise, gap);
      const Eigen::Matrix4d b_to_a =
          perturbTransform(seq.transformBToA(0, static_cast<int>(gap) + 1), level, key);
      MatrixRun run = runPair(seq, static_cast<int>(gap) + 1, b_to_a, variants[v], spec.slow_speed);
      run.sensor = sensor_name;
      run.scenario = case_name;
      run.noise = level.name;
      run.seed = spec.seeds[seed];
      run.gap = gaps[gap];
      const std::size_t index =
          (((sensor * n_cases + scenario) * n_noises + noise) * n_seeds + seed) * n_gaps + gap;
      out[v].runs[index] = std::move(run);
      const std::size_t finished = ++done;
      if (progress) progress(finished, total);
    });
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  for (auto& r : out) {
    r.wall_seconds = wall;
    r.cpu_seconds = cpu;
  }
  return out;
}

MatrixResult runMatrix(const MatrixSpec& spec, const MatrixProgress& progress) {
  return std::move(runMatrix(spec, std::vector<PipelineParams>{spec.params}, progress).front());
}

void Score::add(const Evaluation& e) {
  ++runs;
  gt_static += e.gt_static;
  static_removed += e.static_removed;
  gt_dynamic += e.gt_dynamic;
  dynamic_found += e.dynamic_found;
  gt_slow += e.gt_slow;
  slow_found += e.slow_found;
  objects += e.objects;
  objects_correct += e.objects_correct;
}

double Score::sa() const {
  return gt_static ? share(gt_static - static_removed, gt_static) : 100.0;
}
double Score::da() const {
  return share(dynamic_found, gt_dynamic);
}
double Score::slowDa() const {
  return share(slow_found, gt_slow);
}
double Score::aa() const {
  return std::sqrt(sa() * da());
}
double Score::iou() const {
  return gt_dynamic ? share(dynamic_found, gt_dynamic + static_removed) : kNaN;
}
double Score::objectAccuracy() const {
  return share(static_cast<std::size_t>(objects_correct), static_cast<std::size_t>(objects));
}

std::vector<MatrixCell> matrixCells(const MatrixResult& result) {
  std::vector<MatrixCell> cells;
  std::map<std::string, std::size_t> index;
  for (const auto& run : result.runs) {
    const auto [it, inserted] =
        index.emplace(run.sensor + "|" + run.scenario + "|" + run.noise, cells.size());
    if (inserted) cells.push_back({run.sensor, run.scenario, run.noise, {}, {}});
    cells[it->second].score.add(run.eval);
    cells[it->second].runs.push_back(&run);
  }
  return cells;
}

Summary summarizeScores(const std::vector<const Score*>& scores) {
  Summary s;
  double* fields[] = {&s.sa, &s.da, &s.slow_da, &s.aa, &s.iou, &s.object_accuracy};
  int counts[6] = {};
  for (const Score* score : scores) {
    const double values[] = {score->sa(), score->da(),  score->slowDa(),
                             score->aa(), score->iou(), score->objectAccuracy()};
    for (int i = 0; i < 6; ++i) {
      if (std::isnan(values[i])) continue;
      *fields[i] += values[i];
      ++counts[i];
    }
  }
  for (int i = 0; i < 6; ++i) *fields[i] = counts[i] ? *fields[i] / counts[i] : kNaN;
  s.cells = static_cast<int>(scores.size());
  return s;
}

Summary summarize(const MatrixResult& result) {
  const auto cells = matrixCells(result);
  std::vector<const Score*> scores;
  for (const auto& c : cells) scores.push_back(&c.score);
  return summarizeScores(scores);
}

SensitivityResult runSensitivity(const MatrixSpec& spec, const std::vector<std::string>& groups,
                                 const std::vector<double>& factors, const MatrixProgress& progress) {
  SensitivityResult out;
  out.factors = factors;
  std::vector<PipelineParams> variants = {spec.params};
  for (const auto& info : paramInfos()) {
    const bool in_group = std::any_of(groups.begin(), groups.end(), [&](const std::string& g) {
      return info.key.compare(0, g.size() + 1, g + ".") == 0;
    });
    if (!in_group || info.type == ParamInfo::Type::Bool) continue;
    SensitivityRow row;
    row.key = info.key;
    row.base_value = getParam(spec.params, info.key);
    for (const double f : factors) {
      double value = std::clamp(row.base_value * f, info.min, info.max);
      if (info.type == ParamInfo::Type::Int) value = std::round(value);
      if (value == row.base_value) {
        row.values.push_back(kNaN);
        continue;
      }
      row.values.push_back(value);
      variants.push_back(spec.params);
      setParam(variants.back(), info.key, value);
    }
    out.rows.push_back(row);
  }
  const auto results = runMatrix(spec, variants, progress);
  out.base = summarize(results.front());
  out.wall_seconds = results.front().wall_seconds;
  std::size_t next = 1;
  for (auto& row : out.rows)
    for (const double value : row.values)
      row.scores.push_back(std::isnan(value) ? Summary{} : summarize(results[next++]));
  return out;
}

}  // namespace dor::sim
