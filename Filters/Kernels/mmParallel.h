// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmParallel.h
 * @brief A minimal deterministic parallel-for for the kernels (std::thread, no VTK).
 *
 * The range [0, n) is cut into contiguous chunks, one per thread; results that each chunk writes
 * to its own slot are merged in chunk order, so output does not depend on the thread count.
 * The thread count is process-wide: SetNumberOfThreads (default: hardware concurrency).
 */
#ifndef mmParallel_h
#define mmParallel_h

#include <algorithm> // For std::min
#include <atomic>    // For std::atomic
#include <cstdint>   // For int64_t
#include <thread>    // For std::thread
#include <vector>    // For std::vector

namespace mm
{
int GetNumberOfThreads();
void SetNumberOfThreads(int n);

/// Call fn(chunk, begin, end) for every chunk of [0, n); returns the number of chunks used.
template <typename F>
int ParallelFor(std::int64_t n, std::int64_t grain, F&& fn)
{
  const int threads = std::max<int>(
    1, static_cast<int>(std::min<std::int64_t>(GetNumberOfThreads(), grain > 0 ? n / grain : 1)));
  if (threads <= 1)
  {
    if (n > 0)
      fn(0, std::int64_t(0), n);
    return 1;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t]() { fn(t, n * t / threads, n * (t + 1) / threads); });
  fn(0, std::int64_t(0), n / threads);
  for (auto& th : pool)
    th.join();
  return threads;
}
/// Call fn(worker, i) for every i in [0, n), handing out the indices one at a time (for a few
/// tasks of uneven size, such as one per material). Each call must write only its own results;
/// `worker` in [0, threads) identifies the thread, for per-thread scratch space.
template <typename F>
void ParallelForEach(std::int64_t n, F&& fn)
{
  const int threads =
    static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(GetNumberOfThreads(), n)));
  std::atomic<std::int64_t> next{ 0 };
  auto work = [&](int worker)
  {
    for (std::int64_t i; (i = next++) < n;)
      fn(worker, i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool)
    th.join();
}
/// Number of workers ParallelForEach(n, ...) will use.
inline int ParallelWorkers(std::int64_t n)
{
  return static_cast<int>(
    std::max<std::int64_t>(1, std::min<std::int64_t>(GetNumberOfThreads(), n)));
}
/// Number of chunks ParallelFor(n, grain, ...) will use.
inline int ParallelChunks(std::int64_t n, std::int64_t grain)
{
  return std::max<int>(
    1, static_cast<int>(std::min<std::int64_t>(GetNumberOfThreads(), grain > 0 ? n / grain : 1)));
}
} // namespace mm

#endif
