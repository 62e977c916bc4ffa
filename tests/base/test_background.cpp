// SPDX-License-Identifier: MIT
// base::Background: the task runs on another thread and is done when wait() returns; what it
// throws comes out of wait(); the destructor waits for it (no task outlives its scope).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "skinmesh/base/background.hpp"

namespace skinmesh {
namespace {

TEST(Background, RunsOnAnotherThreadAndIsDoneAfterWait) {
  std::thread::id ran_on;
  int result = 0;
  base::Background task([&] {
    ran_on = std::this_thread::get_id();
    result = 42;
  });
  task.wait();
  EXPECT_EQ(result, 42);
  EXPECT_NE(ran_on, std::this_thread::get_id());
  task.wait();  // a second wait has nothing to join or rethrow
}

TEST(Background, WaitRethrowsWhatTheTaskThrew) {
  base::Background task([] { throw std::runtime_error("the task's failure"); });
  try {
    task.wait();
    FAIL() << "wait() returned";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the task's failure");
  }
}

TEST(Background, TheDestructorWaitsForTheTask) {
  std::atomic<bool> finished{false};
  {
    base::Background task([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      finished = true;
    });
  }
  EXPECT_TRUE(finished.load());
}

TEST(Background, TheDestructorDropsAnExceptionNotWaitedFor) {
  { base::Background task([] { throw std::runtime_error("dropped"); }); }
  SUCCEED();  // reached: the exception did not terminate the program
}

}  // namespace
}  // namespace skinmesh
