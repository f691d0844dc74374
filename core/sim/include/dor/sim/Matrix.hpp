#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dor/core/Evaluation.hpp"
#include "dor/core/Params.hpp"

namespace dor::sim {

// The scenario matrix: every sensor profile x traffic case x pose noise level (a cell), each
// run over seeds and frame gaps, generated and scored in-process.

// Seeds to tune on and seeds to report; disjoint, so that reported figures are not tuned ones.
const std::vector<uint32_t>& tuningSeeds();  // 1, 2, 3
const std::vector<uint32_t>& reportSeeds();  // 101, 102, 103

// An error of the B-to-A transform handed to the pipeline: a translation of exactly
// `translation` m and a rotation of exactly `rotation_deg` about directions drawn per run.
struct PoseNoise {
  std::string name;  // "none", "5cm-0.1deg", "20cm-0.3deg"
  double translation = 0.0;
  double rotation_deg = 0.0;
};
const std::vector<PoseNoise>& poseNoiseLevels();
// Throws std::invalid_argument naming the known levels.
const PoseNoise& poseNoise(const std::string& name);
// noisy = error * b_to_a, the error drawn from `seed`.
Eigen::Matrix4d perturbTransform(const Eigen::Matrix4d& b_to_a, const PoseNoise& noise, uint64_t seed);

struct MatrixSpec {
  std::vector<std::string> sensors, cases, noises;  // names, see sensorProfiles(), scenarios()
  std::vector<uint32_t> seeds = tuningSeeds();
  std::vector<double> gaps = {0.1, 0.3, 0.5};  // s between frame A (t = 0) and B
  PipelineParams params;
  double slow_speed = 1.0;  // m/s, movers slower over the gap are scored apart (slow DA)
  // The spec as the default matrix has it: every sensor, case and noise level.
  static MatrixSpec full();
  // A few cells, for tests and a first look: 2 sensors, 3 cases, no pose noise, 1 seed, 1 gap.
  static MatrixSpec quick();
};

// One ground-truth object of frame A within 30 m: every mover, and the static objects that count
// in the object accuracy (>= 15 points) or lost points.
struct ObjectRun {
  std::string name;
  uint16_t semantic = 0;
  bool moving = false;
  double speed = 0.0;  // m/s, its displacement between the frames over the gap
  int points = 0, removed = 0;
};

// One frame pair through the pipeline.
struct MatrixRun {
  std::string sensor, scenario, noise;
  uint32_t seed = 0;
  double gap = 0.0;
  Evaluation eval;  // DA over movers at >= slow_speed; slower ones in slow_da
  std::vector<ObjectRun> objects;
  std::vector<std::string> warnings;
  std::size_t points_a = 0;
  double pipeline_ms = 0.0;
};

// Scores pooled over runs: point counts summed, then the shares taken.
struct Score {
  int runs = 0;
  std::size_t gt_static = 0, static_removed = 0, gt_dynamic = 0, dynamic_found = 0, gt_slow = 0,
              slow_found = 0;
  int objects = 0, objects_correct = 0;
  void add(const Evaluation& e);
  double sa() const;
  double da() const;      // NaN without movers at >= slow_speed
  double slowDa() const;  // NaN without slow movers
  double aa() const;
  double iou() const;
  double objectAccuracy() const;
};

struct MatrixResult {
  MatrixSpec spec;
  std::vector<MatrixRun> runs;  // ordered by sensor, case, noise, seed, gap
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // of the whole process while it ran, every thread
};

// `progress(done, total)` is called after each run, from worker threads.
using MatrixProgress = std::function<void(std::size_t done, std::size_t total)>;

// Generates each (sensor, case, seed) once at t = 0 and every gap, then runs the pipeline on
// each pair, TBB-parallel over both. Throws std::invalid_argument on unknown names or bad params.
MatrixResult runMatrix(const MatrixSpec& spec, const MatrixProgress& progress = {});
// The same generated pairs through the pipeline once per parameter set (spec.params unused):
// one result per set, in order.
std::vector<MatrixResult> runMatrix(const MatrixSpec& spec, const std::vector<PipelineParams>& variants,
                                    const MatrixProgress& progress = {});

// Markdown: how it was run, overall scores, per sensor / case / noise, every cell, and the worst
// cells (lowest DA, lowest SA) with their worst objects. `worst`: cells listed in each.
std::string matrixMarkdown(const MatrixResult& result, int worst = 10);
// Every run's numbers and objects, the spec and the overall scores.
nlohmann::json matrixJson(const MatrixResult& result);

// Overall score: the mean over cells of each cell's pooled score (cells without movers left out
// of DA), so that every sensor x case x noise cell weighs the same.
struct Summary {
  double sa = 0, da = 0, slow_da = 0, aa = 0, iou = 0, object_accuracy = 0;
  int cells = 0;
};
Summary summarize(const MatrixResult& result);

// Sensitivity: every numeric parameter of `groups` ("change", "decision"; bools left out) at
// `factors` (0.8, 1.2) times its default, on the same pairs; Markdown table of the overall SA and
// DA against the defaults' run.
struct SensitivityRow {
  std::string key;
  double base_value = 0;
  std::vector<double> values;  // per factor; NaN when the scaled value equals the default
  std::vector<Summary> scores;
};
struct SensitivityResult {
  Summary base;
  std::vector<double> factors;
  std::vector<SensitivityRow> rows;
  double wall_seconds = 0.0;
};
SensitivityResult runSensitivity(const MatrixSpec& spec, const std::vector<std::string>& groups,
                                 const std::vector<double>& factors, const MatrixProgress& progress = {});
std::string sensitivityMarkdown(const MatrixSpec& spec, const SensitivityResult& result);

}  // namespace dor::sim
