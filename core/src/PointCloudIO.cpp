#include "dor/core/PointCloudIO.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dor {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw std::runtime_error(path + ": " + problem);
}

// Refuses a frame of `points` points before any of them is read.
void checkPointCount(const std::string& path, std::uint64_t points, std::size_t maxPoints) {
  if (points <= maxPoints) return;
  const double gigabytes = static_cast<double>(points) * kRunBytesPerPoint / 1e9;
  std::ostringstream need;
  need << std::fixed << std::setprecision(gigabytes < 10 ? 1 : 0) << gigabytes;
  fail(path, std::to_string(points) + " points, more than --max-points " + std::to_string(maxPoints) +
                 "; a run on frames this size needs about " + need.str() +
                 " GB of memory (raise --max-points if the machine has it)");
}

std::uintmax_t fileSize(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    fail(path, fs::exists(path, ec) ? "not a regular file" : "no such file");
  return fs::file_size(path, ec);
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

bool hasField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  return std::any_of(cloud.fields.begin(), cloud.fields.end(),
                     [&](const pcl::PCLPointField& f) { return f.name == name; });
}

// Calls visit(i, value) for each point i with its value of `field`, of any of PCL's numeric types.
template <typename Visit>
void forEachValue(const pcl::PCLPointCloud2& blob, const pcl::PCLPointField& field, const std::string& path,
                  Visit&& visit) {
  const auto each = [&](auto typed) {
    std::size_t i = 0;
    for (std::uint32_t row = 0; row < blob.height; ++row)
      for (std::uint32_t col = 0; col < blob.width; ++col, ++i) {
        std::memcpy(
            &typed,
            &blob.data[std::size_t{row} * blob.row_step + std::size_t{col} * blob.point_step + field.offset],
            sizeof typed);
        visit(i, static_cast<double>(typed));
      }
  };
  switch (field.datatype) {
    case pcl::PCLPointField::BOOL:
    case pcl::PCLPointField::UINT8:
      return each(std::uint8_t{});
    case pcl::PCLPointField::INT8:
      return each(std::int8_t{});
    case pcl::PCLPointField::INT16:
      return each(std::int16_t{});
    case pcl::PCLPointField::UINT16:
      return each(std::uint16_t{});
    case pcl::PCLPointField::INT32:
      return each(std::int32_t{});
    case pcl::PCLPointField::UINT32:
      return each(std::uint32_t{});
    case pcl::PCLPointField::INT64:
      return each(std::int64_t{});
    case pcl::PCLPointField::UINT64:
      return each(std::uint64_t{});
    case pcl::PCLPointField::FLOAT32:
      return each(float{});
    case pcl::PCLPointField::FLOAT64:
      return each(double{});
    default:
      fail(path, "field '" + field.name + "' has an unsupported type");
  }
}

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  const auto field = std::find_if(blob.fields.begin(), blob.fields.end(),
                                  [&](const pcl::PCLPointField& f) { return f.name == name; });
  return field == blob.fields.end() ? nullptr : &*field;
}

// Per point, the whole-number field `name` (a laser ring or a rig's sensor index); empty when the
// cloud has no such field. A value that is not a whole number within 0..65535 is an error.
std::vector<std::uint16_t> channelField(const pcl::PCLPointCloud2& blob, const std::string& name,
                                        const std::string& path) {
  const pcl::PCLPointField* field = findField(blob, name);
  if (!field) return {};
  std::vector<std::uint16_t> values(std::size_t{blob.width} * blob.height);
  forEachValue(blob, *field, path, [&](std::size_t i, double v) {
    if (!(v >= 0 && v <= 65535 && v == std::floor(v)))
      fail(path, "point " + std::to_string(i) + " has " + name + " " + std::to_string(v) +
                     ", not a whole number within 0..65535");
    values[i] = static_cast<std::uint16_t>(v);
  });
  return values;
}

