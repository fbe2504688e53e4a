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
/// Number of chunks ParallelFor(n, grain, ...) will use.
inline int ParallelChunks(std::int64_t n, std::int64_t grain)
{
  return std::max<int>(
    1, static_cast<int>(std::min<std::int64_t>(GetNumberOfThreads(), grain > 0 ? n / grain : 1)));
}
} // namespace mm

#endif
