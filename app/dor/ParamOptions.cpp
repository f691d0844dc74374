#include "ParamOptions.hpp"

#include "dor/core/Presets.hpp"

void ParamOptions::addTo(CLI::App& app) {
  app.add_option("--params", paramsFile, "parameter JSON (see `dor params`); applies over --preset");
  std::string names;
  for (const auto& p : dor::listPresets()) names += (names.empty() ? "" : ", ") + p.name;
  app.add_option("--preset", preset,
                 "parameter preset by name (" + (names.empty() ? std::string("none found") : names) + ")");
}

dor::PipelineParams ParamOptions::params() const {
  const dor::PipelineParams base = preset.empty() ? dor::PipelineParams{} : dor::loadPreset(preset);
  return paramsFile.empty() ? base : dor::loadParamsFile(paramsFile, base);
}
