#include "dor/sim/KittiWriter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "SimTestUtil.hpp"
#include "dor/core/Kitti.hpp"

namespace dor::sim {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix4d;

std::vector<Matrix4d> readPoses(const fs::path& path) {
  std::ifstream f(path);
  std::vector<Matrix4d> out;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream s(line);
    Matrix4d p = Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) s >> p(r, c);
    EXPECT_FALSE(s.fail()) << line;
    out.push_back(p);
  }
  return out;
}

Matrix4d readTr(const fs::path& path) {
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("Tr:", 0) != 0) continue;
    std::istringstream s(line.substr(3));
    Matrix4d tr = Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) s >> tr(r, c);
    return tr;
  }
  ADD_FAILURE() << "no Tr in " << path;
  return Matrix4d::Identity();
}

std::map<std::string, std::string> folderBytes(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = test::readBytes(e.path());
  return out;
}

TEST(KittiWriter, WritesTheKittiLayoutAndNoTemporaries) {
  test::TempDir dir("layout");
  writeKittiSequence(test::defaultSequence(), dir.str() + "/seq");
  const auto files = folderBytes(dir.path() / "seq");
  std::set<std::string> names;
  for (const auto& [name, bytes] : files) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"velodyne/000000.bin", "velodyne/000001.bin", "labels/000000.label",
                                          "labels/000001.label", "poses.txt", "calib.txt", "times.txt",
                                          "imu.csv", "objects.json"}));
  EXPECT_EQ(files.at("times.txt"), "0.000000e+00\n1.000000e-01\n");
  const std::string& imu = files.at("imu.csv");
  EXPECT_EQ(imu.substr(0, imu.find('\n')), "time,wx,wy,wz,vx,vy,vz");
  EXPECT_EQ(std::count(imu.begin(), imu.end(), '\n'), 12);  // header + 11 samples over 0.1 s
}

TEST(KittiWriter, RoundTripsPointsLabelsAndPoses) {
  const auto seq = generateSequence(test::curveConfig(0.2, 3));
  test::TempDir dir("roundtrip");
  writeKittiSequence(seq, dir.str());
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const auto& f = seq.frames[i];
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", i);
    const std::string bin = test::readBytes(dir.path() / "velodyne" / (std::string(name) + ".bin"));
    const std::string lab = test::readBytes(dir.path() / "labels" / (std::string(name) + ".label"));
    ASSERT_EQ(bin.size(), 16 * f.frame.size());
    ASSERT_EQ(lab.size(), 4 * f.frame.size());
    for (std::size_t k = 0; k < f.frame.size(); ++k) {
      float v[4];
      uint32_t l;
      std::memcpy(v, bin.data() + 16 * k, 16);
      std::memcpy(&l, lab.data() + 4 * k, 4);
      const auto& p = (*f.frame.cloud)[k];
      ASSERT_TRUE(v[0] == p.x && v[1] == p.y && v[2] == p.z && v[3] == p.intensity) << k;
      ASSERT_EQ(l, f.labels[k]) << k;
    }
  }
  // The project's convention: T_i = inv(Tr) * P_i * Tr, points of j into i: inv(T_i) * T_j.
  const auto poses = readPoses(dir.path() / "poses.txt");
  ASSERT_EQ(poses.size(), 3u);
  const Matrix4d tr = readTr(dir.path() / "calib.txt");
  std::vector<Matrix4d> t;
  for (const auto& p : poses) t.push_back(tr.inverse() * p * tr);
  for (const auto& [a, b] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 0}})
    EXPECT_TRUE((t[a].inverse() * t[b]).isApprox(seq.transformBToA(a, b), 1e-7)) << a << b;
  EXPECT_TRUE(poses[0].isApprox(Matrix4d::Identity(), 1e-12));
}

TEST(KittiWriter, ProjectReaderAgrees) {
  const auto seq = generateSequence(test::curveConfig(0.1, 3));
  test::TempDir dir("reader");
  writeKittiSequence(seq, dir.str());
  const KittiSequence k = openKittiSequence(dir.str());
  ASSERT_EQ(k.size(), 3u);
  ASSERT_TRUE(k.hasPoses());
  for (std::size_t j = 1; j < 3; ++j) {
    EXPECT_TRUE(k.transform(0, j).isApprox(seq.transformBToA(0, static_cast<int>(j)), 1e-7));
    EXPECT_TRUE(k.labelPath(j).has_value());
  }
  ASSERT_EQ(k.times.size(), 3u);
  EXPECT_NEAR(k.times[2], 0.2, 1e-9);
}

TEST(KittiWriter, CalibIsKittiSequence00) {
  const fs::path real = fs::path(DOR_SHARED_DATA) / "kitti-odometry/sequences/00/calib.txt";
  if (!fs::exists(real)) GTEST_SKIP() << "shared KITTI data not found at " << real;
  test::TempDir dir("calib");
  writeKittiSequence(test::defaultSequence(), dir.str());
  EXPECT_EQ(test::readBytes(dir.path() / "calib.txt"), test::readBytes(real));
  EXPECT_TRUE(readTr(dir.path() / "calib.txt").isApprox(kittiVelodyneToCamera(), 0));
}

TEST(KittiWriter, SameSeedSameBytesDifferentSeedDifferentBytes) {
  test::TempDir a("det_a"), b("det_b"), c("det_c");
  writeKittiSequence(generateSequence(SceneConfig{}), a.str());
  writeKittiSequence(generateSequence(SceneConfig{}), b.str());
  SceneConfig other;
  other.seed = 7;
  writeKittiSequence(generateSequence(other), c.str());
  const auto fa = folderBytes(a.path()), fb = folderBytes(b.path()), fc = folderBytes(c.path());
  ASSERT_EQ(fa.size(), 9u);
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs between runs";
  }
  for (const char* name : {"velodyne/000000.bin", "labels/000000.label", "objects.json", "imu.csv"})
    EXPECT_FALSE(fa.at(name) == fc.at(name)) << name << " does not depend on the seed";
}

TEST(KittiWriter, ErrorsNameThePath) {
  test::TempDir dir("error");
  const fs::path file = dir.path() / "not-a-dir";
  std::ofstream(file) << "x";
  const std::string target = (file / "seq").string();
  try {
    writeKittiSequence(test::defaultSequence(), target);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dor::sim
