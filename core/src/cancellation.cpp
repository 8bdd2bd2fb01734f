#include "escape/core/cancellation.hpp"

#include <atomic>

namespace escape {
namespace {

std::atomic<bool> requested{false};
static_assert(std::atomic<bool>::is_always_lock_free,
              "request_cancellation must be async-signal-safe: the flag must be lock-free");

}  // namespace

Cancelled::Cancelled() : std::runtime_error("cancelled: an interrupt was requested") {}

void request_cancellation() noexcept {
  requested.store(true, std::memory_order_relaxed);
}

void clear_cancellation() noexcept {
  requested.store(false, std::memory_order_relaxed);
}

bool cancellation_requested() noexcept {
  return requested.load(std::memory_order_relaxed);
}

void throw_if_cancelled() {
  if (cancellation_requested()) throw Cancelled();
}

}  // namespace escape
