#include "lcl/frontends/strategies/strategy.hpp"

#include <algorithm>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {

Strategy::Strategy(std::unique_ptr<Selector> selector, std::vector<std::unique_ptr<Filter>> filters,
                   ScrRetryParams retry)
    : selector_(std::move(selector)), filters_(std::move(filters)), retry_(retry) {
  if (!selector_) throw InvalidArgument("Strategy: selector is null");
  delay_ = selector_->delay();
  for (std::size_t k = 0; k < filters_.size(); ++k) {
    if (!filters_[k]) throw InvalidArgument("Strategy: filter " + std::to_string(k) + " is null");
    delay_ = std::max(delay_, filters_[k]->delay());
    scr_half_window_ = std::max(scr_half_window_, filters_[k]->scrHalfWindow());
  }
}

std::optional<StrategyDecision> Strategy::step(FrameAccess& frames) {
  const std::size_t newest = frames.newest();
  std::optional<StrategyDecision> decision;
  // One frame arrives per call, so exactly one frame becomes decidable.
  if (newest >= delay_ && next_frame_ <= newest - delay_) decision = decide(frames, next_frame_++);
  if (!decision) decision = decideDeferred(frames, false);
  return decision;
}

std::vector<StrategyDecision> Strategy::finish(FrameAccess& frames) {
  std::vector<StrategyDecision> decisions;
  for (; next_frame_ <= frames.newest(); ++next_frame_) {
    if (auto decision = decide(frames, next_frame_)) decisions.push_back(std::move(*decision));
  }
  while (auto decision = decideDeferred(frames, true)) decisions.push_back(std::move(*decision));
  return decisions;
}

std::optional<StrategyDecision> Strategy::decide(FrameAccess& frames, std::size_t i) {
  // The selector sees every frame (it may count frames since its last choice).
  const bool selected = selector_->select(frames, i);
  if (!selected && retries_left_ == 0) return std::nullopt;
  retries_left_ = selected ? retry_.retry_frames : retries_left_ - 1;
  const bool can_pay = affordable(frames, i);
  // Behind the selections already waiting, or waiting itself if beyond the budget.
  if (retry_.defer_frames > 0 && (!deferred_.empty() || !can_pay)) {
    deferred_.push_back({i, retries_left_});
    retries_left_ = 0;
    return std::nullopt;
  }
  if (!can_pay) {  // the selection is dropped, not passed on
    retries_left_ = 0;
    return beyondBudget(i);
  }
  StrategyDecision decision = check(frames, i);
  if (decision.rejected_by != "no_scr_pose") retries_left_ = 0;
  return decision;
}

std::optional<StrategyDecision> Strategy::decideDeferred(FrameAccess& frames, bool final) {
  if (deferred_.empty()) return std::nullopt;
  Deferred& waiting = deferred_.front();
  if (affordable(frames, waiting.frame)) {
    StrategyDecision decision = check(frames, waiting.frame);  // may throw: stays in line
    if (decision.rejected_by == "no_scr_pose" && waiting.retries_left > 0 &&
        waiting.frame < frames.newest()) {
      ++waiting.frame;  // passed on to the next frame, still first in line
      --waiting.retries_left;
    } else {
      deferred_.pop_front();
    }
    return decision;
  }
  if (!final && frames.newest() - waiting.frame <= retry_.defer_frames) return std::nullopt;
  const std::size_t expired = waiting.frame;
  deferred_.pop_front();
  return beyondBudget(expired);
}

StrategyDecision Strategy::beyondBudget(std::size_t i) {
  StrategyDecision decision;
  decision.frame = i;
  decision.rejected_by = "query_budget";
  return decision;
}

bool Strategy::affordable(const FrameAccess& frames, std::size_t i) const {
  const std::size_t first = i - std::min(i, scr_half_window_);
  const std::size_t last = std::min(frames.newest(), i + scr_half_window_);
  return frames.scrAffordable(first, last);
}

StrategyDecision Strategy::check(FrameAccess& frames, std::size_t i) {
  StrategyDecision decision;
  decision.frame = i;
  decision.scr = frames.scr(i);
  if (!decision.scr) {
    decision.rejected_by = "no_scr_pose";
    return decision;
  }
  std::size_t passed = 0;
  for (; passed < filters_.size(); ++passed) {
    if (!filters_[passed]->check(frames, i, *decision.scr).accepted) {
      decision.rejected_by = filters_[passed]->name();
      break;
    }
  }
  decision.accepted = passed == filters_.size();
  for (std::size_t k = 0; k < passed; ++k) filters_[k]->observe(i, decision.accepted);
  return decision;
}

std::string Strategy::name() const {
  std::string name = selector_->name();
  for (const auto& filter : filters_) name += "+" + filter->name();
  return name;
}

}  // namespace lcl::frontends
