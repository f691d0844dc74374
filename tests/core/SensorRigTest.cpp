// A rig of sensors as the user describes it: the rig file, each point's sensor from the cloud's
// fields, and the errors that name the file at fault.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "InputsTestUtil.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/SensorRig.hpp"

namespace fs = std::filesystem;
using namespace dor;
using dor::test::loadError;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("dor_rig_" + std::to_string(std::random_device{}()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

const char* const kTwoSensors = R"({"sensors": [
  {"name": "upper", "origin": [0, 0, 0], "rings": [0, 31]},
  {"name": "lower", "origin": [0.1, 0, -0.5], "rings": [32, 63]}]})";

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// An ASCII PCD of `points` points on a line, with an integer field `field` (ring or sensor)
// whose value for point k is values[k % values.size()].
std::string writePcd(const std::string& path, const std::string& field, const std::vector<int>& values,
                     int points = 40) {
  std::ofstream out(path);
  out << "VERSION 0.7\nFIELDS x y z " << field << "\nSIZE 4 4 4 2\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH "
      << points << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points << "\nDATA ascii\n";
  for (int k = 0; k < points; ++k)
    out << 5 + 0.1 * k << " " << 0.05 * k << " -1 " << values[static_cast<std::size_t>(k) % values.size()]
        << "\n";
  return path;
}

InputSpec rigSpec(const std::string& a, const std::string& b, const std::string& rig) {
  InputSpec spec;
  spec.a = a;
  spec.b = b;
  spec.rig = rig;
  spec.align = InputSpec::Align::Off;
  return spec;
}

}  // namespace

TEST(SensorRig, ARigFileGivesEachSensorItsOriginAndRings) {
  TempDir dir;
  const SensorRig rig = readSensorRig(write(dir / "rig.json", kTwoSensors));
  ASSERT_EQ(rig.sensors.size(), 2u);
  EXPECT_EQ(rig.sensors[1].name, "lower");
  EXPECT_TRUE(rig.sensors[1].origin.isApprox(Eigen::Vector3f(0.1f, 0, -0.5f)));
  ASSERT_TRUE(rig.sensors[1].rings);
  EXPECT_EQ(rig.sensors[1].rings->first, 32);
  EXPECT_EQ(rig.sensors[1].rings->second, 63);
}

TEST(SensorRig, ABadRigFileIsAnErrorNamingTheFileAndTheProblem) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"sensors\": [", "not valid JSON"},
      {"{\"sensors\": []}", "at least one sensor"},
      {"{\"sensors\": [{\"origin\": [0, 0]}]}", "'origin' must be 3 finite numbers"},
      {"{\"sensors\": [{\"name\": \"a\"}]}", "'origin' must be 3 finite numbers"},
      {"{\"sensors\": [{\"origin\": [0, 0, 0], \"rings\": [31, 0]}]}", "first <= last"},
      {"{\"sensors\": [{\"name\": \"a\", \"origin\": [0, 0, 0], \"rings\": [0, 31]}, "
       "{\"origin\": [0, 0, 1], \"rings\": [31, 63]}]}",
       "overlap those of a"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string path = write(dir / ("bad" + std::to_string(k) + ".json"), cases[k].first);
    try {
      readSensorRig(path);
      ADD_FAILURE() << cases[k].first << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(cases[k].second), std::string::npos) << e.what();
    }
  }
  EXPECT_NE(loadError(rigSpec(writePcd(dir / "a.pcd", "ring", {0}), writePcd(dir / "b.pcd", "ring", {0}),
                              dir / "missing.json"))
                .find(dir / "missing.json" + ": cannot open"),
            std::string::npos);
}

