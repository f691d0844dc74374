#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace dor::sim {

// The item called `name`; throws std::invalid_argument naming the known ones ("unknown sensor
// 'x' (known: a, b)").
template <typename T>
const T& findByName(const std::vector<T>& items, const std::string& name, const std::string& what) {
  std::string known;
  for (const auto& item : items) {
    if (item.name == name) return item;
    known += (known.empty() ? "" : ", ") + item.name;
  }
  throw std::invalid_argument("unknown " + what + " '" + name + "' (known: " + known + ")");
}

}  // namespace dor::sim