// Converts a generic cloud into our point type, keeping intensity when the file has it, and a
// `ring` or `sensor` field (for a rig, see SensorRig.hpp).
Frame frameFromBlob(pcl::PCLPointCloud2& blob, const std::string& path) {
  for (const char* axis : {"x", "y", "z"})
    if (!hasField(blob, axis)) fail(path, std::string("no '") + axis + "' field");
  Frame frame;
  frame.source = path;
  // PCL's readers do not check every malformed file; its conversion trusts the sizes (and takes
  // the address of the first point even when there is none).
  const std::uint64_t points = std::uint64_t{blob.width} * blob.height;
  if (points == 0) return frame;
  if (blob.row_step < std::uint64_t{blob.width} * blob.point_step ||
      blob.data.size() < std::uint64_t{blob.row_step} * blob.height)
    fail(path, "the data is shorter than the header says");
  for (const auto& f : blob.fields)
    if (std::uint64_t{f.offset} + pcl::getFieldSize(f.datatype) * std::max<std::uint32_t>(f.count, 1) >
        blob.point_step)
      fail(path, "field '" + f.name + "' lies outside its point");
  for (const char* alias : {"reflectance", "i", "intensities"}) {
    if (hasField(blob, "intensity")) break;
    for (auto& f : blob.fields)
      if (f.name == alias) f.name = "intensity";
  }
  // Field by field, whatever their types (doubles from mapping tools, integer intensities), which
  // PCL's own conversion leaves at zero unless they are floats.
  frame.has_intensity = hasField(blob, "intensity");
  Cloud& cloud = *frame.cloud;
  cloud.resize(points);
  cloud.width = blob.width;
  cloud.height = blob.height;
  const auto into = [&](const char* name, float Point::*member) {
    forEachValue(blob, *findField(blob, name), path,
                 [&](std::size_t i, double v) { cloud[i].*member = static_cast<float>(v); });
  };
  into("x", &Point::x);
  into("y", &Point::y);
  into("z", &Point::z);
  if (frame.has_intensity) into("intensity", &Point::intensity);
  cloud.is_dense = std::all_of(cloud.begin(), cloud.end(), [](const Point& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  });
  frame.ring = channelField(blob, "ring", path);
  frame.sensor_field = channelField(blob, "sensor", path);
  return frame;
}

struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<std::string> types;
  std::uint64_t points = 0;
  std::string data;
  std::vector<double> viewpoint;  // tx ty tz qw qx qy qz
  std::uint64_t dataOffset = 0;
};

