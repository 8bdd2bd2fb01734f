// The cancellation flag: raised, it makes every poll throw Cancelled until it is lowered;
// raised from a signal handler or another thread, it is seen by the polling thread.

#include "escape/core/cancellation.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <stdexcept>
#include <thread>

namespace escape {
namespace {

TEST(Cancellation, ARaisedFlagMakesEveryPollThrowUntilItIsCleared) {
  clear_cancellation();
  EXPECT_FALSE(cancellation_requested());
  EXPECT_NO_THROW(throw_if_cancelled());
  request_cancellation();
  EXPECT_TRUE(cancellation_requested());
  EXPECT_THROW(throw_if_cancelled(), Cancelled);
  EXPECT_THROW(throw_if_cancelled(), std::runtime_error);  // the flag stays raised
  clear_cancellation();
  EXPECT_FALSE(cancellation_requested());
  EXPECT_NO_THROW(throw_if_cancelled());
}

TEST(Cancellation, ASignalHandlerOrAnotherThreadStopsAPollingLoop) {
  clear_cancellation();
  void (*previous)(int) = std::signal(SIGUSR1, [](int) { request_cancellation(); });
  ASSERT_NE(previous, SIG_ERR);
  std::thread sender([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::raise(SIGUSR1);
  });
  const auto start = std::chrono::steady_clock::now();
  long polls = 0;
  EXPECT_THROW(
      {
        while (std::chrono::steady_clock::now() - start < std::chrono::seconds(10)) {
          throw_if_cancelled();
          ++polls;
        }
      },
      Cancelled);
  sender.join();
  std::signal(SIGUSR1, previous);
  EXPECT_GT(polls, 0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  clear_cancellation();
}

}  // namespace
}  // namespace escape
