#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dor/core/Pipeline.hpp"

namespace dor {

// A decision made by hand on one cluster (the GUI's override, `dor run --overrides`). It is
// kept by the points the cluster covered, not by its id, so that it finds its object again
// after a re-run has re-clustered (another tolerance, another pair of the same scans).
struct HandDecision {
  int frame = 0;             // 0: A, 1: B
  std::vector<int> indices;  // ORIGINAL point indices of the cluster when decided, sorted
  bool dynamic = false;

  bool operator==(const HandDecision& o) const {
    return frame == o.frame && dynamic == o.dynamic && indices == o.indices;
  }
};

// The decision for cluster `c` of a result.
HandDecision handDecisionFor(const Cluster& c, bool dynamic);

// The id of the cluster of `result` that is the decision's object: the cluster of the same
// frame sharing the most points with it, when the shared points are at least `minOverlap` of
// the union of both (intersection over union); -1 when there is none.
int findDecidedCluster(const PipelineResult& result, const HandDecision& decision, double minOverlap = 0.5);

// Applies the decisions to `result` (labels, clusters, reasons) through overrideClusterDecision.
// The removed clusters that own shadow parts go first, so that a part's own decision wins over
// the one its owner passes on; of two decisions on one cluster the later wins. Returns the
// cluster each decision found, -1 for none (that decision is left out).
std::vector<int> applyHandDecisions(PipelineResult& result, const std::vector<HandDecision>& decisions);

// The file format (overrides.json, written beside the results):
//   {"format": "dor-hand-decisions", "version": 1, "inputs": {"a": ..., "b": ...},
//    "decisions": [{"frame": "A", "decision": "dynamic", "points": [17, 18, ...]}, ...]}
struct HandDecisionFile {
  std::vector<HandDecision> decisions;
  std::string input_a, input_b;  // the frames they were made on, as the file names them
};
// `inputA`, `inputB`: the frames' sources (Frame::source), so that a reader can tell.
nlohmann::json handDecisionsToJson(const std::vector<HandDecision>& decisions, const std::string& inputA,
                                   const std::string& inputB);
// Throws std::invalid_argument naming what is wrong.
HandDecisionFile handDecisionsFromJson(const nlohmann::json& json);
void writeHandDecisionsFile(const std::string& path, const std::vector<HandDecision>& decisions,
                            const std::string& inputA, const std::string& inputB);
// Throws std::runtime_error "<path>: <problem>".
HandDecisionFile loadHandDecisionsFile(const std::string& path);

}  // namespace dor
