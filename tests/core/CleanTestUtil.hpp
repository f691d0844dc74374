#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "../sim/SimTestUtil.hpp"

namespace dor::test {

// Every file of a cleaned sequence's folder by relative path, without what holds times: the
// per-scan reports and report.json's totals and scans (its other keys stay).
inline std::map<std::string, std::string> cleanOutputs(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    const auto relative = std::filesystem::relative(entry.path(), dir).string();
    if (!entry.is_regular_file() || relative.rfind("reports/", 0) == 0) continue;
    std::string bytes = sim::test::readBytes(entry.path());
    if (relative == "report.json") {
      auto report = nlohmann::json::parse(bytes);
      report.erase("totals");
      report.erase("scans");
      bytes = report.dump();
    }
    files[relative] = bytes;
  }
  return files;
}

}  // namespace dor::test
