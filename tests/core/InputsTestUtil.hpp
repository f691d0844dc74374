#pragma once

#include <stdexcept>
#include <string>

#include "dor/core/Inputs.hpp"

namespace dor::test {

// The message loadFramePair refuses `spec` with; empty when it loads.
inline std::string loadError(const InputSpec& spec) {
  try {
    loadFramePair(spec);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace dor::test
