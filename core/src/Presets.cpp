#include "dor/core/Presets.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace dor {
namespace fs = std::filesystem;

std::vector<std::string> presetFolders() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("DOR_PRESET_PATH")) {
    std::istringstream in(env);
    for (std::string dir; std::getline(in, dir, ':');)
      if (!dir.empty()) candidates.push_back(dir);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back((exe.parent_path().parent_path() / "share/dor/presets").string());
#ifdef DOR_INSTALL_PRESET_DIR
  candidates.push_back(DOR_INSTALL_PRESET_DIR);
#endif
#ifdef DOR_SOURCE_PRESET_DIR
  candidates.push_back(DOR_SOURCE_PRESET_DIR);
#endif
  std::vector<std::string> folders;
  for (const auto& dir : candidates) {
    if (!fs::is_directory(dir, ec)) continue;
    const std::string canonical = fs::canonical(dir, ec).string();
    if (std::find(folders.begin(), folders.end(), canonical) == folders.end()) folders.push_back(canonical);
  }
  return folders;
}

std::vector<PresetFile> listPresets(const std::vector<std::string>& folders) {
  std::vector<PresetFile> presets;
  for (const auto& dir : folders) {
    std::vector<PresetFile> here;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().extension() != ".json") continue;
      const std::string name = entry.path().stem().string();
      const bool known =
          std::any_of(presets.begin(), presets.end(), [&](const PresetFile& p) { return p.name == name; });
      if (!known) here.push_back({name, entry.path().string()});
    }
    std::sort(here.begin(), here.end(),
              [](const PresetFile& x, const PresetFile& y) { return x.name < y.name; });
    presets.insert(presets.end(), here.begin(), here.end());
  }
  return presets;
}

std::string findPreset(const std::string& name, const std::vector<std::string>& folders) {
  const auto presets = listPresets(folders);
  for (const auto& p : presets)
    if (p.name == name) return p.path;
  std::string known;
  for (const auto& p : presets) known += (known.empty() ? "" : ", ") + p.name;
  throw std::runtime_error("--preset: no preset '" + name + "' (" +
                           (known.empty() ? std::string("no preset folder found") : "known: " + known) + ")");
}

PipelineParams loadPreset(const std::string& name, const PipelineParams& base) {
  return loadParamsFile(findPreset(name), base);
}

}  // namespace dor
