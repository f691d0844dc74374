#pragma once

#include "dor/core/Pipeline.hpp"

namespace dor::ui {

// The built-in demo: the first two frames of dor::sim::generateSequence with the default
// SceneConfig, with the true B-to-A transform. Throws std::runtime_error when dor-gui was built
// without the scene generator.
FramePair makeDemoPair();
bool demoAvailable();

}  // namespace dor::ui
