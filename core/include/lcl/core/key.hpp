#pragma once
/// @file key.hpp
/// A variable's name: a symbol character and an index packed in 64 bits, as in GTSAM.
/// `X(12)` prints as `x12`; a key made from a bare integer prints as that integer.

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace lcl {

class Key {
 public:
  static constexpr int kIndexBits = 56;
  static constexpr std::uint64_t kIndexMask = (std::uint64_t{1} << kIndexBits) - 1;

  constexpr Key() = default;
  /// A plain numeric key (symbol 0); g2o vertex ids map to these.
  constexpr explicit Key(std::uint64_t raw) : raw_(raw) {}
  /// A symbol key such as ('x', 12). Throws InvalidArgument if the index does not fit in 56
  /// bits (it would alias another key).
  constexpr Key(char symbol, std::uint64_t index)
      : raw_((static_cast<std::uint64_t>(static_cast<unsigned char>(symbol)) << kIndexBits) |
             (index <= kIndexMask ? index : throwIndexTooLarge(symbol, index))) {}

  constexpr std::uint64_t raw() const { return raw_; }
  constexpr char symbol() const { return static_cast<char>(raw_ >> kIndexBits); }
  constexpr std::uint64_t index() const { return raw_ & kIndexMask; }
  /// `x12` for a symbol key, `12` for a plain one.
  std::string toString() const;

  friend constexpr bool operator==(Key a, Key b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Key a, Key b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Key a, Key b) { return a.raw_ < b.raw_; }

 private:
  [[noreturn]] static std::uint64_t throwIndexTooLarge(char symbol, std::uint64_t index);

  std::uint64_t raw_ = 0;
};

using KeyVector = std::vector<Key>;

std::ostream& operator<<(std::ostream& os, Key key);

/// Short names for the usual variables: poses X, landmarks L, velocities V, biases B.
namespace symbols {
constexpr Key X(std::uint64_t i) { return Key('x', i); }
constexpr Key L(std::uint64_t i) { return Key('l', i); }
constexpr Key V(std::uint64_t i) { return Key('v', i); }
constexpr Key B(std::uint64_t i) { return Key('b', i); }
}  // namespace symbols

}  // namespace lcl

template <>
struct std::hash<lcl::Key> {
  std::size_t operator()(lcl::Key key) const noexcept {
    // splitmix64 finalizer: consecutive indices spread over the buckets.
    std::uint64_t z = key.raw() + 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<std::size_t>(z ^ (z >> 31));
  }
};
