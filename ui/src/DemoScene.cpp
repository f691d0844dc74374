#include "dor/ui/DemoScene.hpp"

#include <stdexcept>

#ifdef DOR_HAVE_SIM
#include "dor/sim/Sequence.hpp"
#endif

namespace dor::ui {

bool demoAvailable() {
#ifdef DOR_HAVE_SIM
  return true;
#else
  return false;
#endif
}

FramePair makeDemoPair() {
#ifdef DOR_HAVE_SIM
  const sim::SceneConfig config;
  auto sequence = sim::generateSequence(config);
  if (sequence.frames.size() < 2)
    throw std::runtime_error("demo scene: the generator returned fewer than 2 frames");
  FramePair pair;
  pair.a = sequence.frames[0].frame;
  pair.b = sequence.frames[1].frame;
  pair.b_to_a = sequence.transformBToA(0, 1);
  return pair;
#else
  throw std::runtime_error("this dor-gui was built without the demo scene generator (dor_sim)");
#endif
}

}  // namespace dor::ui
