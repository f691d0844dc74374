#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <filesystem>
#include <fstream>

#include "dor/core/Kitti.hpp"
#include "dor/core/Transforms.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kSequence = std::string(DOR_SHARED_DATA) + "/kitti-odometry/sequences/00";

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}
}  // namespace

TEST(Transforms, ParsesThreeByFourAndFourByFour) {
  const auto m = dor::matrixFromRowMajor({1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3}, "t");
  EXPECT_EQ(m(0, 3), 1);
  EXPECT_EQ(m(2, 3), 3);
  EXPECT_EQ(m(3, 3), 1);
  EXPECT_NO_THROW(dor::matrixFromRowMajor({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, "t"));
  EXPECT_THROW(dor::matrixFromRowMajor({1, 2, 3}, "t"), std::runtime_error);
  EXPECT_THROW(dor::matrixFromRowMajor({2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, "t"), std::runtime_error);
}

TEST(Transforms, ReadsMatrixFileWithCommas) {
  const fs::path file = fs::temp_directory_path() / "dor_pose_test.txt";
  writeText(file, "0,-1,0,5\n1,0,0,0\n0,0,1,0\n");
  const auto m = dor::readMatrixFile(file.string());
  EXPECT_EQ(m(0, 1), -1);
  EXPECT_EQ(m(0, 3), 5);
  writeText(file, "1 0 0 x\n");
  EXPECT_THROW(dor::readMatrixFile(file.string()), std::runtime_error);
  fs::remove(file);
}

TEST(Kitti, PoseArithmeticOnASyntheticSequence) {
  // Tr rotates velodyne into camera axes; camera poses move 1 m along camera z (= lidar x).
  const fs::path dir = fs::temp_directory_path() / "dor_kitti_synthetic";
  fs::remove_all(dir);
  fs::create_directories(dir / "velodyne");
  for (const char* name : {"000000.bin", "000001.bin"}) writeText(dir / "velodyne" / name, "");
  writeText(dir / "calib.txt", "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nTr: 0 -1 0 0 0 0 -1 0 1 0 0 0\n");
  writeText(dir / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 1\n");
  writeText(dir / "times.txt", "0\n0.1\n");
  const auto seq = dor::openKittiSequence(dir.string());
  ASSERT_EQ(seq.size(), 2u);
  const Eigen::Matrix4d t = seq.transform(0, 1);
  // Scan 1's origin is 1 m ahead (lidar x) of scan 0's.
  EXPECT_NEAR(t(0, 3), 1, 1e-12);
  EXPECT_NEAR(t(1, 3), 0, 1e-12);
  EXPECT_NEAR(t(2, 3), 0, 1e-12);
  EXPECT_TRUE((t.topLeftCorner<3, 3>().isIdentity(1e-12)));
  EXPECT_NEAR(seq.times[1], 0.1, 1e-12);
  fs::remove_all(dir);
}

TEST(Kitti, MissingPartsAreNamed) {
  const fs::path dir = fs::temp_directory_path() / "dor_kitti_broken";
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    dor::openKittiSequence(dir.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("velodyne"), std::string::npos);
  }
  fs::remove_all(dir);
}

// Poses become the pairs' transforms: one that is no rigid motion is refused, naming its line.
TEST(Kitti, APoseThatIsNoRigidMotionIsRefused) {
  const fs::path file = fs::temp_directory_path() / "dor_kitti_poses.txt";
  for (const std::string pose :
       {"1 0 0 0 0 1 0 0 0 0 1 nan", "1 0 0 0 0 1 0 0 0 0 1 inf", "2 0 0 0 0 1 0 0 0 0 1 0"}) {
    writeText(file, "1 0 0 0 0 1 0 0 0 0 1 0\n" + pose + "\n");
    try {
      dor::readKittiPoses(file.string());
      ADD_FAILURE() << pose << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(file.string() + ":2: ", 0), 0u) << e.what();
    }
  }
  fs::remove(file);
}

TEST(Kitti, RealSequenceZeroPoses) {
  if (!fs::exists(kSequence))
    GTEST_SKIP() << "no KITTI data at " << kSequence << " (only in the project's workspace)";
  const auto seq = dor::openKittiSequence(kSequence);
  EXPECT_EQ(seq.size(), 6u);
  const Eigen::Matrix4d t01 = seq.transform(0, 1);
  // The car drives about 0.86 m forward (lidar +x) per scan, almost without turning.
  EXPECT_NEAR(t01(0, 3), 0.86, 0.03);
  EXPECT_NEAR(t01(1, 3), 0.0, 0.1);
  EXPECT_LT(dor::rotationErrorDeg(t01, Eigen::Matrix4d::Identity()), 0.5);
  // inv(T_0) * T_2 = (inv(T_0) * T_1) * (inv(T_1) * T_2)
  EXPECT_TRUE(seq.transform(0, 2).isApprox(t01 * seq.transform(1, 2), 1e-9));
  EXPECT_TRUE(seq.labelPath(0).has_value());
  EXPECT_FALSE(seq.labelPath(5).has_value());
}
