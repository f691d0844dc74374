// Which clusters a run got wrong against ground truth, and why it decided so: for tuning the
// decision. Prints; asserts nothing.
//   dor_explain SEQ_DIR I J        a KITTI-style sequence with labels/ for scan I
//   dor_explain --demo SEED GAP [curve] [beams=N] [KEY=VALUE...]   the generated street (straight or
//     curved), frames 0 and 1
//   dor_explain --scenario SENSOR CASE SEED GAP [noise=LEVEL] [KEY=VALUE...]   a run of `dor matrix`,
//     with the transform error the matrix draws for it at that pose noise level
// Clusters of both frames are shown where frame B has labels.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>

#include "dor/core/Evaluation.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/Kitti.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/sim/Matrix.hpp"
#include "dor/sim/Random.hpp"
#include "dor/sim/Scenarios.hpp"
#include "dor/sim/SensorProfile.hpp"
#include "dor/sim/Sequence.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: dor_explain SEQ_DIR I J | --demo SEED GAP [curve] [beams=N] [KEY=VALUE...] | "
                 "--scenario SENSOR CASE SEED GAP "
                 "[noise=LEVEL] [KEY=VALUE...]\n");
    return 2;
  }
  dor::FramePair pair;
  std::vector<std::uint32_t> truth, truthB;
  std::map<std::uint32_t, std::string> names;  // by instance, for generated scenes
  dor::PipelineParams params;
  std::optional<Eigen::Matrix4d> trueBToA;  // where the scene knows it: the transform without noise
  if (std::string(argv[1]) == "--scenario" && argc >= 6) {
    const double gap = std::stod(argv[5]);
    // The sequence `dor matrix` generates, A and one frame per default gap: the sensor's noise
    // and dropout of B are drawn in that order, so a sequence of A and B alone is another scan.
    const std::vector<double> gaps = dor::sim::MatrixSpec{}.gaps;
    const auto gapIndex = static_cast<std::uint64_t>(
        std::min_element(gaps.begin(), gaps.end(),
                         [&](double x, double y) { return std::abs(x - gap) < std::abs(y - gap); }) -
        gaps.begin());
    const bool matrixGap = std::abs(gaps[gapIndex] - gap) < 1e-9;
    std::vector<double> times = {0.0};
    if (matrixGap)
      times.insert(times.end(), gaps.begin(), gaps.end());
    else
      times.push_back(gap);
    const int b = matrixGap ? static_cast<int>(gapIndex) + 1 : 1;
    const auto seq = dor::sim::generateScenario(argv[3], static_cast<std::uint32_t>(std::stoul(argv[4])),
                                                dor::sim::sensorProfile(argv[2]), times);
    pair.a = seq.frames[0].frame;
    pair.b = seq.frames[static_cast<std::size_t>(b)].frame;
    pair.b_to_a = seq.transformBToA(0, b);
    trueBToA = pair.b_to_a;
    truth = seq.frames[0].labels;
    truthB = seq.frames[static_cast<std::size_t>(b)].labels;
    for (const auto& o : seq.objects) names[o.instance] = o.name;
    for (int k = 6; k < argc; ++k) {
      const std::string set = argv[k];
      const auto eq = set.find('=');
      if (set.substr(0, eq) != "noise") {
        dor::setParam(params, set.substr(0, eq), std::stod(set.substr(eq + 1)));
        continue;
      }
      // The transform error `dor matrix` draws for this cell (its default gaps and noise levels).
      const auto& levels = dor::sim::poseNoiseLevels();
      const auto level = std::find_if(levels.begin(), levels.end(), [&](const dor::sim::PoseNoise& n) {
        return n.name == set.substr(eq + 1);
      });
      if (level == levels.end()) throw std::invalid_argument("unknown pose noise " + set.substr(eq + 1));
      const std::uint64_t key =
          dor::sim::hashKeys(std::stoul(argv[4]), dor::sim::hashName(std::string(argv[2]) + "|" + argv[3]),
                             static_cast<std::uint64_t>(level - levels.begin()), gapIndex);
      pair.b_to_a = dor::sim::perturbTransform(pair.b_to_a, *level, key);
    }
  } else if (std::string(argv[1]) == "--demo") {
    dor::sim::SceneConfig config;
    config.seed = static_cast<std::uint32_t>(std::stoul(argv[2]));
    config.gap = std::stod(argv[3]);
    for (int k = 4; k < argc; ++k) {
      const std::string arg = argv[k];
      const auto eq = arg.find('=');
      if (arg == "curve")
        config.motion = dor::sim::SceneConfig::Motion::Curve;
      else if (arg.rfind("beams=", 0) == 0)
        config.lidar.beams = std::stoi(arg.substr(6));
      else if (eq != std::string::npos)
        dor::setParam(params, arg.substr(0, eq), std::stod(arg.substr(eq + 1)));
    }
    const auto seq = dor::sim::generateSequence(config);
    pair.a = seq.frames[0].frame;
    pair.b = seq.frames[1].frame;
    pair.b_to_a = seq.transformBToA(0, 1);
    truth = seq.frames[0].labels;
  } else {
    dor::InputSpec spec;
    spec.kitti = argv[1];
    spec.index_a = std::stoul(argv[2]);
    spec.index_b = std::stoul(argv[3]);
    pair = dor::loadFramePair(spec);
    truth = dor::readSemanticKittiLabels(*dor::openKittiSequence(argv[1]).labelPath(spec.index_a));
  }
  const auto result = dor::runPipeline(pair, params);
  const auto eval = dor::evaluate(result.a.labels, truth, pair.a.cloud.get());
  std::printf("SA %.2f DA %.2f IoU %.2f objects %d/%d\n", eval.sa, eval.da, eval.iou, eval.objects_correct,
              eval.objects);
  // The transform's error before and after the change stage's correction, as the offsets it gives
  // a point on the ground 20 m ahead and 20 m to the left (x, y, z in cm).
  const auto describeError = [](const char* what, const Eigen::Matrix4d& error) {
    std::printf("%s:", what);
    for (const Eigen::Vector4d& p : {Eigen::Vector4d(20, 0, -1.7, 1), Eigen::Vector4d(0, 20, -1.7, 1)}) {
      const Eigen::Vector3d d = 100 * (error * p - p).head<3>();
      std::printf(" (%.0f, %.0f, %.0f)", d.x(), d.y(), d.z());
    }
    std::printf(" cm\n");
  };
  if (trueBToA) {
    describeError("transform error drawn", pair.b_to_a * trueBToA->inverse());
    describeError("after the correction", result.b_to_a * trueBToA->inverse());
  }
  // Per cluster: its points that are truly moving and truly static (B's only where B has labels).
  std::map<int, std::pair<int, int>> counts;  // id -> (moving, static)
  for (const auto& c : result.clusters) {
    const auto& labels = c.frame == 0 ? truth : truthB;
    for (int i : c.indices)
      if (static_cast<std::size_t>(i) < labels.size())
        (dor::isMovingClass(labels[static_cast<std::size_t>(i)] & 0xFFFF) ? counts[c.id].first
                                                                          : counts[c.id].second)++;
  }
  // The objects a cluster holds, most points first: "parked-right-1 230, building-9 12".
  const auto objectsOf = [&](const dor::Cluster& c) {
    const auto& labels = c.frame == 0 ? truth : truthB;
    std::map<std::uint32_t, int> count;
    for (int i : c.indices)
      if (static_cast<std::size_t>(i) < labels.size()) ++count[labels[static_cast<std::size_t>(i)] >> 16];
    std::vector<std::pair<int, std::uint32_t>> ranked;
    for (const auto& [instance, n] : count) ranked.emplace_back(-n, instance);
    std::sort(ranked.begin(), ranked.end());
    std::string out;
    for (std::size_t k = 0; k < ranked.size() && k < 3; ++k) {
      const auto name = names.find(ranked[k].second);
      out += (k ? ", " : "") +
             (name != names.end() ? name->second : "instance " + std::to_string(ranked[k].second)) + " " +
             std::to_string(-ranked[k].first);
    }
    return out;
  };
  // DOR_EXPLAIN_OBJECT=truck-overtaking also shows the clusters holding that object, right or wrong.
  const char* object = std::getenv("DOR_EXPLAIN_OBJECT");
  const std::string wanted = object ? object : "";
  for (const int frame : {0, 1}) {
    if (frame == 1 && truthB.empty()) break;
    if (!wanted.empty()) {
      // Where the object's points went: by label, and how many sit in a cluster.
      const auto& labels = frame == 0 ? truth : truthB;
      const auto& out = frame == 0 ? result.a : result.b;
      std::map<std::string, int> byLabel;
      int clustered = 0;
      for (std::size_t i = 0; i < labels.size(); ++i) {
        const auto name = names.find(labels[i] >> 16);
        if (name == names.end() || name->second != wanted) continue;
        ++byLabel[dor::labelName(static_cast<dor::PointLabel>(out.labels[i]))];
        clustered += out.cluster[i] >= 0;
      }
      std::printf("\n%s in %s:", wanted.c_str(), frame == 0 ? "A" : "B");
      for (const auto& [label, n] : byLabel) std::printf(" %s %d", label.c_str(), n);
      std::printf(", %d in clusters\n", clustered);
    }
    for (const auto& c : result.clusters) {
      if (c.frame != frame) continue;
      const auto [moving, still] = counts[c.id];
      const bool wrong = c.dynamic ? still > moving : moving > still;
      const bool shown = !wanted.empty() && objectsOf(c).find(wanted) != std::string::npos;
      if (!shown && !wrong && !(c.dynamic && still > 0) && !(!c.dynamic && moving > 0)) continue;
      std::printf("\n%s cluster %d: %zu points (%d moving, %d static) at %.1f m, %s%s\n  %s\n",
                  frame == 0 ? "A's" : "B's", c.id, c.indices.size(), moving, still, c.range,
                  c.dynamic ? "REMOVED" : "KEPT", names.empty() ? "" : (" [" + objectsOf(c) + "]").c_str(),
                  c.reason.c_str());
      if (c.match >= 0) {
        const auto& partner = result.clusters[static_cast<std::size_t>(c.match)];
        std::printf("  tracked onto %s cluster %d (%zu points%s), %s\n", frame == 0 ? "B's" : "A's",
                    partner.id, partner.indices.size(),
                    names.empty() ? "" : (": " + objectsOf(partner)).c_str(), partner.reason.c_str());
      }
    }
  }
  // Moving points no cluster holds.
  int loose = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    loose += dor::isMovingClass(truth[i] & 0xFFFF) && result.a.cluster[i] < 0 &&
             result.a.labels[i] != static_cast<std::uint8_t>(dor::PointLabel::Dynamic);
  std::printf("\nmoving points in no cluster and kept: %d\n", loose);
  return 0;
}
