#pragma once

#include <cstdint>
#include <vector>

#include "dor/core/Frame.hpp"

namespace dor {

// SemanticKITTI classes 252-259 are moving.
bool isMovingClass(std::uint32_t semanticLabel);

// One ground-truth instance (within max_object_range when the points are given).
struct ObjectScore {
  std::uint32_t label = 0;  // SemanticKITTI class | instance << 16
  int points = 0, removed = 0;
  bool slow = false;  // one of EvaluationOptions::slow_instances
};

struct Evaluation {
  std::size_t gt_static = 0, gt_dynamic = 0;
  std::size_t static_removed = 0;  // ground-truth static points labelled dynamic
  std::size_t dynamic_found = 0;   // ground-truth dynamic points labelled dynamic
  double sa = 0, da = 0, aa = 0;   // percent
  double iou = 0;                  // percent, moving-object IoU
  int objects = 0, objects_correct = 0;
  double object_accuracy = 0;  // percent
  // Points of the slow movers, scored apart (EvaluationOptions::slow_instances).
  std::size_t gt_slow = 0, slow_found = 0;
  double slow_da = 100;  // percent
  std::vector<ObjectScore> instances;
};

struct EvaluationOptions {
  int min_object_points = 15;    // points within max_object_range
  double max_object_range = 30;  // m, from the sensor; needs the points
  // Instance ids (label >> 16) of moving objects too slow to be told from standing: their points
  // count in gt_slow and slow_da only, not in SA, DA, IoU or the object accuracy.
  std::vector<std::uint16_t> slow_instances;
};

// `labels`: DOR labels (3 = dynamic) per point; `truth`: SemanticKITTI labels; `points`
// (optional, same order) limits the object-level score to instances near the sensor.
Evaluation evaluate(const std::vector<std::uint8_t>& labels, const std::vector<std::uint32_t>& truth,
                    const Cloud* points = nullptr, const EvaluationOptions& options = {});

}  // namespace dor
