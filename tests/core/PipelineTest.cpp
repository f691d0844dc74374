#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <random>

#include "TestScenes.hpp"
#include "dor/core/Evaluation.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/Pipeline.hpp"
#include "dor/sim/Sequence.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Report.hpp"
#include "dor/core/Stages.hpp"

#include <nlohmann/json.hpp>

using namespace dor;
namespace fs = std::filesystem;

namespace {

// A street seen twice: ground, a parked box, a box that drives 6 m along x. B's sensor moved
// 3 m forward and turned 5 degrees; B's points are in B's own coordinates.
struct Scene {
  FramePair pair;
  std::vector<int> movingA;  // indices in A of the moving box
  std::vector<int> parkedA;
};

Scene makeScene() {
  std::mt19937 rng(7);
  Scene scene;
  Cloud a, worldB;
  test::addPlane(a, 20, 0.25f, -1.7f, 0.01f, rng);
  worldB = a;
  auto addTracked = [](Cloud& c, std::vector<int>* track, auto&& add) {
    const std::size_t before = c.size();
    add(c);
    if (track)
      for (std::size_t i = before; i < c.size(); ++i) track->push_back(static_cast<int>(i));
  };
  addTracked(a, &scene.parkedA, [](Cloud& c) { test::addBox(c, {10, -5, -0.4f}, {4, 2, 1.5f}, 0.1f); });
  addTracked(a, &scene.movingA, [](Cloud& c) { test::addBox(c, {5, 6, -0.4f}, {4, 2, 1.5f}, 0.1f); });
  test::addBox(worldB, {10, -5, -0.4f}, {4, 2, 1.5f}, 0.1f);
  test::addBox(worldB, {11, 6, -0.4f}, {4, 2, 1.5f}, 0.1f);
  // A NaN in A's input: labels must still be indexed by the original points.
  a.push_back(Point{NAN, NAN, NAN, 0});

  Eigen::Isometry3d bToA = Eigen::Isometry3d::Identity();
  bToA.translate(Eigen::Vector3d(3, 0, 0))
      .rotate(Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitZ()));
  const auto b = transformCloud(worldB, bToA.inverse().matrix());
  scene.pair.a = test::frameOf(a, "scene A");
  scene.pair.b = test::frameOf(*b, "scene B");
  scene.pair.b_to_a = bToA.matrix();
  return scene;
}

}  // namespace

TEST(Pipeline, RemovesTheMovingBoxKeepsTheParkedOne) {
  const Scene scene = makeScene();
  const auto r = runPipeline(scene.pair, PipelineParams{});
  ASSERT_EQ(r.a.labels.size(), scene.pair.a.size());
  ASSERT_EQ(r.b.labels.size(), scene.pair.b.size());
  std::size_t movingRemoved = 0, parkedRemoved = 0;
  for (int i : scene.movingA) movingRemoved += r.a.labels[static_cast<std::size_t>(i)] == 3;
  for (int i : scene.parkedA) parkedRemoved += r.a.labels[static_cast<std::size_t>(i)] == 3;
  EXPECT_GE(movingRemoved, scene.movingA.size() * 95 / 100);
  EXPECT_EQ(parkedRemoved, 0u);
  // The only dynamic points of A are the moving box's.
  EXPECT_EQ(r.count(r.a, PointLabel::Dynamic), movingRemoved);
  EXPECT_EQ(r.a.labels.back(), static_cast<std::uint8_t>(PointLabel::Noise));  // the NaN
  EXPECT_GT(r.count(r.a, PointLabel::Ground), 20000u);
  // One dynamic cluster in A and one in B, whole.
  int dynamicA = 0, dynamicB = 0;
  for (const auto& c : r.clusters) (c.frame == 0 ? dynamicA : dynamicB) += c.dynamic;
  EXPECT_EQ(dynamicA, 1);
  EXPECT_EQ(dynamicB, 1);
  for (const auto& c : r.clusters) {
    if (!c.dynamic || c.frame != 0) continue;
    EXPECT_NEAR(c.centroid.x(), 5, 0.3);
    EXPECT_NEAR(c.centroid.y(), 6, 0.3);
    EXPECT_GT(c.vacated_share, 0.7);  // the underside lies within two leaves of the ground
  }
  // The static scene keeps the ground and the parked box.
  const auto staticScene = r.staticScene(scene.pair.a, true);
  EXPECT_EQ(staticScene->size(), scene.pair.a.size() - 1 - movingRemoved);
  ASSERT_EQ(r.stages.size(), IncrementalPipeline::kStages.size());
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Pipeline, WithoutMotionCompensationTheWholeSceneLooksShiftedAndItIsWarned) {
  Scene scene = makeScene();
  scene.pair.b_to_a = Eigen::Matrix4d::Identity();  // the ego drove 3 m and turned 5 degrees
  const auto r = runPipeline(scene.pair, PipelineParams{});
  EXPECT_GT(r.background_shift.norm(), 1.0);
  EXPECT_TRUE(std::any_of(r.warnings.begin(), r.warnings.end(),
                          [](const std::string& w) { return w.find("looks off") != std::string::npos; }));
}

