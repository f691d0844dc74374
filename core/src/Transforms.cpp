#include "dor/core/Transforms.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dor {

std::vector<double> parseNumbers(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  std::vector<double> values;
  for (std::string w; in >> w;) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(w, &used));
      if (used != w.size()) throw std::invalid_argument(w);
    } catch (...) {
      throw std::runtime_error(where + ": '" + w + "' is not a number");
    }
  }
  return values;
}

Eigen::Matrix4d matrixFromRowMajor(const std::vector<double>& values, const std::string& what) {
  if (values.size() != 12 && values.size() != 16)
    throw std::runtime_error(what + ": expected 12 (3x4) or 16 (4x4) numbers, found " +
                             std::to_string(values.size()));
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) throw std::runtime_error(what + ": non-finite number");
    m(static_cast<int>(i / 4), static_cast<int>(i % 4)) = values[i];
  }
  if (values.size() == 16 && !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9))
    throw std::runtime_error(what + ": last row of a 4x4 transform must be 0 0 0 1");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if (!(r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-3) || r.determinant() < 0)
    throw std::runtime_error(what + ": the rotation part is not a rotation");
  return m;
}

Eigen::Matrix4d readMatrixFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  std::replace(text.begin(), text.end(), ',', ' ');
  return matrixFromRowMajor(parseNumbers(text, path), path);
}

double rotationErrorDeg(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  const Eigen::Matrix3d d = a.topLeftCorner<3, 3>().transpose() * b.topLeftCorner<3, 3>();
  return Eigen::AngleAxisd(d).angle() * 180.0 / M_PI;
}

double translationError(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return (a.topRightCorner<3, 1>() - b.topRightCorner<3, 1>()).norm();
}

}  // namespace dor
