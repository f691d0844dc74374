#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "dor/core/Pipeline.hpp"

namespace dor {

// report.json: parameters, counts, per-stage times, clusters with their decisions, warnings.
nlohmann::json makeReport(const FramePair& pair, const PipelineResult& result, const PipelineParams& params);

// Writes what `dor run` writes into `dir` (created when missing): static_a.pcd, dynamic_a.pcd,
// labels_a.bin, labels_b.bin, report.json. Every file goes through a temporary name. Refuses to
// write over one of the input files.
void writeRunOutputs(const std::string& dir, const FramePair& pair, const PipelineResult& result,
                     const PipelineParams& params);

// Flips one cluster's decision by hand (GUI override); its points' labels follow, and so do the
// clusters taken along in its shadow (Cluster::part_of).
void overrideClusterDecision(PipelineResult& result, int clusterId, bool dynamic);

}  // namespace dor
