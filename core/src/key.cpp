#include "lcl/core/key.hpp"

namespace lcl {

std::string Key::toString() const {
  const char c = symbol();
  if (c == 0) return std::to_string(raw_);
  return std::string(1, c) + std::to_string(index());
}

std::ostream& operator<<(std::ostream& os, Key key) { return os << key.toString(); }

}  // namespace lcl
