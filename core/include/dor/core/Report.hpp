#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dor/core/Pipeline.hpp"

namespace dor {

// report.json: parameters, counts, per-stage times, clusters with their decisions, warnings.
// A frame's sampling as the change stage used it (degrees), as report.json gives it.
nlohmann::json resolutionJson(const ScanResolution& resolution);

nlohmann::json makeReport(const FramePair& pair, const PipelineResult& result, const PipelineParams& params);

// Writes what `dor run` writes into `dir` (created when missing): static_a.pcd, dynamic_a.pcd,
// labels_a.bin, labels_b.bin, report.json. The files replace earlier ones together (see
// writeFilesAtomically), after the stage "writing" is reported to `progress`; a cancellation
// leaves the earlier ones. Refuses to write over one of the input files.
void writeRunOutputs(const std::string& dir, const FramePair& pair, const PipelineResult& result,
                     const PipelineParams& params, ProgressObserver* progress = nullptr);

// Throws "<output>: is one of the inputs; choose another output folder" when writing the run's
// outputs into `dir` would replace one of the files `inputs`.
void refuseOutputsOverInputs(const std::string& dir, const std::vector<std::string>& inputs);

// Flips one cluster's decision by hand (GUI override); its points' labels follow, and so do the
// clusters taken along in its shadow (Cluster::part_of).
void overrideClusterDecision(PipelineResult& result, int clusterId, bool dynamic);

}  // namespace dor
