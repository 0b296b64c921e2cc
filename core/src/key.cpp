#include "lcl/core/key.hpp"

#include "lcl/core/exceptions.hpp"

namespace lcl {

std::uint64_t Key::throwIndexTooLarge(char symbol, std::uint64_t index) {
  throw InvalidArgument("Key('" + std::string(1, symbol) + "', " + std::to_string(index) +
                        "): the index does not fit in " + std::to_string(kIndexBits) + " bits");
}

std::string Key::toString() const {
  const char c = symbol();
  if (c == 0) return std::to_string(raw_);
  return std::string(1, c) + std::to_string(index());
}

std::ostream& operator<<(std::ostream& os, Key key) { return os << key.toString(); }

}  // namespace lcl
