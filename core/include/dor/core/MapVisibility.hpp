#pragma once

#include <cstdint>
#include <vector>

#include "dor/core/Frame.hpp"
#include "dor/core/Params.hpp"
#include "dor/core/ScanSequence.hpp"

namespace dor {

// How the scans of a sequence saw a point of a map: `through` counts the scans whose return in
// its direction lay beyond it (by the visibility margin), so that the place was empty when they
// looked; `at` the scans that had a return there. Occluded and unobserved looks count in neither.
struct Sightings {
  std::uint32_t through = 0, at = 0;
};

// The sightings of each point of `map` (in the frame of scan `first`) by every scan of
// [first, last] within `range` of it, each looked up in the scan's own range image as the change
// stage looks a point up in the other frame (dor::visibilityChange with `params`). This is what
// the benchmark's map cleaners (Removert, OctoMap, DUFOMap) reason with: a place that most scans
// saw through held a moving object when it was mapped. Throws when a scan has no pose.
std::vector<Sightings> countSightings(const Cloud& map, const ScanSequence& sequence, std::size_t first,
                                      std::size_t last, const ChangeParams& params, double range);

}  // namespace dor