PcdHeader parsePcdHeader(const std::string& path, std::uintmax_t size, std::size_t maxPoints) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  PcdHeader h;
  std::uint64_t width = 0, height = 1;
  bool sawWidth = false, sawPoints = false;
  std::string line;
  std::set<std::string> seenKeys;
  for (int lineNo = 0; lineNo < 64; ++lineNo) {
    if (!std::getline(in, line)) fail(path, "truncated PCD header");
    if (line.size() > 4096 || std::any_of(line.begin(), line.end(), [](unsigned char c) {
          return c == 0 || (c < 32 && c != '\t' && c != '\r');
        }))
      fail(path, "not a PCD file (binary bytes in the header)");
    if (line.empty()) continue;
    auto words = splitWords(line);
    // PCL stops reading the header at a line of blanks (found by fuzz_pcd: a crash).
    if (words.empty()) fail(path, "a line of blanks in the PCD header, where PCL stops reading it");
    if (words[0][0] == '#') continue;
    const std::string& key = words[0];
    auto numbers = [&](auto& out) {
      for (std::size_t i = 1; i < words.size(); ++i) {
        // Whole numbers only: PCL reads "8VERSION" as no number at all (found by fuzz_pcd).
        std::size_t used = 0;
        try {
          out.push_back(std::stoi(words[i], &used));
        } catch (...) {
        }
        if (used == 0 || used != words[i].size()) fail(path, "bad " + key + " line in PCD header");
      }
    };
    auto count = [&]() -> std::uint64_t {
      if (words.size() != 2) fail(path, "bad " + key + " line in PCD header");
      try {
        std::size_t used = 0;
        const long long v = std::stoll(words[1], &used);
        if (v < 0 || used != words[1].size()) throw std::out_of_range("negative or not a number");
        return static_cast<std::uint64_t>(v);
      } catch (...) {
        fail(path, "bad " + key + " value in PCD header");
      }
    };
    // PCL reads a repeated line differently from us (found by fuzz_pcd: a crash).
    if (!seenKeys.insert(key).second) fail(path, "PCD header has two " + key + " lines");
    if (key == "VERSION") continue;
    if (key == "TYPE")
      h.types.assign(words.begin() + 1, words.end());
    else if (key == "FIELDS")
      h.fields.assign(words.begin() + 1, words.end());
    else if (key == "SIZE")
      numbers(h.sizes);
    else if (key == "COUNT")
      numbers(h.counts);
    else if (key == "WIDTH")
      width = count(), sawWidth = true;
    else if (key == "HEIGHT")
      height = count();
    else if (key == "POINTS")
      h.points = count(), sawPoints = true;
    else if (key == "VIEWPOINT") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        std::size_t used = 0;
        double v = NAN;
        try {
          v = std::stod(words[i], &used);
        } catch (...) {
        }
        // PCL reads it as floats.
        if (used != words[i].size() || !(std::abs(v) <= std::numeric_limits<float>::max()))
          fail(path, "bad VIEWPOINT line in PCD header");
        h.viewpoint.push_back(v);
      }
      if (h.viewpoint.size() != 7) fail(path, "bad VIEWPOINT line in PCD header");
      if (Eigen::Vector4d(h.viewpoint[3], h.viewpoint[4], h.viewpoint[5], h.viewpoint[6]).norm() < 1e-6)
        fail(path, "bad VIEWPOINT line in PCD header (a zero orientation quaternion)");
    } else if (key == "DATA") {
      if (words.size() != 2) fail(path, "bad DATA line in PCD header");
      h.data = words[1];
      h.dataOffset = static_cast<std::uint64_t>(in.tellg());
      break;
    } else {
      fail(path, "not a PCD file (unexpected header line '" + key + "')");
    }
  }
  if (h.data.empty()) fail(path, "PCD header has no DATA line");
  if (h.fields.empty()) fail(path, "PCD header has no FIELDS");
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.sizes.size() != h.fields.size() || h.counts.size() != h.fields.size())
    fail(path, "PCD header FIELDS, SIZE and COUNT disagree");
  for (const char* axis : {"x", "y", "z"})
    if (std::find(h.fields.begin(), h.fields.end(), axis) == h.fields.end())
      fail(path, std::string("PCD has no '") + axis + "' field");
  if (!sawWidth) fail(path, "PCD header has no WIDTH");
  if (!sawPoints) h.points = width * height;
  if (h.points != width * height) fail(path, "PCD POINTS disagrees with WIDTH x HEIGHT");
  checkPointCount(path, h.points, maxPoints);
  std::uint64_t pointSize = 0;
  for (std::size_t i = 0; i < h.sizes.size(); ++i) {
    if (h.sizes[i] <= 0 || h.sizes[i] > 8 || h.counts[i] <= 0 || h.counts[i] > 1 << 20)
      fail(path, "bad SIZE or COUNT in PCD header");
    pointSize += static_cast<std::uint64_t>(h.sizes[i]) * h.counts[i];
  }
  // A type and size PCL has no field type for leaves it reading fields of unknown size (found by
  // fuzz_pcd: a crash). Without TYPE, PCL takes every field for a 4-byte float.
  if (!h.types.empty() && h.types.size() != h.fields.size())
    fail(path, "PCD header FIELDS and TYPE disagree");
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    // PCL goes by the first letter, in either case.
    const char type = static_cast<char>(std::toupper(h.types.empty() ? 'F' : h.types[i][0]));
    const int bytes = h.sizes[i];
    const bool known = type == 'F'   ? bytes == 4 || bytes == 8
                       : type == 'B' ? bytes == 1
                                     : (type == 'I' || type == 'U') &&
                                           (bytes == 1 || bytes == 2 || bytes == 4 || bytes == 8);
    if (!known || (h.types.empty() && bytes != 4))
      fail(path, "PCD field '" + h.fields[i] + "' has TYPE " + std::string(1, type) + " of SIZE " +
                     std::to_string(bytes) + ", which PCL cannot read");
  }
  const std::uint64_t remaining = size - h.dataOffset;
  // PCL's reader goes on reading header lines after DATA: it skips empty and comment lines and
  // takes any line that begins with a keyword (FIELDS, COLUMNS, ...) for one, and then reads out
  // of bounds or asks for terabytes (found by fuzz_pcd, tests/fuzz/regressions/pcd).
  for (std::string row; std::getline(in, row);) {
    if (row.empty()) continue;
    const auto words = splitWords(row);
    if (!words.empty() && words[0][0] == '#') continue;
    for (const char* key : {"FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT",
                            "POINTS", "DATA", "VERSION"})
      if (!words.empty() && words[0].rfind(key, 0) == 0)
        fail(path, std::string("PCD data begins with ") + key + ", which PCL would read as a header line");
    break;
  }
  in.clear();
  in.seekg(static_cast<std::streamoff>(h.dataOffset));
  if (h.data == "binary") {
    if (h.points > remaining / std::max<std::uint64_t>(pointSize, 1))
      fail(path, "PCD header claims " + std::to_string(h.points) + " points but the file holds " +
                     std::to_string(remaining / pointSize));
  } else if (h.data == "binary_compressed") {
    std::uint32_t sizes[2] = {0, 0};
    if (remaining < 8 || !in.read(reinterpret_cast<char*>(sizes), 8))
      fail(path, "truncated compressed PCD data");
    if (sizes[0] > remaining - 8) fail(path, "compressed PCD data is truncated");
    if (sizes[1] != h.points * pointSize) fail(path, "compressed PCD data size disagrees with the header");
  } else if (h.data == "ascii") {
    std::uint64_t lines = 0;
    for (std::string row; std::getline(in, row);)
      if (!row.empty() && row.find_first_not_of(" \t\r") != std::string::npos) ++lines;
    if (lines < h.points)
      fail(path, "PCD header claims " + std::to_string(h.points) + " points but the file holds " +
                     std::to_string(lines));
  } else {
    fail(path, "unknown PCD DATA type '" + h.data + "'");
  }
  return h;
}

