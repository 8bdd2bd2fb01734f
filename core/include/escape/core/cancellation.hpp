#pragma once
// Cancellation of long computations: one process-wide flag that a front end raises (a signal
// handler on Ctrl-C, another thread, a timeout) and that the library's long loops poll
// between their pieces of work (the rays of a boundary, the steps of a continuation, the
// points of a sweep, the evaluations of a global search). A loop that finds it raised throws
// Cancelled; what the loop had computed is dropped.
//
//   request_cancellation();   // e.g. in a SIGINT handler
//   ...
//   for (int k = 0; k < rays; ++k) {
//     throw_if_cancelled();
//     solve_ray(k);
//   }
//   ...
//   clear_cancellation();     // before the next computation
//
// The flag is a lock-free std::atomic<bool>: every function here is thread-safe, and
// request_cancellation() is async-signal-safe (it may be called from a signal handler).
// The flag stays raised until clear_cancellation(), so every loop that polls it stops, also
// one that runs after another loop swallowed the first Cancelled.

#include <stdexcept>

namespace escape {

// Thrown by throw_if_cancelled() when cancellation was requested. A std::runtime_error, so
// that a front end that catches std::exception still reports it; one that can tell the user
// about an interrupt (the Python module raises KeyboardInterrupt) catches it first.
class Cancelled : public std::runtime_error {
 public:
  Cancelled();
};

// Raises the flag. Thread-safe and async-signal-safe.
void request_cancellation() noexcept;
// Lowers the flag. Thread-safe.
void clear_cancellation() noexcept;
// Whether the flag is raised. Thread-safe.
bool cancellation_requested() noexcept;
// Throws Cancelled if the flag is raised; otherwise nothing (one relaxed atomic load).
void throw_if_cancelled();

}  // namespace escape
