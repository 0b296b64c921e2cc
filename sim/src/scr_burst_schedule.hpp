#pragma once
// Where the bursts of wrong SCR poses go. The burst frames total round(fraction * n) exactly
// (so the realised fraction does not depend on luck), burst lengths are log-uniform in
// [min_frames, max_frames] (the last one shortened to hit the total), and the bursts are spread
// over the sequence at random with at least one good frame between two bursts.

#include <cstddef>
#include <vector>

#include "random.hpp"

namespace lcl::sim::detail {

/// Frames [begin, end) of one burst.
struct BurstSpan {
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// Bursts in ascending order, disjoint and separated. Preconditions (checked by the caller's
/// params validation): 0 <= fraction < 1, 1 <= min_frames <= max_frames.
std::vector<BurstSpan> scheduleBursts(std::size_t n_frames, double fraction, int min_frames,
                                      int max_frames, Rng& rng);

}  // namespace lcl::sim::detail