std::size_t plyTypeSize(const std::string& type) {
  static const std::map<std::string, std::size_t> sizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

void checkPlyHeader(const std::string& path, std::uintmax_t size, std::size_t maxPoints) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) fail(path, "not a PLY file");
  std::string format, element;
  std::uint64_t vertices = 0, vertexSize = 0;
  bool sawVertex = false, vertexFirst = true, variable = false;
  std::vector<std::string> props;
  for (int lineNo = 0; lineNo < 1000; ++lineNo) {
    if (!std::getline(in, line)) fail(path, "truncated PLY header");
    auto words = splitWords(line);
    if (words.empty()) continue;
    if (words[0] == "format" && words.size() >= 2)
      format = words[1];
    else if (words[0] == "element" && words.size() == 3) {
      element = words[1];
      if (element == "vertex") {
        sawVertex = true;
        try {
          vertices = std::stoull(words[2]);
        } catch (...) {
          fail(path, "bad vertex count in PLY header");
        }
      } else if (!sawVertex) {
        vertexFirst = false;
      }
    } else if (words[0] == "property" && element == "vertex") {
      if (words.size() >= 2 && words[1] == "list") {
        variable = true;
      } else if (words.size() == 3) {
        const std::size_t s = plyTypeSize(words[1]);
        if (s == 0) fail(path, "unknown PLY property type '" + words[1] + "'");
        vertexSize += s;
        props.push_back(words[2]);
      }
    } else if (words[0] == "end_header") {
      if (!sawVertex) fail(path, "PLY has no vertex element");
      for (const char* axis : {"x", "y", "z"})
        if (std::find(props.begin(), props.end(), axis) == props.end())
          fail(path, std::string("PLY has no '") + axis + "' property");
      const std::uint64_t remaining = size - static_cast<std::uint64_t>(in.tellg());
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail(path, "unknown PLY format '" + format + "'");
      checkPointCount(path, vertices, maxPoints);
      // An ascii vertex takes at least a digit and a separator per property.
      const std::uint64_t minVertexSize = format == "ascii" ? 2 * props.size() : vertexSize;
      if ((format == "ascii" || (vertexFirst && !variable)) && minVertexSize > 0 &&
          vertices > remaining / minVertexSize)
        fail(path, "PLY header claims " + std::to_string(vertices) + " vertices but the file is too short");
      return;
    }
  }
  fail(path, "PLY header too long");
}

}  // namespace

