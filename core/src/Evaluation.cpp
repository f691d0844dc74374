#include "dor/core/Evaluation.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace dor {

bool isMovingClass(std::uint32_t semanticLabel) {
  const std::uint32_t cls = semanticLabel & 0xFFFFu;
  return cls >= 252 && cls <= 259;
}

Evaluation evaluate(const std::vector<std::uint8_t>& labels, const std::vector<std::uint32_t>& truth,
                    const Cloud* points, const EvaluationOptions& options) {
  if (labels.size() != truth.size())
    throw std::invalid_argument("labels have " + std::to_string(labels.size()) + " points, ground truth " +
                                std::to_string(truth.size()));
  if (points && points->size() != labels.size())
    throw std::invalid_argument("points have " + std::to_string(points->size()) + " entries, labels " +
                                std::to_string(labels.size()));
  constexpr std::uint8_t kDynamic = 3;
  Evaluation e;
  std::size_t predictedDynamic = 0;
  const std::set<std::uint16_t> slowInstances(options.slow_instances.begin(), options.slow_instances.end());
  std::map<std::uint32_t, ObjectScore> instances;  // keyed by the whole label: class and instance
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const bool moving = isMovingClass(truth[i]);
    const bool removed = labels[i] == kDynamic;
    const bool slow = moving && slowInstances.count(static_cast<std::uint16_t>(truth[i] >> 16));
    if (slow) {
      ++e.gt_slow;
      e.slow_found += removed;
    } else {
      predictedDynamic += removed;
      (moving ? e.gt_dynamic : e.gt_static) += 1;
      (moving ? e.dynamic_found : e.static_removed) += removed;
    }
    if ((truth[i] >> 16) == 0) continue;  // stuff classes carry no instance
    if (points) {
      const auto& p = (*points)[i];
      if (!std::isfinite(p.x) || std::hypot(p.x, p.y, p.z) > options.max_object_range) continue;
    }
    auto& inst = instances[truth[i]];
    inst.label = truth[i];
    inst.slow = slow;
    ++inst.points;
    inst.removed += removed;
  }
  e.sa = e.gt_static
             ? 100.0 * static_cast<double>(e.gt_static - e.static_removed) / static_cast<double>(e.gt_static)
             : 100.0;
  e.da =
      e.gt_dynamic ? 100.0 * static_cast<double>(e.dynamic_found) / static_cast<double>(e.gt_dynamic) : 100.0;
  e.aa = std::sqrt(e.sa * e.da);
  const std::size_t unionCount = e.gt_dynamic + predictedDynamic - e.dynamic_found;
  e.iou = unionCount ? 100.0 * static_cast<double>(e.dynamic_found) / static_cast<double>(unionCount) : 100.0;
  e.slow_da = e.gt_slow ? 100.0 * static_cast<double>(e.slow_found) / static_cast<double>(e.gt_slow) : 100.0;
  for (const auto& [key, inst] : instances) {
    e.instances.push_back(inst);
    if (inst.points < options.min_object_points || inst.slow) continue;
    const int right = isMovingClass(key) ? inst.removed : inst.points - inst.removed;
    ++e.objects;
    e.objects_correct += 2 * right >= inst.points;
  }
  e.object_accuracy = e.objects ? 100.0 * e.objects_correct / e.objects : 100.0;
  return e;
}

}  // namespace dor
