#pragma once

#include <cmath>

#include "dor/core/Pipeline.hpp"
#ifdef DOR_HAVE_SIM
#include "dor/sim/Sequence.hpp"
#endif

namespace dor::ui::test {

// A small generated street pair (fast pipeline runs), or null without the generator.
inline std::shared_ptr<const dor::FramePair> smallStreetPair() {
#ifdef DOR_HAVE_SIM
  static const auto pair = [] {
    dor::sim::SceneConfig config;
    config.lidar.points_scale = 0.2;
    auto seq = dor::sim::generateSequence(config);
    auto p = std::make_shared<dor::FramePair>();
    p->a = seq.frames[0].frame;
    p->b = seq.frames[1].frame;
    p->b_to_a = seq.transformBToA(0, 1);
    return p;
  }();
  return pair;
#else
  return nullptr;
#endif
}

// A hand-made pair: a few points, some of them non-finite.
inline dor::FramePair tinyPair() {
  dor::FramePair pair;
  for (int i = 0; i < 10; ++i) {
    dor::Point p;
    p.x = static_cast<float>(i);
    p.y = 1;
    p.z = i % 3 == 0 ? NAN : 0.5f * static_cast<float>(i);
    p.intensity = 0.1f * static_cast<float>(i);
    pair.a.cloud->push_back(p);
    p.z = 0.5f;
    pair.b.cloud->push_back(p);
  }
  pair.b_to_a(0, 3) = 1.0;  // B one metre behind
  return pair;
}

}  // namespace dor::ui::test
