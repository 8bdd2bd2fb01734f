#pragma once
// parallel_for(count, threads, body): body(k) for every k in [0, count), spread over a pool
// of threads that each take the next index (rays differ widely in cost, so a static split
// would leave threads idle). The calling thread works too. `threads` <= 0 means one per
// hardware thread; never more threads than indices. Returns the number of threads used.
//
// An exception from body (in any thread) reaches the caller: the first one is kept, no
// index is handed out after it, the bodies already running finish, every thread is joined,
// and then it is rethrown. Callers that want a result for every index record failures per
// index instead of throwing.

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "escape/core/cancellation.hpp"

namespace escape::detail {

template <class Body>
int parallel_for(int count, int threads, Body&& body) {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int used = std::max(1, std::min(count, threads > 0 ? threads : hardware));
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::exception_ptr first;
  auto fail = [&](std::exception_ptr e) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!first) first = std::move(e);
    failed = true;
  };
  auto worker = [&] {
    while (!failed) {
      const int k = next++;
      if (k >= count) return;
      try {
        escape::throw_if_cancelled();
        body(k);
      } catch (...) {
        fail(std::current_exception());
      }
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < used; ++t) pool.emplace_back(worker);
  } catch (...) {
    fail(std::current_exception());  // no thread: the ones started are still joined
  }
  worker();
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
  return used;
}

}  // namespace escape::detail