TEST(Pipeline, InvalidParametersThrow) {
  PipelineParams p;
  p.cluster.tolerance = -1;
  EXPECT_THROW(runPipeline(makeScene().pair, p), std::invalid_argument);
}

TEST(Pipeline, IncrementalRunRecomputesOnlyDownstreamStages) {
  IncrementalPipeline pipeline(std::make_shared<const FramePair>(makeScene().pair));
  PipelineParams p;
  const auto first = pipeline.run(p);
  EXPECT_EQ(pipeline.lastRecomputed().size(), IncrementalPipeline::kStages.size());

  // The octree leaf size is not used with visibility on, so only the decision is redone.
  p.change.octree.resolution = 0.4;
  pipeline.run(p);
  EXPECT_EQ(pipeline.lastRecomputed(), (std::vector<std::string>{"decision"}));
  p.change.visibility.match_tolerance = 0.25;
  pipeline.run(p);
  EXPECT_EQ(pipeline.lastRecomputed(), (std::vector<std::string>{"change", "decision"}));
  p.change.visibility.enabled = false;
  pipeline.run(p);
  EXPECT_EQ(pipeline.lastRecomputed(), (std::vector<std::string>{"change", "decision"}));
  p.change.octree.resolution = 0.3;
  pipeline.run(p);
  EXPECT_EQ(pipeline.lastRecomputed(), (std::vector<std::string>{"change", "decision"}));
  p.decision.evidence.vacated_share = 0.99;
  pipeline.run(p);
  EXPECT_EQ(pipeline.lastRecomputed(), (std::vector<std::string>{"decision"}));
  p.cluster.tolerance = 0.6;
  pipeline.run(p);
  EXPECT_EQ(pipeline.lastRecomputed(), (std::vector<std::string>{"clusters", "change", "decision"}));

  // The incremental result equals a fresh run with the same parameters.
  const auto fresh = runPipeline(pipeline.pair(), p);
  const auto again = pipeline.run(p);
  EXPECT_EQ(again.a.labels, fresh.a.labels);
  EXPECT_EQ(again.b.labels, fresh.b.labels);
}

// A margin of the visibility test changed: the change stage keeps its images, matches and tracks
// and judges anew only what was unmatched; the result is a fresh run's. Also on a pair whose
// transform is off by 40 cm, where B is judged through the corrected one.
TEST(Pipeline, AMarginChangeGivesAFreshRunsResult) {
  sim::SceneConfig config;
  config.lidar.points_scale = 0.25;
  const auto sequence = sim::generateSequence(config);
  for (const bool offset : {false, true}) {
    FramePair pair;
    pair.a = sequence.frames[0].frame;
    pair.b = sequence.frames[1].frame;
    pair.b_to_a = sequence.transformBToA(0, 1);
    if (offset) pair.b_to_a(0, 3) += 0.4;
    IncrementalPipeline pipeline(std::make_shared<const FramePair>(pair));
    PipelineParams p;
    EXPECT_EQ(!pipeline.run(p).transform_correction.isIdentity(), offset);
    for (const double margin : {0.05, 1.0, 0.3}) {
      p.change.visibility.margin = margin;
      const auto again = pipeline.run(p);
      EXPECT_EQ(pipeline.lastRecomputed(), (std::vector<std::string>{"change", "decision"}));
      const auto fresh = runPipeline(pair, p);
      EXPECT_EQ(again.a.labels, fresh.a.labels) << "margin " << margin;
      EXPECT_EQ(again.b.labels, fresh.b.labels) << "margin " << margin;
      EXPECT_TRUE(again.transform_correction.isApprox(fresh.transform_correction));
      ASSERT_EQ(again.clusters.size(), fresh.clusters.size());
      for (std::size_t k = 0; k < fresh.clusters.size(); ++k) {
        EXPECT_EQ(again.clusters[k].vacated, fresh.clusters[k].vacated) << "margin " << margin;
        EXPECT_EQ(again.clusters[k].observed, fresh.clusters[k].observed) << "margin " << margin;
        EXPECT_EQ(again.clusters[k].occluded, fresh.clusters[k].occluded) << "margin " << margin;
      }
    }
  }
}

TEST(Pipeline, CancelStopsBetweenStages) {
  struct CancelAfterOutliers : ProgressObserver {
    std::vector<std::string> seen;
    void stageStarted(const std::string& s) override { seen.push_back(s); }
    bool cancelRequested() const override { return seen.size() >= 2; }
  } progress;
  EXPECT_THROW(runPipeline(makeScene().pair, PipelineParams{}, &progress), Cancelled);
  EXPECT_EQ(progress.seen, (std::vector<std::string>{"motion", "outliers"}));
}

