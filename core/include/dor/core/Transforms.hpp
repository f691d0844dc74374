#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dor {

// Whitespace-separated numbers; throws "<where>: '<word>' is not a number".
std::vector<double> parseNumbers(const std::string& text, const std::string& where);
// 12 numbers (3x4 row-major) or 16 (4x4 row-major) -> homogeneous 4x4. Throws naming `what`.
Eigen::Matrix4d matrixFromRowMajor(const std::vector<double>& values, const std::string& what);
// A text file holding one 3x4 or 4x4 row-major matrix (whitespace or commas between numbers).
Eigen::Matrix4d readMatrixFile(const std::string& path);
// Rotation angle (deg) and translation length (m) of the difference between two rigid transforms.
double rotationErrorDeg(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b);
double translationError(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b);

}  // namespace dor
