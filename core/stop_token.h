// A stop condition for long computations (in the manner of OMPL's
// PlannerTerminationCondition): an optional deadline plus an optional cancel
// flag owned by the caller. The server wires them to a call's deadline and
// cancellation.
//
// Cheap to copy. The flag, when given, must outlive every copy; it may be set
// from any thread.

#ifndef PARAPATH_CORE_STOP_TOKEN_H_
#define PARAPATH_CORE_STOP_TOKEN_H_

#include <atomic>
#include <chrono>

#include "absl/status/status.h"

namespace parapath {

class StopToken {
 public:
  using Clock = std::chrono::steady_clock;

  // Never stops.
  StopToken() = default;
  StopToken(Clock::time_point deadline, const std::atomic<bool>* cancelled)
      : deadline_(deadline), cancelled_(cancelled) {}

  [[nodiscard]] static StopToken WithDeadline(Clock::time_point deadline) {
    return StopToken(deadline, nullptr);
  }

  // OK while the computation may go on; CANCELLED or DEADLINE_EXCEEDED once
  // it should stop.
  [[nodiscard]] absl::Status Check() const {
    if (cancelled_ != nullptr && cancelled_->load(std::memory_order_relaxed)) {
      return absl::CancelledError("the call was cancelled");
    }
    if (deadline_ != Clock::time_point::max() && Clock::now() >= deadline_) {
      return absl::DeadlineExceededError("the deadline passed during planning");
    }
    return absl::OkStatus();
  }

 private:
  Clock::time_point deadline_ = Clock::time_point::max();
  const std::atomic<bool>* cancelled_ = nullptr;
};

}  // namespace parapath

#endif  // PARAPATH_CORE_STOP_TOKEN_H_
