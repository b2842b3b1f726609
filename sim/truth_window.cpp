#include "sim/truth_window.hpp"

#include <algorithm>
#include <limits>

namespace rtr::sim {

TruthWindow::TruthWindow(TruthHistory initial, Time to) : samples_(std::move(initial)), to_(to) {
  complete_ = !samples_.empty() && samples_.latest().stamp >= to_;
}

bool TruthWindow::append(const TruthSample& sample) {
  bool wake = false;
  {
    const std::lock_guard lock(mutex_);
    if (complete_ || abandoned_) return complete_;
    samples_.push(sample);
    complete_ = sample.stamp >= to_;
    wake = complete_ || sample.stamp > wanted_;
    // Every waiter wakes and re-registers what it still needs.
    if (wake) wanted_ = Time{std::numeric_limits<std::int64_t>::max()};
  }
  if (wake) cv_.notify_all();
  return complete_;
}

void TruthWindow::abandon() {
  {
    const std::lock_guard lock(mutex_);
    if (complete_) return;
    abandoned_ = true;
  }
  cv_.notify_all();
}

bool TruthWindow::complete() const {
  const std::lock_guard lock(mutex_);
  return complete_;
}

bool TruthWindow::abandoned() const {
  const std::lock_guard lock(mutex_);
  return abandoned_;
}

void TruthWindow::waitFor(Time t, std::unique_lock<std::mutex>& lock) const {
  // A sample later than t fixes the bracket of t (TruthHistory::bracket): the interpolation is
  // then the same as in the complete window.
  auto ready = [&] {
    return complete_ || abandoned_ || (!samples_.empty() && samples_.latest().stamp > t);
  };
  while (!ready()) {
    wanted_ = std::min(wanted_, t);
    cv_.wait(lock);
  }
}

SE3 TruthWindow::poseAt(Time t) const {
  std::unique_lock lock(mutex_);
  waitFor(t, lock);
  return samples_.poseAt(t);
}

Vec6 TruthWindow::twistAt(Time t) const {
  std::unique_lock lock(mutex_);
  waitFor(t, lock);
  return samples_.twistAt(t);
}

TruthSample TruthWindow::at(Time t) const {
  std::unique_lock lock(mutex_);
  waitFor(t, lock);
  return samples_.at(t);
}

}  // namespace rtr::sim
