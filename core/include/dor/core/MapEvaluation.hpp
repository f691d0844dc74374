#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dor/core/Evaluation.hpp"
#include "dor/core/ScanSequence.hpp"

namespace dor {

// A cleaned map scored as the DynamicMap benchmark (Zhang et al., ITSC 2023) scores one: every
// point of every scan of the range, brought into the map frame, is a ground-truth point; it was
// kept when the cleaned map has a point near it. Here "near" is "in the same voxel of the map's
// grid", since the map holds one point per voxel.
struct MapScore {
  std::size_t gt_static = 0, gt_dynamic = 0;
  std::size_t static_kept = 0, dynamic_removed = 0;
  double sa = 0, da = 0, aa = 0;  // percent: static kept, dynamic removed, sqrt(SA * DA)
};

struct SequenceEvaluation {
  MapScore map;
  // Each scan's own labels (labels/NAME.bin) against its ground truth.
  std::vector<std::pair<std::string, Evaluation>> scans;
  double mean_sa = 0, mean_da = 0, mean_aa = 0;  // DA over the scans that hold dynamic points
  std::size_t scans_with_dynamic = 0;
};

// Scores the output of a cleaned sequence (map.pcd, labels/, clean.json for the range and the
// voxel) against the sequence's ground truth. Throws std::runtime_error naming what is missing.
SequenceEvaluation evaluateCleanedSequence(const std::shared_ptr<const ScanSequence>& sequence,
                                           const std::string& out);

}  // namespace dor
