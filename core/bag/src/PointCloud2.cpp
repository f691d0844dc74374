#include "PointCloud2.hpp"

#include <cstring>
#include <optional>
#include <stdexcept>

namespace dor::bag {
namespace {

using Field = sensor_msgs::PointField;

std::size_t sizeOf(std::uint8_t datatype) {
  switch (datatype) {
    case Field::INT8:
    case Field::UINT8:
      return 1;
    case Field::INT16:
    case Field::UINT16:
      return 2;
    case Field::INT32:
    case Field::UINT32:
    case Field::FLOAT32:
      return 4;
    case Field::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

const char* typeName(std::uint8_t datatype) {
  static const char* names[] = {"?",     "int8",   "uint8",   "int16",  "uint16",
                                "int32", "uint32", "float32", "float64"};
  return datatype <= Field::FLOAT64 ? names[datatype] : "?";
}

std::string layout(const sensor_msgs::PointCloud2& cloud) {
  std::string out;
  for (const auto& f : cloud.fields)
    out += (out.empty() ? "" : " ") + f.name + ":" + typeName(f.datatype) + "@" + std::to_string(f.offset);
  return "fields " + (out.empty() ? std::string("none") : out) + ", point step " +
         std::to_string(cloud.point_step);
}

template <typename T>
double load(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return static_cast<double>(value);
}

double read(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case Field::INT8:
      return load<std::int8_t>(p);
    case Field::UINT8:
      return load<std::uint8_t>(p);
    case Field::INT16:
      return load<std::int16_t>(p);
    case Field::UINT16:
      return load<std::uint16_t>(p);
    case Field::INT32:
      return load<std::int32_t>(p);
    case Field::UINT32:
      return load<std::uint32_t>(p);
    case Field::FLOAT32:
      return load<float>(p);
    default:
      return load<double>(p);
  }
}

}  // namespace

Frame frameFromPointCloud2(const sensor_msgs::PointCloud2& cloud, const std::string& where) {
  const auto fail = [&](const std::string& problem) {
    throw std::runtime_error(where + ": " + problem + " (" + layout(cloud) + ")");
  };
  static_assert(sizeof(float) == 4 && sizeof(double) == 8);
  if (cloud.is_bigendian) fail("big-endian point data is not supported");
  const auto find = [&](std::initializer_list<const char*> names) -> std::optional<Field> {
    for (const char* name : names)
      for (const auto& f : cloud.fields)
        if (f.name == name) {
          if (sizeOf(f.datatype) == 0) fail("field '" + f.name + "' has an unknown type");
          if (f.offset + sizeOf(f.datatype) > cloud.point_step)
            fail("field '" + f.name + "' reaches past the point step");
          return f;
        }
    return std::nullopt;
  };
  Field axes[3];
  for (int a = 0; a < 3; ++a) {
    const char* name = a == 0 ? "x" : a == 1 ? "y" : "z";
    const auto f = find({name});
    if (!f) fail(std::string("no '") + name + "' field");
    if (f->datatype != Field::FLOAT32 && f->datatype != Field::FLOAT64)
      fail(std::string("'") + name + "' is " + typeName(f->datatype) + ", not float32 or float64");
    axes[a] = *f;
  }
  const auto intensity = find({"intensity", "reflectance", "i", "intensities"});

  const std::size_t width = cloud.width, height = cloud.height;
  if (static_cast<std::size_t>(cloud.row_step) < width * cloud.point_step)
    fail("row step " + std::to_string(cloud.row_step) + " is shorter than " + std::to_string(width) +
         " points");
  if (cloud.data.size() < static_cast<std::size_t>(cloud.row_step) * height)
    fail(std::to_string(cloud.data.size()) + " data bytes for " + std::to_string(height) + " rows of " +
         std::to_string(cloud.row_step));

  Frame frame;
  frame.source = where;
  frame.has_intensity = intensity.has_value();
  frame.cloud->reserve(width * height);
  for (std::size_t row = 0; row < height; ++row)
    for (std::size_t col = 0; col < width; ++col) {
      const std::uint8_t* p = cloud.data.data() + row * cloud.row_step + col * cloud.point_step;
      Point point;
      point.x = static_cast<float>(read(p + axes[0].offset, axes[0].datatype));
      point.y = static_cast<float>(read(p + axes[1].offset, axes[1].datatype));
      point.z = static_cast<float>(read(p + axes[2].offset, axes[2].datatype));
      point.intensity =
          intensity ? static_cast<float>(read(p + intensity->offset, intensity->datatype)) : 0.f;
      frame.cloud->push_back(point);
    }
  frame.cloud->is_dense = false;
  return frame;
}

}  // namespace dor::bag
