#include "scr_burst_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace lcl::sim::detail {
namespace {

// Lengths summing to `total`, each log-uniform in [min_frames, max_frames] but the last.
std::vector<std::size_t> drawLengths(std::size_t total, int min_frames, int max_frames, Rng& rng) {
  std::vector<std::size_t> lengths;
  std::size_t sum = 0;
  while (sum < total) {
    const double draw = rng.logUniform(min_frames, max_frames + 1.0);
    const auto length = std::min<std::size_t>(static_cast<std::size_t>(std::floor(draw)),
                                              static_cast<std::size_t>(max_frames));
    const std::size_t kept = std::min(length, total - sum);
    lengths.push_back(kept);
    sum += kept;
  }
  return lengths;
}

// Splits `good` frames into `gaps` gaps with random (exponential) weights; inner gaps
// (all but the first and last) get at least one frame.
std::vector<std::size_t> drawGaps(std::size_t good, std::size_t gaps, Rng& rng) {
  std::vector<std::size_t> out(gaps, 0);
  const std::size_t inner = gaps >= 2 ? gaps - 2 : 0;
  for (std::size_t g = 1; g + 1 < gaps; ++g) out[g] = 1;
  const std::size_t free_frames = good - inner;
  std::vector<double> weights(gaps);
  double weight_sum = 0.0;
  for (double& w : weights) {
    w = -std::log(rng.uniformPositive());
    weight_sum += w;
  }
  std::size_t assigned = 0;
  for (std::size_t g = 0; g < gaps; ++g) {
    const auto share = static_cast<std::size_t>(std::floor(weights[g] / weight_sum * free_frames));
    out[g] += share;
    assigned += share;
  }
  for (std::size_t g = 0; assigned < free_frames; g = (g + 1) % gaps, ++assigned) ++out[g];
  return out;
}

}  // namespace

std::vector<BurstSpan> scheduleBursts(std::size_t n_frames, double fraction, int min_frames,
                                      int max_frames, Rng& rng) {
  const auto total =
      static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n_frames)));
  if (total == 0) return {};
  std::vector<std::size_t> lengths = drawLengths(total, min_frames, max_frames, rng);
  const std::size_t good = n_frames - total;
  // Two bursts need a good frame between them, else they would be one burst; merge the
  // surplus into the last one if the good frames are too few.
  while (lengths.size() > 1 && lengths.size() - 1 > good) {
    lengths[lengths.size() - 2] += lengths.back();
    lengths.pop_back();
  }
  // Fisher-Yates with our own generator (std::shuffle's draws differ between libraries), so
  // the shortened last length can land anywhere.
  for (std::size_t i = lengths.size(); i > 1; --i) {
    const auto j =
        std::min(i - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(i)));
    std::swap(lengths[i - 1], lengths[j]);
  }
  const std::vector<std::size_t> gaps = drawGaps(good, lengths.size() + 1, rng);

  std::vector<BurstSpan> bursts;
  std::size_t frame = 0;
  for (std::size_t b = 0; b < lengths.size(); ++b) {
    frame += gaps[b];
    bursts.push_back({frame, frame + lengths[b]});
    frame += lengths[b];
  }
  return bursts;
}

}  // namespace lcl::sim::detail
