#include "core/workers.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace gso {
namespace {

// Every k from 0 to count - 1 is done exactly once, on as many threads as asked (bounded by the work).
TEST(Workers, EveryTaskRunsOnceOnTheThreadsAsked) {
  for (long long jobs : {1LL, 2LL, 3LL, 50LL}) {
    std::mutex mu;
    std::vector<int> times(37, 0);
    std::set<std::thread::id> threads;
    runOnWorkers(37, jobs, [&](long long k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      std::lock_guard<std::mutex> lock(mu);
      ++times[static_cast<size_t>(k)];
      threads.insert(std::this_thread::get_id());
    });
    for (int t : times) EXPECT_EQ(t, 1) << "jobs " << jobs;
    EXPECT_LE(static_cast<long long>(threads.size()), jobs);
    if (jobs == 1) {
      EXPECT_EQ(threads.size(), 1u);
    }
  }
  int calls = 0;
  runOnWorkers(0, 4, [&](long long) { ++calls; });
  EXPECT_EQ(calls, 0);
}

// The first exception stops the workers from taking more and reaches the caller after they have returned.
TEST(Workers, TheFirstFailureStopsTheRestAndIsRethrown) {
  std::atomic<long long> started{0};
  try {
    runOnWorkers(1000, 2, [&](long long k) {
      ++started;
      if (k == 3) throw std::runtime_error("task 3 failed");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    FAIL() << "expected the task's exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 3 failed");
  }
  EXPECT_LT(started.load(), 1000) << "the others stopped taking tasks";
}

}  // namespace
}  // namespace gso
