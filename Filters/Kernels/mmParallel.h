// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmParallel.h
 * @brief A minimal deterministic parallel-for for the kernels (std::thread, no VTK).
 *
 * The range [0, n) is cut into contiguous chunks, one per thread; results that each chunk writes
 * to its own slot are merged in chunk order, so output does not depend on the thread count.
 * The thread count is process-wide: SetNumberOfThreads (default: AvailableCores(), the cores
 * the process may run on).
 *
 * The chunks run on a process-wide pool of threads, started on first use and kept (a flow on
 * Brodmann makes about 3,000 parallel calls: starting threads for each cost more than some of
 * the loops). A call from inside a chunk, while another thread uses the pool, or in a child
 * process forked after the pool started, starts its own threads instead, so nesting,
 * concurrent callers and fork (Python's multiprocessing) work as before.
 */
#ifndef mmParallel_h
#define mmParallel_h

#include <algorithm>  // For std::min
#include <atomic>     // For std::atomic
#include <cstdint>    // For int64_t
#include <functional> // For std::function

namespace mm
{
/// The cores this process may run on: its CPU affinity mask (under `mpirun`, which binds each
/// rank to its cores, or `taskset`), else std::thread::hardware_concurrency(); at least 1.
int AvailableCores();
/// The threads the kernels use: SetNumberOfThreads's count, or AvailableCores() when unset.
int GetNumberOfThreads();
/// n > 0: use n threads; 0 (or less): the default, AvailableCores().
void SetNumberOfThreads(int n);

/// Runs job(0) on the calling thread and job(1) ... job(workers - 1) on others; returns when
/// all are done.
void RunWorkers(int workers, const std::function<void(int)>& job);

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
  RunWorkers(threads, [&](int t) { fn(t, n * t / threads, n * (t + 1) / threads); });
  return threads;
}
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
  if (threads <= 1)
    work(0);
  else
    RunWorkers(threads, work);
}
inline int ParallelWorkers(std::int64_t n)
{
  return static_cast<int>(
    std::max<std::int64_t>(1, std::min<std::int64_t>(GetNumberOfThreads(), n)));
}
inline int ParallelChunks(std::int64_t n, std::int64_t grain)
{
  return std::max<int>(
    1, static_cast<int>(std::min<std::int64_t>(GetNumberOfThreads(), grain > 0 ? n / grain : 1)));
}
} // namespace mm

#endif
