#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"

namespace dor {

// Reads KITTI .bin (float32 x, y, z, reflectance), PCD (ascii, binary, binary_compressed) or PLY,
// chosen by extension. The header and size are checked before PCL sees the file, because PCL
// crashes on some malformed files. Throws std::runtime_error "<path>: <problem>".
Frame readFrame(const std::string& path);

Frame readKittiBin(const std::string& path);
Frame readPcd(const std::string& path);
Frame readPly(const std::string& path);

// Binary PCD with x y z intensity and the default VIEWPOINT (points in the frame's coordinates).
void writePcd(const std::string& path, const Cloud& cloud);
void writeKittiBin(const std::string& path, const Cloud& cloud);

// One uint8 per point.
void writeLabels(const std::string& path, const std::vector<std::uint8_t>& labels);
std::vector<std::uint8_t> readLabels(const std::string& path);
// SemanticKITTI .label: one uint32 per point, lower 16 bits class, upper 16 bits instance.
std::vector<std::uint32_t> readSemanticKittiLabels(const std::string& path);

// Writes through a temporary file in the same folder and renames it into place, so that a
// half-written file never remains under `path`. The temporary is removed on failure.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace dor
