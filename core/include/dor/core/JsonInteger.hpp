#pragma once
// Reading an integer a file gives. nlohmann's get<int>() casts whatever number it finds: a
// float beyond the type's range is undefined behaviour and a large integer wraps, so a file's
// 1e99 or 2^40 would turn into some index. integerFrom takes integers that fit and nothing else.
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

namespace dor {

// The integer `value` holds, or std::invalid_argument naming `what` (e.g. "\"gap\"").
template <class T>
T integerFrom(const nlohmann::json& value, const std::string& what) {
  static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>);
  if (value.is_number_float())
    throw std::invalid_argument(what + " must be an integer of at most " +
                                std::to_string(std::numeric_limits<T>::max()) + ", not " + value.dump());
  if (!value.is_number_integer())
    throw std::invalid_argument(what + " must be an integer, not " + std::string(value.type_name()));
  const auto tooLarge = [&] {
    return std::invalid_argument(what + " must be at most " + std::to_string(std::numeric_limits<T>::max()));
  };
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) throw tooLarge();
    return static_cast<T>(v);
  }
  const auto v = value.get<std::int64_t>();
  if constexpr (std::is_unsigned_v<T>) {
    if (v < 0) throw std::invalid_argument(what + " must not be negative");
    if (static_cast<std::uint64_t>(v) > std::numeric_limits<T>::max()) throw tooLarge();
  } else {
    if (v < std::numeric_limits<T>::min())
      throw std::invalid_argument(what + " must be at least " +
                                  std::to_string(std::numeric_limits<T>::min()));
    if (v > std::numeric_limits<T>::max()) throw tooLarge();
  }
  return static_cast<T>(v);
}

// The integers of a JSON list, each as integerFrom reads it.
template <class T>
std::vector<T> integersFrom(const nlohmann::json& list, const std::string& what) {
  if (!list.is_array()) throw std::invalid_argument(what + " must be a list");
  std::vector<T> out;
  out.reserve(list.size());
  for (const auto& value : list) out.push_back(integerFrom<T>(value, what + " entry"));
  return out;
}

}  // namespace dor