TEST(Pipeline, OutputsAndOverride) {
  const Scene scene = makeScene();
  PipelineParams params;
  auto r = runPipeline(scene.pair, params);
  const fs::path dir = fs::temp_directory_path() / "dor_pipeline_outputs";
  fs::remove_all(dir);
  writeRunOutputs(dir.string(), scene.pair, r, params);
  for (const char* name : {"static_a.pcd", "dynamic_a.pcd", "labels_a.bin", "labels_b.bin", "report.json"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_EQ(readLabels((dir / "labels_a.bin").string()), r.a.labels);
  const auto removed = readFrame((dir / "dynamic_a.pcd").string());
  EXPECT_EQ(removed.size(), r.count(r.a, PointLabel::Dynamic));
  const auto report = nlohmann::json::parse(std::ifstream(dir / "report.json"));
  EXPECT_EQ(report["clusters"].size(), r.clusters.size());
  EXPECT_EQ(report["parameters"], toJson(params));

  // Keeping the dynamic cluster by hand puts its points back into the static scene.
  for (const auto& c : r.clusters)
    if (c.dynamic && c.frame == 0) overrideClusterDecision(r, c.id, false);
  EXPECT_EQ(r.count(r.a, PointLabel::Dynamic), 0u);
  EXPECT_EQ(r.staticScene(scene.pair.a, true)->size(), scene.pair.a.size() - 1);
  fs::remove_all(dir);
}

TEST(Inputs, WithoutTransformRegistrationOrIdentityWithAWarning) {
  const fs::path dir = fs::temp_directory_path() / "dor_inputs_test";
  fs::create_directories(dir);
  const Scene scene = makeScene();
  writeKittiBin((dir / "a.bin").string(), *scene.pair.a.cloud);
  writeKittiBin((dir / "b.bin").string(), *scene.pair.b.cloud);
  InputSpec spec;
  spec.a = (dir / "a.bin").string();
  spec.b = (dir / "b.bin").string();
  spec.align = InputSpec::Align::Off;
  auto pair = loadFramePair(spec);
  EXPECT_TRUE(pair.b_to_a.isIdentity());
  EXPECT_EQ(pair.transform.source, "identity");
  ASSERT_EQ(pair.warnings.size(), 2u);  // A's NaN point dropped, and the identity
  EXPECT_NE(pair.warnings[0].find("1 with NaN"), std::string::npos);
  EXPECT_NE(pair.warnings[1].find("identity"), std::string::npos);
  spec.align = InputSpec::Align::Auto;  // the default: register instead
  EXPECT_TRUE(loadFramePair(spec).transform.registered);
  spec.sensor_origin = Eigen::Vector3f(1.35f, 0, 1.6f);
  pair = loadFramePair(spec);
  EXPECT_FLOAT_EQ(pair.b.sensor_origin.z(), 1.6f);
  fs::remove_all(dir);
}

TEST(Inputs, APcdViewpointIsAWorldPoseOrTheSensorOrigin) {
  const fs::path dir = fs::temp_directory_path() / "dor_viewpoint_test";
  fs::create_directories(dir);
  const Scene scene = makeScene();
  // Both clouds in a vehicle frame, the LiDAR 1.35 m forward and 1.6 m up.
  for (const auto& [name, frame] : {std::pair{"a.pcd", &scene.pair.a}, std::pair{"b.pcd", &scene.pair.b}}) {
    Cloud cloud = *frame->cloud;
    cloud.sensor_origin_ = Eigen::Vector4f(1.35f, 0, 1.6f, 0);
    pcl::io::savePCDFileBinary((dir / name).string(), cloud);
  }
  InputSpec spec;
  spec.a = (dir / "a.pcd").string();
  spec.b = (dir / "b.pcd").string();
  spec.align = InputSpec::Align::Off;
  // As world poses, the two equal viewpoints say the sensor did not move.
  auto pair = loadFramePair(spec);
  EXPECT_EQ(pair.transform.source, "PCD viewpoints");
  EXPECT_TRUE(pair.b_to_a.isIdentity(1e-9));
  EXPECT_TRUE(pair.a.sensor_origin.isZero());
  // As places in the files' own coordinates, they are the sensor origins.
  spec.viewpoint = InputSpec::Viewpoint::Origin;
  pair = loadFramePair(spec);
  EXPECT_EQ(pair.transform.source, "identity");
  for (const Frame* f : {&pair.a, &pair.b}) {
    EXPECT_FLOAT_EQ(f->sensor_origin.x(), 1.35f);
    EXPECT_FLOAT_EQ(f->sensor_origin.z(), 1.6f);
  }
  spec.sensor_origin = Eigen::Vector3f(0, 0, 2);  // the option still wins
  EXPECT_FLOAT_EQ(loadFramePair(spec).a.sensor_origin.z(), 2.f);
  fs::remove_all(dir);
}