Frame readKittiBin(const std::string& path, std::size_t maxPoints) {
  const auto size = fileSize(path);
  if (size % 16 != 0)
    fail(path, "size " + std::to_string(size) +
                   " bytes is not a multiple of 16 (KITTI .bin is float32 x, y, z, reflectance)");
  const std::size_t n = size / 16;
  checkPointCount(path, n, maxPoints);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  std::vector<float> raw(n * 4);
  if (!in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(size)))
    fail(path, "read error");
  Frame frame;
  frame.source = path;
  frame.has_intensity = true;
  frame.cloud->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = (*frame.cloud)[i];
    p.x = raw[4 * i], p.y = raw[4 * i + 1], p.z = raw[4 * i + 2], p.intensity = raw[4 * i + 3];
  }
  frame.cloud->width = static_cast<std::uint32_t>(n);
  frame.cloud->height = 1;
  return frame;
}

Frame readPcd(const std::string& path, std::size_t maxPoints) {
  const auto size = fileSize(path);
  const PcdHeader header = parsePcdHeader(path, size, maxPoints);
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  pcl::PCDReader reader;
  int version = 0;
  if (reader.read(path, blob, origin, orientation, version) < 0)
    fail(path, "PCL could not read the PCD file");
  Frame frame = frameFromBlob(blob, path);
  if (!header.viewpoint.empty()) {
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
    pose.block<3, 3>(0, 0) = orientation.cast<double>().normalized().toRotationMatrix();
    pose.block<3, 1>(0, 3) = origin.head<3>().cast<double>();
    // Read as the sensor's pose in a world frame shared by the files, the points being in
    // sensor coordinates; the default (identity) VIEWPOINT says nothing.
    if (!pose.isIdentity(1e-12)) frame.viewpoint = pose;
  }
  return frame;
}

Frame readPly(const std::string& path, std::size_t maxPoints) {
  const auto size = fileSize(path);
  checkPlyHeader(path, size, maxPoints);
  pcl::PCLPointCloud2 blob;
  pcl::PLYReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  if (reader.read(path, blob, origin, orientation, version, 0) < 0)
    fail(path, "PCL could not read the PLY file");
  return frameFromBlob(blob, path);
}

Frame readFrame(const std::string& path, std::size_t maxPoints) {
  const std::string ext = lowerExtension(path);
  if (ext == ".bin") return readKittiBin(path, maxPoints);
  if (ext == ".pcd") return readPcd(path, maxPoints);
  if (ext == ".ply") return readPly(path, maxPoints);
  fileSize(path);
  fail(path, "unknown point cloud format '" + ext + "' (expected .bin, .pcd or .ply)");
}

namespace {

// Temporaries of writes in progress, so that a process ending on a signal can remove them. The
// mutex also covers the renames, so none happens once abandonWritesInProgress() holds it. Never
// destroyed: the thread ending the process may still use it while main() returns.
struct PendingWrites {
  std::mutex mutex;
  std::set<fs::path> temporaries;
};
PendingWrites& pendingWrites() {
  static auto* pending = new PendingWrites;
  return *pending;
}

fs::path temporaryFor(const fs::path& target) {
  std::random_device rd;
  return target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(rd()));
}

void removeTemporaries(std::vector<fs::path>& temporaries) {
  auto& pending = pendingWrites();
  const std::lock_guard<std::mutex> lock(pending.mutex);
  for (const auto& tmp : temporaries) {
    std::error_code ec;
    fs::remove(tmp, ec);
    pending.temporaries.erase(tmp);
  }
  temporaries.clear();
}

}  // namespace

