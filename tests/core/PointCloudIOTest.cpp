#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "dor/core/PointCloudIO.hpp"

namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("dor_io_" + std::to_string(std::random_device{}()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

dor::Cloud sampleCloud() {
  dor::Cloud c;
  for (int i = 0; i < 50; ++i) c.push_back(dor::Point{0.5f * i, -1.f * i, 0.25f * i, 0.01f * i});
  return c;
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string errorOf(const std::string& path) {
  try {
    dor::readFrame(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PointCloudIO, KittiBinRoundTrip) {
  TempDir dir;
  const auto cloud = sampleCloud();
  dor::writeKittiBin(dir.file("a.bin"), cloud);
  EXPECT_EQ(fs::file_size(dir.file("a.bin")), 50u * 16);
  const auto frame = dor::readFrame(dir.file("a.bin"));
  ASSERT_EQ(frame.size(), 50u);
  EXPECT_TRUE(frame.has_intensity);
  EXPECT_FLOAT_EQ((*frame.cloud)[10].x, 5.f);
  EXPECT_FLOAT_EQ((*frame.cloud)[10].intensity, 0.1f);
}

TEST(PointCloudIO, KittiBinOfWrongSizeIsRejectedWithTheFileNamed) {
  TempDir dir;
  writeBytes(dir.file("bad.bin"), std::string(17, 'x'));
  const auto e = errorOf(dir.file("bad.bin"));
  EXPECT_NE(e.find("bad.bin"), std::string::npos);
  EXPECT_NE(e.find("multiple of 16"), std::string::npos);
}

TEST(PointCloudIO, ReadsPcdInEveryEncodingKeepingIntensity) {
  TempDir dir;
  const auto cloud = sampleCloud();
  pcl::io::savePCDFileASCII(dir.file("ascii.pcd"), cloud);
  pcl::io::savePCDFileBinary(dir.file("binary.pcd"), cloud);
  pcl::io::savePCDFileBinaryCompressed(dir.file("compressed.pcd"), cloud);
  for (const char* name : {"ascii.pcd", "binary.pcd", "compressed.pcd"}) {
    const auto frame = dor::readFrame(dir.file(name));
    ASSERT_EQ(frame.size(), 50u) << name;
    EXPECT_TRUE(frame.has_intensity) << name;
    EXPECT_NEAR((*frame.cloud)[49].z, 12.25f, 1e-4) << name;
    EXPECT_NEAR((*frame.cloud)[49].intensity, 0.49f, 1e-4) << name;
  }
}

TEST(PointCloudIO, PcdWithoutIntensityReadsZero) {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> xyz;
  xyz.push_back({1, 2, 3});
  pcl::io::savePCDFileBinary(dir.file("xyz.pcd"), xyz);
  const auto frame = dor::readFrame(dir.file("xyz.pcd"));
  EXPECT_FALSE(frame.has_intensity);
  EXPECT_FLOAT_EQ((*frame.cloud)[0].y, 2.f);
}

TEST(PointCloudIO, PcdViewpointIsKeptAsSensorPose) {
  TempDir dir;
  auto cloud = sampleCloud();
  cloud.sensor_origin_ = Eigen::Vector4f(1, 2, 3, 0);
  cloud.sensor_orientation_ = Eigen::Quaternionf(Eigen::AngleAxisf(0.5f, Eigen::Vector3f::UnitZ()));
  pcl::io::savePCDFileBinary(dir.file("vp.pcd"), cloud);
  const auto frame = dor::readFrame(dir.file("vp.pcd"));
  ASSERT_TRUE(frame.viewpoint.has_value());
  EXPECT_NEAR((*frame.viewpoint)(0, 3), 1, 1e-6);
  EXPECT_NEAR((*frame.viewpoint)(2, 3), 3, 1e-6);
  EXPECT_NEAR(std::atan2((*frame.viewpoint)(1, 0), (*frame.viewpoint)(0, 0)), 0.5, 1e-5);
}

// A VIEWPOINT becomes the B-to-A transform: one that is no pose is refused, not used.
TEST(PointCloudIO, AViewpointThatIsNoPoseIsRefused) {
  TempDir dir;
  const std::string head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n";
  for (const std::string viewpoint :
       {"0 0 nan 1 0 0 0", "0 0 1e300 1 0 0 0", "0 0 0 0 0 0 0", "1 2 3 one 0 0 0"}) {
    writeBytes(dir.file("vp.pcd"), head + "VIEWPOINT " + viewpoint + "\nPOINTS 1\nDATA ascii\n1 2 3\n");
    EXPECT_NE(errorOf(dir.file("vp.pcd")).find("vp.pcd: bad VIEWPOINT"), std::string::npos) << viewpoint;
  }
}

TEST(PointCloudIO, MalformedPcdFilesAreRejectedNotCrashed) {
  TempDir dir;
  std::mt19937 rng(3);
  std::string noise(4096, '\0');
  for (auto& c : noise) c = static_cast<char>(rng());
  writeBytes(dir.file("random.pcd"), noise);
  EXPECT_NE(errorOf(dir.file("random.pcd")).find("random.pcd"), std::string::npos);

  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000\nHEIGHT 1\n"
      "POINTS 1000000\nDATA binary\n";
  writeBytes(dir.file("short.pcd"), header + std::string(120, '\0'));
  EXPECT_NE(errorOf(dir.file("short.pcd")).find("claims 1000000 points"), std::string::npos);

  writeBytes(dir.file("noxyz.pcd"),
             "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
             "ascii\n1 2\n");
  EXPECT_NE(errorOf(dir.file("noxyz.pcd")).find("no 'x' field"), std::string::npos);

  writeBytes(dir.file("fewlines.pcd"),
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS "
             "3\nDATA ascii\n1 2 3\n");
  EXPECT_NE(errorOf(dir.file("fewlines.pcd")).find("claims 3 points"), std::string::npos);
}

// Headers that PCL reads differently from what they say (each found by fuzz_pcd as a crash in
// PCL's reader, tests/fuzz/regressions/pcd) are refused, naming what is wrong.
TEST(PointCloudIO, HeadersPclWouldMisreadAreRefused) {
  TempDir dir;
  const auto refusal = [&](const std::string& name, const std::string& text) {
    writeBytes(dir.file(name), text);
    const std::string error = errorOf(dir.file(name));
    EXPECT_NE(error.find(name), std::string::npos) << error;
    return error;
  };
  const std::string fields = "VERSION 0.7\nFIELDS x y z\n";
  const std::string rest = "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(refusal("two_fields.pcd", fields + "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" + rest)
                .find("two FIELDS lines"),
            std::string::npos);
  EXPECT_NE(refusal("run_on.pcd", fields + "SIZE 4 4 4WIDTH\nTYPE F F F\n" + rest).find("bad SIZE line"),
            std::string::npos);
  EXPECT_NE(
      refusal("blank_line.pcd", fields + " \t\r\nSIZE 4 4 4\nTYPE F F F\n" + rest).find("a line of blanks"),
      std::string::npos);
  EXPECT_NE(refusal("float16.pcd", fields + "SIZE 2 4 4\nTYPE F F F\n" + rest).find("TYPE F of SIZE 2"),
            std::string::npos);
  EXPECT_NE(refusal("untyped.pcd", fields + "SIZE 8 8 8\n" + rest).find("TYPE F of SIZE 8"),
            std::string::npos);
  EXPECT_NE(
      refusal("header_in_data.pcd", fields + "SIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
                                             "ascii\n\n# a comment\nSIZE 4 4 2\n1 2 3\n")
          .find("data begins with SIZE"),
      std::string::npos);
  // What PCL does read stays readable: doubles, 8-byte and 1-byte integers.
  writeBytes(dir.file("typed.pcd"),
             fields.substr(0, 12) + "FIELDS x y z t r\nSIZE 8 8 8 8 1\nTYPE F F F U u\nCOUNT 1 1 1 1 1\n" +
                 "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4 5\n");
  const auto typed = dor::readFrame(dir.file("typed.pcd"));
  ASSERT_EQ(typed.cloud->size(), 1u);
  EXPECT_FLOAT_EQ(typed.cloud->front().z, 3.f);
}

TEST(PointCloudIO, ReadsPlyAsciiAndBinary) {
  TempDir dir;
  const auto cloud = sampleCloud();
  pcl::io::savePLYFileASCII(dir.file("a.ply"), cloud);
  pcl::io::savePLYFileBinary(dir.file("b.ply"), cloud);
  for (const char* name : {"a.ply", "b.ply"}) {
    const auto frame = dor::readFrame(dir.file(name));
    ASSERT_EQ(frame.size(), 50u) << name;
    EXPECT_TRUE(frame.has_intensity) << name;
    EXPECT_NEAR((*frame.cloud)[20].x, 10.f, 1e-4) << name;
  }
  writeBytes(dir.file("trunc.ply"),
             "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n" +
                 std::string(40, '\0'));
  EXPECT_NE(errorOf(dir.file("trunc.ply")).find("too short"), std::string::npos);
}

TEST(PointCloudIO, UnknownExtensionAndMissingFileAreNamed) {
  TempDir dir;
  writeBytes(dir.file("a.xyz"), "1 2 3\n");
  EXPECT_NE(errorOf(dir.file("a.xyz")).find("unknown point cloud format"), std::string::npos);
  EXPECT_NE(errorOf(dir.file("missing.pcd")).find("no such file"), std::string::npos);
}

TEST(PointCloudIO, WrittenPcdReadsBackAndLeavesNoTemporary) {
  TempDir dir;
  dor::writePcd(dir.file("out.pcd"), sampleCloud());
  EXPECT_EQ(dor::readFrame(dir.file("out.pcd")).size(), 50u);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(PointCloudIO, FailedAtomicWriteLeavesNothingBehind) {
  TempDir dir;
  EXPECT_THROW(dor::writeFileAtomically(dir.file("x.json"),
                                        [](std::ostream& out) {
                                          out << "half";
                                          throw std::runtime_error("disk full");
                                        }),
               std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir.path));
}

TEST(PointCloudIO, LabelFiles) {
  TempDir dir;
  dor::writeLabels(dir.file("l.bin"), {0, 1, 2, 3});
  EXPECT_EQ(dor::readLabels(dir.file("l.bin")), (std::vector<std::uint8_t>{0, 1, 2, 3}));
  writeBytes(dir.file("gt.label"), std::string("\xfc\x00\x01\x00\x0a\x00\x00\x00", 8));
  const auto gt = dor::readSemanticKittiLabels(dir.file("gt.label"));
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt[0] & 0xFFFF, 252u);
  EXPECT_EQ(gt[0] >> 16, 1u);
  writeBytes(dir.file("odd.label"), "abc");
  EXPECT_THROW(dor::readSemanticKittiLabels(dir.file("odd.label")), std::runtime_error);
}
