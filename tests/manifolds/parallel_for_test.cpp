#include "parallel_for.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "escape/core/cancellation.hpp"

namespace escape {
namespace {

constexpr int kSeveralThreads = 4;

TEST(ParallelFor, RunsEveryIndexOnceWithTheResultsOfASequentialLoop) {
  const int count = 1000;
  std::vector<double> sequential(count);
  for (int k = 0; k < count; ++k) sequential[k] = std::sin(0.01 * k) * std::exp(-1e-3 * k);
  for (int threads : {1, 2, kSeveralThreads, 0}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    std::vector<double> parallel(count, 0.0);
    std::vector<std::atomic<int>> runs(count);
    const int used = detail::parallel_for(count, threads, [&](int k) {
      ++runs[k];
      parallel[k] = std::sin(0.01 * k) * std::exp(-1e-3 * k);
    });
    EXPECT_EQ(parallel, sequential);
    for (int k = 0; k < count; ++k) EXPECT_EQ(runs[k].load(), 1) << k;
    if (threads > 0) {
      EXPECT_EQ(used, threads);
    }
    EXPECT_GE(used, 1);
  }
  // Never more threads than indices.
  EXPECT_EQ(detail::parallel_for(3, 8, [](int) {}), 3);
  EXPECT_EQ(detail::parallel_for(0, 8, [](int) {}), 1);
}

// An exception in a worker reaches the caller with its message, after every thread has
// been joined: a slow body that started before the throw has finished when the caller
// catches, and no body runs afterwards.
TEST(ParallelFor, CarriesTheFirstExceptionToTheCallerAfterJoiningAllThreads) {
  for (int threads : {1, kSeveralThreads}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    const int count = 10000;
    std::atomic<int> started{0}, running{0};
    std::atomic<bool> slow_done{false};
    try {
      detail::parallel_for(count, threads, [&](int k) {
        ++started;
        ++running;
        if (k == 0) {
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
          slow_done = true;
        } else if (k == 5) {
          --running;
          throw std::runtime_error("the body failed at index " + std::to_string(k));
        } else {
          std::this_thread::sleep_for(std::chrono::microseconds(50));
        }
        --running;
      });
      ADD_FAILURE() << "no exception reached the caller";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "the body failed at index 5");
      EXPECT_TRUE(slow_done.load());
      EXPECT_EQ(running.load(), 0);
    }
    // No index was handed out after the failure: one thread stops at once, several finish
    // at most the body each of them had started (10000 bodies would take ~0.5 s).
    const int after_throw = started;
    if (threads == 1) {
      EXPECT_EQ(after_throw, 6);
    }
    EXPECT_LT(after_throw, count / 10);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(started.load(), after_throw);
  }
}

TEST(ParallelFor, KeepsOneExceptionWhenSeveralWorkersThrow) {
  for (int threads : {1, kSeveralThreads}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    try {
      detail::parallel_for(100, threads, [](int k) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        throw std::invalid_argument("index " + std::to_string(k));
      });
      ADD_FAILURE() << "no exception reached the caller";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("index ", 0), 0u) << e.what();
      if (threads == 1) {
        EXPECT_EQ(std::string(e.what()), "index 0");
      }
    }
  }
}

TEST(ParallelFor, CarriesExceptionsOfAnyType) {
  EXPECT_THROW(detail::parallel_for(10, kSeveralThreads,
                                    [](int k) {
                                      if (k == 3) throw 42;
                                    }),
               int);
}

// A cancellation request stops the loop between pieces: no index is handed out after it,
// Cancelled reaches the caller, and with the flag lowered the next loop runs in full.
TEST(ParallelFor, StopsBetweenPiecesWhenCancellationIsRequested) {
  clear_cancellation();
  const int count = 100000;
  for (int threads : {1, kSeveralThreads}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(detail::parallel_for(count, threads,
                                      [&](int k) {
                                        if (k == 10) request_cancellation();
                                        ++ran;
                                      }),
                 Cancelled);
    EXPECT_LT(ran.load(), 10 + 2 * kSeveralThreads) << threads;
    clear_cancellation();
    ran = 0;
    detail::parallel_for(count, threads, [&](int) { ++ran; });
    EXPECT_EQ(ran.load(), count);
  }
}

}  // namespace
}  // namespace escape
