#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Progress.hpp"

namespace dor {

// A frame of more points than this is refused before it is read (`--max-points` raises it), so
// that a file far larger than memory allows, or a header claiming billions, stops with a message
// instead of the kernel's out-of-memory killer.
inline constexpr std::size_t kDefaultMaxPoints = 10'000'000;
// Memory `dor run` needs per point of a frame (both frames, every stage's data): measured 300 MB
// at its peak on a pair of 1 M-point frames.
inline constexpr std::size_t kRunBytesPerPoint = 300;

// Reads KITTI .bin (float32 x, y, z, reflectance), PCD (ascii, binary, binary_compressed) or PLY,
// chosen by extension. The header and size are checked before PCL sees the file, because PCL
// crashes on some malformed files. Throws std::runtime_error "<path>: <problem>".
Frame readFrame(const std::string& path, std::size_t maxPoints = kDefaultMaxPoints);

Frame readKittiBin(const std::string& path, std::size_t maxPoints = kDefaultMaxPoints);
Frame readPcd(const std::string& path, std::size_t maxPoints = kDefaultMaxPoints);
Frame readPly(const std::string& path, std::size_t maxPoints = kDefaultMaxPoints);

// Binary PCD with x y z intensity and the default VIEWPOINT (points in the frame's coordinates).
void writePcd(const std::string& path, const Cloud& cloud);
void writePcd(std::ostream& out, const Cloud& cloud);
void writeKittiBin(const std::string& path, const Cloud& cloud);

// One uint8 per point.
void writeLabels(const std::string& path, const std::vector<std::uint8_t>& labels);
void writeLabels(std::ostream& out, const std::vector<std::uint8_t>& labels);
std::vector<std::uint8_t> readLabels(const std::string& path);
// SemanticKITTI .label: one uint32 per point, lower 16 bits class, upper 16 bits instance.
std::vector<std::uint32_t> readSemanticKittiLabels(const std::string& path);

// Writes through a temporary file in the same folder and renames it into place, so that a
// half-written file never remains under `path`. The temporary is removed on failure.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

struct FileToWrite {
  std::string path;
  std::function<void(std::ostream&)> write;
};
// Writes every file to a temporary name in its folder, then renames them all into place at
// once, so that a failure or a cancellation leaves every earlier file as it was and no
// temporary. `progress` is asked between files; when it cancels, nothing is replaced and
// Cancelled is thrown.
void writeFilesAtomically(const std::vector<FileToWrite>& files, const ProgressObserver* progress = nullptr);

// For a process about to end on a signal without unwinding (from a normal thread, never a
// signal handler): removes the temporaries of writes in progress and stops any of them from
// being renamed into place. Never call it in a process that goes on.
void abandonWritesInProgress();

}  // namespace dor
