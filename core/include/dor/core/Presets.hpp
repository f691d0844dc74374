#pragma once

#include <string>
#include <vector>

#include "dor/core/Params.hpp"

// Named parameter presets: JSON files (whole or partial parameter sets, as `dor params` prints
// them) called NAME.json in the preset folders. `dor run --preset NAME`, `dor-gui --preset NAME`
// and the GUI's preset menu read them.
namespace dor {

// Where presets are looked up, first match wins: the folders of $DOR_PRESET_PATH (separated
// by ':'), share/dor/presets beside the executable (an installed or relocated copy), the
// install prefix's share/dor/presets and resources/presets of the source tree (a build).
// Only folders that exist are listed.
std::vector<std::string> presetFolders();

struct PresetFile {
  std::string name;  // the file name without .json: "vlp-16"
  std::string path;
};
// Every preset of the folders, by name; a name found twice is the first folder's.
std::vector<PresetFile> listPresets(const std::vector<std::string>& folders = presetFolders());
// The file of preset `name`; throws std::runtime_error listing the known names when there is none.
std::string findPreset(const std::string& name, const std::vector<std::string>& folders = presetFolders());
// The preset applied on top of `base`; throws std::runtime_error "<path>: <problem>".
PipelineParams loadPreset(const std::string& name, const PipelineParams& base = {});

}  // namespace dor