void writeFilesAtomically(const std::vector<FileToWrite>& files, const ProgressObserver* progress) {
  auto& pending = pendingWrites();
  std::vector<fs::path> temporaries;
  try {
    for (const auto& file : files) {
      if (progress && progress->cancelRequested()) throw Cancelled{};
      const fs::path tmp = temporaryFor(file.path);
      {
        // Known before it exists, so that it never remains unknown.
        const std::lock_guard<std::mutex> lock(pending.mutex);
        pending.temporaries.insert(tmp);
        temporaries.push_back(tmp);
      }
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) fail(file.path, "cannot write (" + tmp.string() + ")");
      file.write(out);
      out.flush();
      if (!out) fail(file.path, "write error");
    }
    if (progress && progress->cancelRequested()) throw Cancelled{};
    const std::lock_guard<std::mutex> lock(pending.mutex);
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::error_code ec;
      fs::rename(temporaries[i], files[i].path, ec);
      if (ec)
        fail(files[i].path, "cannot rename " + temporaries[i].string() + " into place: " + ec.message());
      pending.temporaries.erase(temporaries[i]);
    }
  } catch (...) {
    removeTemporaries(temporaries);
    throw;
  }
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  writeFilesAtomically({{path, write}});
}

void abandonWritesInProgress() {
  auto& pending = pendingWrites();
  pending.mutex.lock();  // held until the process ends
  for (const auto& tmp : pending.temporaries) {
    std::error_code ec;
    fs::remove(tmp, ec);
  }
}

void writePcd(std::ostream& out, const Cloud& cloud) {
  out << "# .PCD v0.7 - written by DOR\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\n"
         "TYPE F F F F\nCOUNT 1 1 1 1\nWIDTH "
      << cloud.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cloud.size() << "\nDATA binary\n";
  std::vector<float> raw(cloud.size() * 4);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    raw[4 * i] = cloud[i].x, raw[4 * i + 1] = cloud[i].y, raw[4 * i + 2] = cloud[i].z;
    raw[4 * i + 3] = cloud[i].intensity;
  }
  out.write(reinterpret_cast<const char*>(raw.data()), static_cast<std::streamsize>(raw.size() * 4));
}

void writePcd(const std::string& path, const Cloud& cloud) {
  writeFileAtomically(path, [&](std::ostream& out) { writePcd(out, cloud); });
}

void writeKittiBin(const std::string& path, const Cloud& cloud) {
  writeFileAtomically(path, [&](std::ostream& out) {
    std::vector<float> raw(cloud.size() * 4);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      raw[4 * i] = cloud[i].x, raw[4 * i + 1] = cloud[i].y, raw[4 * i + 2] = cloud[i].z;
      raw[4 * i + 3] = cloud[i].intensity;
    }
    out.write(reinterpret_cast<const char*>(raw.data()), static_cast<std::streamsize>(raw.size() * 4));
  });
}

void writeLabels(std::ostream& out, const std::vector<std::uint8_t>& labels) {
  out.write(reinterpret_cast<const char*>(labels.data()), static_cast<std::streamsize>(labels.size()));
}

void writeLabels(const std::string& path, const std::vector<std::uint8_t>& labels) {
  writeFileAtomically(path, [&](std::ostream& out) { writeLabels(out, labels); });
}

std::vector<std::uint8_t> readLabels(const std::string& path) {
  const auto size = fileSize(path);
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> labels(size);
  if (!in.read(reinterpret_cast<char*>(labels.data()), static_cast<std::streamsize>(size)))
    fail(path, "read error");
  for (auto l : labels)
    if (l > 3) fail(path, "not a DOR label file (value " + std::to_string(l) + " outside 0..3)");
  return labels;
}

std::vector<std::uint32_t> readSemanticKittiLabels(const std::string& path) {
  const auto size = fileSize(path);
  if (size % 4 != 0)
    fail(path, "size " + std::to_string(size) +
                   " bytes is not a multiple of 4 (SemanticKITTI .label is uint32 per point)");
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint32_t> labels(size / 4);
  if (!in.read(reinterpret_cast<char*>(labels.data()), static_cast<std::streamsize>(size)))
    fail(path, "read error");
  return labels;
}

}  // namespace dor
