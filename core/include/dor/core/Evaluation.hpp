#pragma once

#include <cstdint>
#include <vector>

#include "dor/core/Frame.hpp"

namespace dor {

// SemanticKITTI classes 252-259 are moving.
bool isMovingClass(std::uint32_t semanticLabel);

struct Evaluation {
  std::size_t gt_static = 0, gt_dynamic = 0;
  std::size_t static_removed = 0;  // ground-truth static points labelled dynamic
  std::size_t dynamic_found = 0;   // ground-truth dynamic points labelled dynamic
  double sa = 0, da = 0, aa = 0;   // percent
  double iou = 0;                  // percent, moving-object IoU
  int objects = 0, objects_correct = 0;
  double object_accuracy = 0;  // percent
};

struct EvaluationOptions {
  int min_object_points = 15;    // points within max_object_range
  double max_object_range = 30;  // m, from the sensor; needs the points
};

// `labels`: DOR labels (3 = dynamic) per point; `truth`: SemanticKITTI labels; `points`
// (optional, same order) limits the object-level score to instances near the sensor.
Evaluation evaluate(const std::vector<std::uint8_t>& labels, const std::vector<std::uint32_t>& truth,
                    const Cloud* points = nullptr, const EvaluationOptions& options = {});

}  // namespace dor
