#include "dor/sim/KittiWriter.hpp"

#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

namespace dor::sim {
namespace {

namespace fs = std::filesystem;

// KITTI odometry calibration of sequences 00-02, as published.
constexpr const char* kCalibP =
    "P0: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 0.000000000000e+00\n"
    "P1: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.861448000000e+02 "
    "0.000000000000e+00 7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 0.000000000000e+00\n"
    "P2: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 4.538225000000e+01 "
    "0.000000000000e+00 7.188560000000e+02 1.852157000000e+02 -1.130887000000e-01 "
    "0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 3.779761000000e-03\n"
    "P3: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.372877000000e+02 "
    "0.000000000000e+00 7.188560000000e+02 1.852157000000e+02 2.369057000000e+00 "
    "0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 4.915215000000e-03\n";
constexpr double kTr[12] = {4.276802385584e-04,  -9.999672484946e-01, -8.084491683471e-03,
                            -1.198459927713e-02, -7.210626507497e-03, 8.081198471645e-03,
                            -9.999413164504e-01, -5.403984729748e-02, 9.999738645903e-01,
                            4.859485810390e-04,  -7.206933692422e-03, -2.921968648686e-01};

// Locale-independent number formatting (a GUI may have called setlocale).
void appendNumber(std::string& out, double value, std::chars_format format, int precision) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value, format, precision);
  out.append(buf, r.ptr);
}

void appendScientific(std::string& out, double value, int precision) {
  appendNumber(out, value, std::chars_format::scientific, precision);
}

template <typename T>
void appendLittleEndian(std::string& out, T value) {
  static_assert(sizeof(T) == 4);
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  const char bytes[4] = {static_cast<char>(bits & 0xFF), static_cast<char>((bits >> 8) & 0xFF),
                         static_cast<char>((bits >> 16) & 0xFF), static_cast<char>((bits >> 24) & 0xFF)};
  out.append(bytes, 4);
}

void writeAtomically(const fs::path& path, const std::string& bytes) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot open " + tmp.string() + " for writing");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw std::runtime_error("cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

void makeDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error("cannot create directory " + dir.string() + (ec ? ": " + ec.message() : ""));
}

std::string frameName(std::size_t i, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06zu%s", i, ext);
  return buf;
}

std::string velodyneBytes(const Cloud& cloud) {
  std::string out;
  out.reserve(cloud.size() * 16);
  for (const auto& p : cloud) {
    appendLittleEndian(out, p.x);
    appendLittleEndian(out, p.y);
    appendLittleEndian(out, p.z);
    appendLittleEndian(out, p.intensity);
  }
  return out;
}

std::string labelBytes(const std::vector<uint32_t>& labels) {
  std::string out;
  out.reserve(labels.size() * 4);
  for (const uint32_t l : labels) appendLittleEndian(out, l);
  return out;
}

std::string posesText(const GeneratedSequence& sequence) {
  const Eigen::Matrix4d tr = kittiVelodyneToCamera(), tr_inv = tr.inverse();
  std::string out;
  for (const auto& f : sequence.frames) {
    const Eigen::Matrix4d p = tr * f.pose * tr_inv;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) {
        appendScientific(out, p(r, c), 9);
        out += (r == 2 && c == 3) ? '\n' : ' ';
      }
  }
  return out;
}

std::string calibText() {
  std::string out = kCalibP;
  out += "Tr:";
  for (const double v : kTr) {
    out += ' ';
    appendScientific(out, v, 12);
  }
  out += '\n';
  return out;
}

std::string timesText(const GeneratedSequence& sequence) {
  std::string out;
  for (const auto& f : sequence.frames) {
    appendScientific(out, f.time, 6);
    out += '\n';
  }
  return out;
}

std::string imuText(const GeneratedSequence& sequence) {
  std::string out = "time,wx,wy,wz,vx,vy,vz\n";
  for (const auto& s : sequence.imu) {
    appendNumber(out, s.time, std::chars_format::fixed, 6);
    for (const Eigen::Vector3d* v : {&s.angular_velocity, &s.linear_velocity})
      for (int a = 0; a < 3; ++a) {
        out += ',';
        appendNumber(out, (*v)[a], std::chars_format::fixed, 6);
      }
    out += '\n';
  }
  return out;
}

std::string objectsText(const GeneratedSequence& sequence) {
  using nlohmann::json;
  const auto& c = sequence.config;
  json objects = json::array();
  for (const auto& o : sequence.objects) {
    json pose = json::array();
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) pose.push_back(o.pose(r, k));
    json object = {{"name", o.name},
                   {"instance", o.instance},
                   {"semantic", o.semantic},
                   {"moving", o.moving},
                   {"pose", pose},
                   {"velocity", {o.velocity.x(), o.velocity.y(), o.velocity.z()}},
                   {"box_min", {o.box_min.x(), o.box_min.y(), o.box_min.z()}},
                   {"box_max", {o.box_max.x(), o.box_max.y(), o.box_max.z()}}};
    if (!o.acceleration.isZero())
      object["acceleration"] = {o.acceleration.x(), o.acceleration.y(), o.acceleration.z()};
    objects.push_back(std::move(object));
  }
  json doc = {{"generator", "dor demo"},
              {"frame", "LiDAR frame of scan 0; pose is the box frame at t = 0, row-major 4x4"},
              {"config",
               {{"seed", c.seed},
                {"frames", c.frames},
                {"gap", c.gap},
                {"motion", motionName(c.motion)},
                {"ego_speed", c.ego_speed},
                {"ego_accel", c.ego_accel},
                {"yaw_rate", c.yaw_rate},
                {"beams", c.lidar.beams},
                {"points_scale", c.lidar.points_scale},
                {"azimuth_res_deg", c.lidar.azimuth_res_deg},
                {"max_range", c.lidar.max_range},
                {"range_noise", c.lidar.range_noise}}},
              {"objects", objects}};
  return doc.dump(1) + "\n";
}

}  // namespace

Eigen::Matrix4d kittiVelodyneToCamera() {
  Eigen::Matrix4d tr = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) tr(r, c) = kTr[r * 4 + c];
  return tr;
}

void writeKittiSequence(const GeneratedSequence& sequence, const std::string& dir) {
  const fs::path root(dir);
  makeDirectory(root / "velodyne");
  makeDirectory(root / "labels");
  for (std::size_t i = 0; i < sequence.frames.size(); ++i) {
    const auto& f = sequence.frames[i];
    if (f.labels.size() != f.frame.size())
      throw std::runtime_error("frame " + std::to_string(i) + " has " + std::to_string(f.labels.size()) +
                               " labels for " + std::to_string(f.frame.size()) + " points, not writing " +
                               (root / "labels" / frameName(i, ".label")).string());
    writeAtomically(root / "velodyne" / frameName(i, ".bin"), velodyneBytes(*f.frame.cloud));
    writeAtomically(root / "labels" / frameName(i, ".label"), labelBytes(f.labels));
  }
  writeAtomically(root / "poses.txt", posesText(sequence));
  writeAtomically(root / "calib.txt", calibText());
  writeAtomically(root / "times.txt", timesText(sequence));
  writeAtomically(root / "imu.csv", imuText(sequence));
  writeAtomically(root / "objects.json", objectsText(sequence));
}

}  // namespace dor::sim
