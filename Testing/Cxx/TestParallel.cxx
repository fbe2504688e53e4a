// SPDX-License-Identifier: BSD-3-Clause
// mm::ParallelFor and mm::ParallelForEach on their pool of threads: every index exactly once, in
// the documented contiguous chunks (the determinism of every kernel rests on them), for several
// thread counts and sizes; calls from inside a chunk, from two threads at once and in a forked
// child (which do not get the pool and start their own threads) are as correct.
#include "Kernels/mmParallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

namespace
{
// Restores the process-wide thread count after a test.
struct ThreadCount
{
  int Saved = mm::GetNumberOfThreads();
  ~ThreadCount() { mm::SetNumberOfThreads(this->Saved); }
};

// ParallelFor over n with `grain`: each index's visit count and the chunk that visited it.
void Visit(std::int64_t n, std::int64_t grain, std::vector<int>& count, std::vector<int>& chunk)
{
  count.assign(static_cast<std::size_t>(n), 0);
  chunk.assign(static_cast<std::size_t>(n), -1);
  std::vector<std::atomic<int>> c(static_cast<std::size_t>(n));
  for (auto& a : c)
    a = 0;
  mm::ParallelFor(n, grain,
    [&](int t, std::int64_t b, std::int64_t e)
    {
      for (std::int64_t i = b; i < e; ++i)
      {
        ++c[static_cast<std::size_t>(i)];
        chunk[static_cast<std::size_t>(i)] = t;
      }
    });
  for (std::int64_t i = 0; i < n; ++i)
    count[static_cast<std::size_t>(i)] = c[static_cast<std::size_t>(i)];
}
} // namespace

TEST(Parallel, EveryIndexOnceInContiguousChunks)
{
  ThreadCount keep;
  for (const int threads : { 1, 2, 3, 7 })
  {
    mm::SetNumberOfThreads(threads);
    for (const std::int64_t n : { 0, 1, 5, 1000, 100003 })
      for (const std::int64_t grain : { 1, 64 })
      {
        std::vector<int> count, chunk;
        Visit(n, grain, count, chunk);
        const int chunks = mm::ParallelChunks(n, grain);
        for (std::int64_t i = 0; i < n; ++i)
        {
          ASSERT_EQ(count[static_cast<std::size_t>(i)], 1) << threads << " " << n << " " << i;
          // Chunk t holds [n t / chunks, n (t + 1) / chunks).
          const int t = chunk[static_cast<std::size_t>(i)];
          ASSERT_GE(i, n * t / chunks);
          ASSERT_LT(i, n * (t + 1) / chunks);
        }
      }
  }
}

TEST(Parallel, ForEachVisitsEveryItemOnce)
{
  ThreadCount keep;
  for (const int threads : { 1, 2, 5 })
  {
    mm::SetNumberOfThreads(threads);
    std::vector<std::atomic<int>> c(777);
    for (auto& a : c)
      a = 0;
    mm::ParallelForEach(777, [&](int, std::int64_t i) { ++c[static_cast<std::size_t>(i)]; });
    for (auto& a : c)
      ASSERT_EQ(a.load(), 1);
  }
}

TEST(Parallel, CallsFromInsideAChunk)
{
  ThreadCount keep;
  mm::SetNumberOfThreads(3);
  std::atomic<std::int64_t> sum{ 0 };
  mm::ParallelFor(6, 1,
    [&](int, std::int64_t b, std::int64_t e)
    {
      for (std::int64_t i = b; i < e; ++i)
        mm::ParallelFor(1000, 1,
          [&](int, std::int64_t b2, std::int64_t e2)
          {
            for (std::int64_t j = b2; j < e2; ++j)
              sum += i * 1000 + j;
          });
    });
  // sum over i < 6, j < 1000 of (1000 i + j)
  EXPECT_EQ(sum.load(), 1000 * 1000 * 15 + 6 * (999 * 1000 / 2));
}

TEST(Parallel, TwoCallersAtOnce)
{
  ThreadCount keep;
  mm::SetNumberOfThreads(2);
  std::int64_t totals[2] = { 0, 0 };
  auto caller = [&](int k)
  {
    for (int round = 0; round < 300; ++round)
    {
      std::vector<std::int64_t> part(2, 0);
      const int chunks = mm::ParallelFor(5000, 1,
        [&](int t, std::int64_t b, std::int64_t e)
        {
          for (std::int64_t i = b; i < e; ++i)
            part[static_cast<std::size_t>(t)] += i;
        });
      for (int t = 0; t < chunks; ++t)
        totals[k] += part[static_cast<std::size_t>(t)];
    }
  };
  std::thread a(caller, 0), b(caller, 1);
  a.join();
  b.join();
  const std::int64_t once = 5000LL * 4999 / 2;
  EXPECT_EQ(totals[0], 300 * once);
  EXPECT_EQ(totals[1], 300 * once);
}

TEST(Parallel, ChildOfAForkAfterThePoolStarted)
{
  // The pool's threads are not in a forked child: its calls must start their own (a pool that
  // waited for them would hang).
  ThreadCount keep;
  mm::SetNumberOfThreads(2);
  std::atomic<int> warm{ 0 };
  mm::ParallelFor(100, 1, [&](int, std::int64_t b, std::int64_t e) { warm += static_cast<int>(e - b); });
  ASSERT_EQ(warm.load(), 100);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0)
  {
    std::atomic<int> n{ 0 };
    mm::ParallelFor(1000, 1, [&](int, std::int64_t b, std::int64_t e) { n += static_cast<int>(e - b); });
    _exit(n.load() == 1000 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

// The default thread count follows the CPU affinity (mpirun binds each rank to its cores): with
// the calling thread bound to one CPU, one thread; unbound again, its former mask's count.
TEST(Parallel, DefaultFollowsTheAffinity)
{
  cpu_set_t before;
  CPU_ZERO(&before);
  ASSERT_EQ(sched_getaffinity(0, sizeof(before), &before), 0);
  const int cores = CPU_COUNT(&before);
  mm::SetNumberOfThreads(0);
  EXPECT_EQ(mm::AvailableCores(), cores);
  EXPECT_EQ(mm::GetNumberOfThreads(), cores);
  int first = 0;
  while (!CPU_ISSET(first, &before))
    ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
  EXPECT_EQ(mm::AvailableCores(), 1);
  EXPECT_EQ(mm::GetNumberOfThreads(), 1);
  mm::SetNumberOfThreads(3); // an explicit count wins
  EXPECT_EQ(mm::GetNumberOfThreads(), 3);
  mm::SetNumberOfThreads(0);
  ASSERT_EQ(sched_setaffinity(0, sizeof(before), &before), 0);
  EXPECT_EQ(mm::GetNumberOfThreads(), cores);
}
