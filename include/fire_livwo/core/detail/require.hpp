#pragma once
/// @file Configuration checks shared by every module that throw std::invalid_argument naming the
/// key and its value.

#include <sstream>
#include <stdexcept>
#include <string>

namespace fire_livwo {
namespace detail {

/// Throws std::invalid_argument("<owner>.<key> = <value>: <requirement>") unless `ok`.
template <typename Value>
inline void require(bool ok, const char* owner, const char* key, const Value& value,
                    const char* requirement) {
  if (ok) return;
  std::ostringstream msg;
  msg << owner << "." << key << " = " << value << ": " << requirement;
  throw std::invalid_argument(msg.str());
}

}  // namespace detail
}  // namespace fire_livwo
