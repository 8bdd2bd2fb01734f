#pragma once
// parallel_for(count, threads, body): body(k) for every k in [0, count), spread over a pool
// of threads that each take the next index (rays differ widely in cost, so a static split
// would leave threads idle). The calling thread works too. `threads` <= 0 means one per
// hardware thread; never more threads than indices. body must not throw (a throw inside a
// pool thread would terminate the program): the callers record failures per index.
// Returns the number of threads used.

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace escape::detail {

template <class Body>
int parallel_for(int count, int threads, Body&& body) {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int used = std::max(1, std::min(count, threads > 0 ? threads : hardware));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int k = next++; k < count; k = next++) body(k);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < used; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return used;
}

}  // namespace escape::detail