TEST(SensorRig, EachPointsSensorComesFromItsRingField) {
  TempDir dir;
  const std::string rig = write(dir / "rig.json", kTwoSensors);
  const FramePair pair = loadFramePair(
      rigSpec(writePcd(dir / "a.pcd", "ring", {3, 40}), writePcd(dir / "b.pcd", "ring", {63}), rig));
  ASSERT_EQ(pair.a.sensor_origins.size(), 2u);
  EXPECT_TRUE(pair.a.sensor_origins[1].isApprox(Eigen::Vector3f(0.1f, 0, -0.5f)));
  ASSERT_EQ(pair.a.point_sensor.size(), pair.a.size());
  for (std::size_t k = 0; k < pair.a.size(); ++k) EXPECT_EQ(pair.a.point_sensor[k], k % 2) << k;
  for (const std::uint8_t s : pair.b.point_sensor) EXPECT_EQ(s, 1);
  // The frame's reference point lies between the sensors.
  EXPECT_TRUE(pair.a.sensor_origin.isApprox(Eigen::Vector3f(0.05f, 0, -0.25f)));
  const FrameSensors sensors = sensorsOf(pair.a);
  EXPECT_EQ(sensors.count(), 2u);
  EXPECT_TRUE(sensors.originOf(1).isApprox(Eigen::Vector3f(0.1f, 0, -0.5f)));
}

TEST(SensorRig, ASensorFieldWinsAndMustNameASensorOfTheRig) {
  TempDir dir;
  const std::string rig = write(dir / "rig.json", kTwoSensors);
  const FramePair pair = loadFramePair(
      rigSpec(writePcd(dir / "a.pcd", "sensor", {1, 0, 0}), writePcd(dir / "b.pcd", "sensor", {0}), rig));
  EXPECT_EQ(pair.a.point_sensor[0], 1);
  EXPECT_EQ(pair.a.point_sensor[1], 0);
  const std::string beyond = writePcd(dir / "beyond.pcd", "sensor", {0, 2});
  const std::string error = loadError(rigSpec(beyond, dir / "b.pcd", rig));
  EXPECT_NE(error.find(beyond + ": point 1 has sensor 2, but the rig has 2 sensors"), std::string::npos)
      << error;
}

TEST(SensorRig, ACloudWithoutItsPointsSensorsIsAnErrorNamingIt) {
  TempDir dir;
  const std::string rig = write(dir / "rig.json", kTwoSensors);
  Cloud cloud;
  for (int k = 0; k < 20; ++k) cloud.push_back(Point{5.f + k, 0, -1, 0});
  writeKittiBin(dir / "a.bin", cloud);
  writeKittiBin(dir / "b.bin", cloud);
  std::string error = loadError(rigSpec(dir / "a.bin", dir / "b.bin", rig));
  EXPECT_NE(error.find(dir / "a.bin" + ": a rig of 2 sensors needs each point's sensor"), std::string::npos)
      << error;
  // A ring no sensor holds.
  const std::string outside = writePcd(dir / "outside.pcd", "ring", {0, 64});
  error = loadError(rigSpec(outside, outside, rig));
  EXPECT_NE(error.find(outside + ": point 1 has ring 64, which no sensor of the rig holds"),
            std::string::npos)
      << error;
  // A rig gives the origins: a sensor origin besides it is refused.
  InputSpec both = rigSpec(writePcd(dir / "a.pcd", "ring", {0}), dir / "a.pcd", rig);
  both.sensor_origin = Eigen::Vector3f(0, 0, 1);
  EXPECT_NE(loadError(both).find(rig + ": a rig gives each sensor's origin"), std::string::npos);
}

TEST(SensorRig, ARigOfOneSensorOnlyPlacesTheFramesOrigin) {
  TempDir dir;
  const std::string rig = write(dir / "one.json", R"({"sensors": [{"origin": [1.35, 0, 1.6]}]})");
  Cloud cloud;
  for (int k = 0; k < 20; ++k) cloud.push_back(Point{5.f + k, 0, -1, 0});
  writeKittiBin(dir / "a.bin", cloud);
  writeKittiBin(dir / "b.bin", cloud);
  const FramePair pair = loadFramePair(rigSpec(dir / "a.bin", dir / "b.bin", rig));
  EXPECT_TRUE(pair.a.sensor_origin.isApprox(Eigen::Vector3f(1.35f, 0, 1.6f)));
  EXPECT_TRUE(pair.a.sensor_origins.empty());
  EXPECT_EQ(sensorsOf(pair.b).count(), 1u);
}
