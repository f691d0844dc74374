#include "dor/core/EgoMotion.hpp"

#include <gtest/gtest.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "dor/core/Kitti.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Stages.hpp"
#include "dor/core/Transforms.hpp"
#include "dor/sim/KittiWriter.hpp"
#include "dor/sim/Labels.hpp"
#include "dor/sim/Sequence.hpp"

namespace dor {
namespace {

namespace fs = std::filesystem;
using sim::SceneConfig;

constexpr double kMaxRotationDeg = 0.1;
constexpr double kMaxTranslation = 0.05;  // m

// Generated once per motion; generation is deterministic.
const sim::GeneratedSequence& pairOf(SceneConfig::Motion motion) {
  static const auto make = [](SceneConfig::Motion m) {
    SceneConfig config;
    config.motion = m;
    config.gap = 0.1;
    config.frames = 2;
    return sim::generateSequence(config);
  };
  static const sim::GeneratedSequence straight = make(SceneConfig::Motion::Straight);
  static const sim::GeneratedSequence curve = make(SceneConfig::Motion::Curve);
  return motion == SceneConfig::Motion::Straight ? straight : curve;
}

const char* nameOf(SceneConfig::Motion motion) {
  return motion == SceneConfig::Motion::Straight ? "straight" : "curve";
}

std::vector<ImuSample> imuOf(const sim::GeneratedSequence& seq) {
  std::vector<ImuSample> out;
  for (const auto& s : seq.imu) out.push_back({s.time, s.angular_velocity, s.linear_velocity});
  return out;
}

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("dor_ego_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  fs::path operator/(const std::string& name) const { return path_ / name; }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

// The message of the std::runtime_error `f` throws; fails the test when it does not throw.
template <class F>
std::string runtimeErrorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error";
  return {};
}

// ------------------------------------------------------------------------------------------ IMU

TEST(EgoMotionImu, RecoversTheTrueTransformOfGeneratedPairs) {
  for (const auto motion : {SceneConfig::Motion::Straight, SceneConfig::Motion::Curve}) {
    const auto& seq = pairOf(motion);
    const Eigen::Matrix4d truth = seq.transformBToA(0, 1);
    const Eigen::Matrix4d imu = integrateImu(imuOf(seq), seq.frames[0].time, seq.frames[1].time);
    const double rot = rotationErrorDeg(truth, imu), trans = translationError(truth, imu);
    std::cout << nameOf(motion) << " IMU: rotation error " << rot << " deg, translation error " << trans
              << " m\n";
    EXPECT_LT(rot, kMaxRotationDeg) << nameOf(motion);
    EXPECT_LT(trans, kMaxTranslation) << nameOf(motion);
  }
}

TEST(EgoMotionImu, ReadsWhatTheSimWrites) {
  const auto& seq = pairOf(SceneConfig::Motion::Curve);
  TempDir dir;
  sim::writeKittiSequence(seq, dir.str());
  const auto samples = readImuCsv((dir / "imu.csv").string());
  ASSERT_EQ(samples.size(), seq.imu.size());
  EXPECT_NEAR(samples.back().t, seq.imu.back().time, 1e-6);
  EXPECT_NEAR((samples[3].gyro - seq.imu[3].angular_velocity).norm(), 0.0, 1e-5);
  EXPECT_NEAR((samples[3].velocity - seq.imu[3].linear_velocity).norm(), 0.0, 1e-5);
  const Eigen::Matrix4d truth = seq.transformBToA(0, 1);
  const Eigen::Matrix4d imu = integrateImu(samples, seq.frames[0].time, seq.frames[1].time);
  EXPECT_LT(rotationErrorDeg(truth, imu), kMaxRotationDeg);
  EXPECT_LT(translationError(truth, imu), kMaxTranslation);
}

TEST(EgoMotionImu, ConstantRatesGiveTheCircularArc) {
  const double w = 0.4, v = 10.0;  // rad/s, m/s
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 20; ++k)
    samples.push_back({0.05 * k, Eigen::Vector3d(0, 0, w), Eigen::Vector3d(v, 0, 0)});
  // Ends between samples are interpolated.
  const double ta = 0.12, tb = 0.93, dt = tb - ta;
  Eigen::Matrix4d arc = Eigen::Matrix4d::Identity();
  arc.topLeftCorner<3, 3>() = Eigen::AngleAxisd(w * dt, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  arc.topRightCorner<3, 1>() = Eigen::Vector3d(v / w * std::sin(w * dt), v / w * (1 - std::cos(w * dt)), 0);
  const Eigen::Matrix4d T = integrateImu(samples, ta, tb);
  EXPECT_LT(rotationErrorDeg(arc, T), 1e-9);
  EXPECT_LT(translationError(arc, T), 1e-6);
  // Swapping the frames gives the inverse.
  EXPECT_LT(translationError(integrateImu(samples, tb, ta), arc.inverse()), 1e-6);
  EXPECT_EQ(integrateImu(samples, 0.5, 0.5), Eigen::Matrix4d::Identity());
}

TEST(EgoMotionImu, ThrowsWhenTheSamplesDoNotCoverTheFrames) {
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 10; ++k)
    samples.push_back({0.01 * k, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()});
  EXPECT_NO_THROW(integrateImu(samples, 0.0, 0.1));
  EXPECT_THROW(integrateImu(samples, 0.0, 0.2), std::invalid_argument);
  EXPECT_THROW(integrateImu(samples, -0.05, 0.1), std::invalid_argument);
  EXPECT_THROW(integrateImu({}, 0.0, 0.1), std::invalid_argument);
  std::swap(samples[2], samples[3]);
  EXPECT_THROW(integrateImu(samples, 0.0, 0.1), std::invalid_argument);
}

TEST(EgoMotionImu, ThrowsWhenFiniteRatesOverflowTheMotion) {
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 10; ++k)
    samples.push_back({0.01 * k, Eigen::Vector3d(0.0, 6e251, 0.59), Eigen::Vector3d::UnitX()});
  try {
    integrateImu(samples, 0.0, 0.1);
    FAIL() << "a rotation rate of 6e251 rad/s was integrated";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

TEST(EgoMotionImu, CsvReaderRejectsMalformedFilesNamingThem) {
  TempDir dir;
  const std::string header = "time,wx,wy,wz,vx,vy,vz\n";
  const std::string good = "0.00,0,0,0.1,9,0,0\n";
  struct Case {
    std::string text, where;
  };
  const std::vector<Case> cases = {
      {"t,wx,wy,wz,vx,vy,vz\n" + good, ":1:"},
      {"", ":1:"},
      {header + good + "0.01,0,0,0.1,9,0\n", ":3:"},
      {header + good + "0.01,0,0,0.1,9,0,0,7\n", ":3:"},
      {header + good + "0.01,0,zero,0.1,9,0,0\n", ":3:"},
      {header + good + "0.01,0,,0.1,9,0,0\n", ":3:"},
      {header + good + "0.01,0,0,0.1,9,0,nan\n", ":3:"},
      {header + good + good, ":3:"},  // time does not increase
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = writeText(dir / ("bad" + std::to_string(i) + ".csv"), cases[i].text);
    const std::string message = runtimeErrorOf([&] { readImuCsv(path); });
    EXPECT_NE(message.find(path + cases[i].where), std::string::npos) << message;
  }
  const std::string missing = (dir / "missing.csv").string();
  EXPECT_NE(runtimeErrorOf([&] { readImuCsv(missing); }).find(missing), std::string::npos);

  const auto samples =
      readImuCsv(writeText(dir / "good.csv", header + good + " 0.01 , 0, 0, 0.1, 9, 0, 0\r\n\n"));
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[1].t, 0.01);
  EXPECT_DOUBLE_EQ(samples[1].velocity.x(), 9.0);
}

// --------------------------------------------------------------------------------- registration

TEST(EgoMotionAlign, RecoversTheTrueTransformOfGeneratedPairsFromIdentity) {
  for (const auto motion : {SceneConfig::Motion::Straight, SceneConfig::Motion::Curve}) {
    const auto& seq = pairOf(motion);
    const Eigen::Matrix4d truth = seq.transformBToA(0, 1);
    const auto r = alignFrames(*seq.frames[0].frame.cloud, *seq.frames[1].frame.cloud,
                               Eigen::Matrix4d::Identity(), AlignParams{});
    const double rot = rotationErrorDeg(truth, r.b_to_a), trans = translationError(truth, r.b_to_a);
    std::cout << nameOf(motion) << " registration: rotation error " << rot << " deg, translation error "
              << trans << " m, fitness " << r.fitness << ", rmse " << r.rmse << " m, " << r.iterations
              << " iterations\n";
    EXPECT_LT(rot, kMaxRotationDeg) << nameOf(motion);
    EXPECT_LT(trans, kMaxTranslation) << nameOf(motion);
    EXPECT_TRUE(r.converged);
    EXPECT_GT(r.fitness, 0.9);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  }
}

TEST(EgoMotionAlign, ExcludeMasksLeaveOutTheMovingObjects) {
  const auto& seq = pairOf(SceneConfig::Motion::Curve);
  auto movingMask = [](const sim::GeneratedFrame& f) {
    std::vector<char> mask(f.labels.size());
    for (std::size_t i = 0; i < mask.size(); ++i)
      mask[i] = sim::label::isMoving(sim::label::semanticOf(f.labels[i])) ? 1 : 0;
    return mask;
  };
  const auto maskA = movingMask(seq.frames[0]), maskB = movingMask(seq.frames[1]);
  ASSERT_GT(std::count(maskA.begin(), maskA.end(), 1), 100);
  const Eigen::Matrix4d truth = seq.transformBToA(0, 1);
  const auto r = alignFrames(*seq.frames[0].frame.cloud, *seq.frames[1].frame.cloud,
                             Eigen::Matrix4d::Identity(), AlignParams{}, &maskA, &maskB);
  EXPECT_LT(rotationErrorDeg(truth, r.b_to_a), kMaxRotationDeg);
  EXPECT_LT(translationError(truth, r.b_to_a), kMaxTranslation);

  // Everything excluded: nothing to register, the initial transform comes back with a warning.
  const std::vector<char> all(seq.frames[1].frame.size(), 1);
  const auto none = alignFrames(*seq.frames[0].frame.cloud, *seq.frames[1].frame.cloud, truth, AlignParams{},
                                nullptr, &all);
  EXPECT_EQ(none.b_to_a, truth);
  EXPECT_FALSE(none.warnings.empty());

  const std::vector<char> wrongSize(10, 0);
  EXPECT_THROW(
      alignFrames(*seq.frames[0].frame.cloud, *seq.frames[1].frame.cloud, truth, AlignParams{}, &wrongSize),
      std::invalid_argument);
}

TEST(EgoMotionAlign, WarnsWhenTheFramesDoNotMatch) {
  // Frame 0 of another street: whatever the registration finds, it cannot be trusted.
  SceneConfig other;
  other.seed = 7;
  other.frames = 1;
  const auto street = sim::generateSequence(other);
  const auto& seq = pairOf(SceneConfig::Motion::Straight);
  const auto r = alignFrames(*seq.frames[0].frame.cloud, *street.frames[0].frame.cloud,
                             Eigen::Matrix4d::Identity(), AlignParams{});
  std::cout << "unrelated frames: fitness " << r.fitness << ", rmse " << r.rmse << " m\n";
  EXPECT_FALSE(r.warnings.empty());
}

TEST(EgoMotionAlign, RejectsInvalidParameters) {
  const auto& f = *pairOf(SceneConfig::Motion::Straight).frames[0].frame.cloud;
  AlignParams p;
  EXPECT_TRUE(p.validate().empty());
  p.voxel = 0;
  p.max_correspondence = -1;
  EXPECT_EQ(p.validate().size(), 2u);
  EXPECT_THROW(alignFrames(f, f, Eigen::Matrix4d::Identity(), p), std::invalid_argument);
}

// ---------------------------------------------------------------------------------- real KITTI

// Median distance (m) from B's non-ground points within 3..40 m to A's nearest point, with B
// mapped by `b_to_a`: how well the static structure lines up, independent of any pose source.
double medianResidual(const Cloud& a, const Cloud& b, const Eigen::Matrix4d& b_to_a) {
  const auto ground = removeGround(b, finiteIndices(b), GroundParams{});
  const auto moved = transformCloud(b, b_to_a);
  Cloud query;
  for (int i : ground.rest) {
    const double range = std::hypot(b[i].x, b[i].y);
    if (range > 3 && range < 40) query.push_back((*moved)[i]);
  }
  std::vector<double> d;
  pcl::KdTreeFLANN<Point> tree;
  tree.setInputCloud(a.makeShared());
  pcl::Indices idx(1);
  std::vector<float> d2(1);
  for (const auto& q : query)
    if (tree.nearestKSearch(q, 1, idx, d2) == 1) d.push_back(std::sqrt(d2[0]));
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

TEST(EgoMotionKitti, RegistersScan1ToScan0) {
  const std::string dir = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";
  if (!fs::exists(dir)) GTEST_SKIP() << "no KITTI data at " << dir << " (only in the project's workspace)";
  const auto seq = openKittiSequence(dir);
  const auto a = readFrame(seq.scanPath(0)), b = readFrame(seq.scanPath(1));
  const Eigen::Matrix4d truth = seq.transform(0, 1);
  const auto r = alignFrames(*a.cloud, *b.cloud, Eigen::Matrix4d::Identity(), AlignParams{});
  const double rot = rotationErrorDeg(truth, r.b_to_a), trans = translationError(truth, r.b_to_a);
  const double residual = medianResidual(*a.cloud, *b.cloud, r.b_to_a);
  const double truthResidual = medianResidual(*a.cloud, *b.cloud, truth);
  std::cout << "KITTI 00 1->0: rotation error " << rot << " deg, translation error " << trans
            << " m (registered " << r.b_to_a.topRightCorner<3, 1>().transpose() << ", poses.txt "
            << truth.topRightCorner<3, 1>().transpose() << "), fitness " << r.fitness << ", rmse " << r.rmse
            << " m; median static residual " << residual << " m registered, " << truthResidual
            << " m with poses.txt\n";
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  // The registration lines the scans up better than poses.txt does. On these scans every
  // registration tried (this one, PCL GICP, full-resolution point-to-point ICP, each 90-degree
  // sector alone) finds ~0.68 m forward where poses.txt says 0.86 m, ~20 % less on every pair
  // 0..5; so the residual comparison carries the check and the bound against poses.txt is loose.
  EXPECT_LT(residual, truthResidual);
  EXPECT_LT(rot, 0.3);
  EXPECT_LT(trans, 0.3);
  // From the ground-truth pose it converges to the same answer: the result is not an artefact
  // of starting at identity.
  const auto fromTruth = alignFrames(*a.cloud, *b.cloud, truth, AlignParams{});
  EXPECT_LT(rotationErrorDeg(fromTruth.b_to_a, r.b_to_a), 0.02);
  EXPECT_LT(translationError(fromTruth.b_to_a, r.b_to_a), 0.01);
}

}  // namespace
}  // namespace dor
