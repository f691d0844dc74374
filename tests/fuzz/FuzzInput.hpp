#pragma once

// How one fuzz input holds a whole KITTI sequence folder: the files below, in this order, joined
// by kSeparator. An input with fewer parts leaves the later files out; an empty part is an
// empty file. Shared by the target (Fuzz.cpp) and the seed writer (Seeds.cpp).
#include <string>
#include <vector>

namespace dor::fuzz {

inline const char* const kSeparator = "\n%%dor-file%%\n";
inline const std::vector<std::string> kSequenceFiles = {"poses.txt",           "calib.txt",
                                                        "times.txt",           "velodyne/000000.bin",
                                                        "velodyne/000001.bin", "labels/000000.label"};

inline std::vector<std::string> splitParts(const std::string& data) {
  std::vector<std::string> parts;
  const std::string separator = kSeparator;
  std::size_t from = 0;
  while (parts.size() < kSequenceFiles.size()) {
    const std::size_t at = data.find(separator, from);
    parts.push_back(data.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) break;
    from = at + separator.size();
  }
  return parts;
}

inline std::string joinParts(const std::vector<std::string>& parts) {
  std::string data;
  for (std::size_t i = 0; i < parts.size(); ++i) data += (i ? kSeparator : "") + parts[i];
  return data;
}

}  // namespace dor::fuzz
