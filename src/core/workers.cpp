#include "core/workers.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"

namespace gso {

void runOnWorkers(long long count, long long jobs_wanted, const std::function<void(long long)>& task) {
  if (count <= 0) return;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const long long jobs = std::max<long long>(
      1, std::min<long long>({jobs_wanted > 0 ? jobs_wanted : hw, count, 4LL * static_cast<long long>(hw)}));
  std::atomic<long long> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;  // guards error
  std::exception_ptr error;
  // Everything a worker does is inside the try: an exception (bad_alloc under a memory limit, say) that left
  // the thread would terminate gso.
  auto worker = [&] {
    try {
      while (!stop.load()) {
        const long long k = next.fetch_add(1);
        if (k >= count) return;
        task(k);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(jobs));  // no reallocation below: a vector of running threads never unwinds
  for (long long k = 0; k < jobs; ++k) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      if (pool.empty()) throw UserError(fmt::format("cannot start a worker thread: {}", e.what()));
      std::fprintf(stderr, "gso: could start only %zu of %lld worker threads (%s)\n", pool.size(), jobs, e.what());
      break;
    } catch (const std::bad_alloc&) {
      if (pool.empty()) throw;
      break;
    }
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace gso
