// SPDX-License-Identifier: BSD-3-Clause
#include "mmParallel.h"

#include <atomic>
#include <condition_variable>
#include <unistd.h> // For getpid
#if defined(__linux__)
#include <sched.h> // For sched_getaffinity
#endif
#include <mutex>
#include <thread>
#include <vector>

namespace mm
{
namespace
{
std::atomic<int> Threads{ 0 };

// Threads that wait for jobs: RunWorkers publishes a job with a new generation number, the
// first `workers - 1` pool threads run their part of it, the last one to finish wakes the
// caller.
class Pool
{
public:
  // Whether this call got the pool (else the caller starts its own threads).
  bool Run(int workers, const std::function<void(int)>& job)
  {
    // In a child forked after the pool started, its threads do not exist: no pool there.
    if (InPool || getpid() != this->Owner || !this->Busy.try_lock())
      return false;
    std::unique_lock<std::mutex> lock(this->Mutex);
    while (static_cast<int>(this->Workers.size()) < workers - 1)
    {
      const int index = static_cast<int>(this->Workers.size()) + 1;
      this->Workers.emplace_back([this, index]() { this->Serve(index); });
    }
    this->Job = &job;
    this->Count = workers;
    this->Remaining = workers - 1;
    ++this->Generation;
    lock.unlock();
    this->Start.notify_all();
    InPool = true; // a call from inside job(0) starts its own threads (Busy is held here)
    job(0);
    InPool = false;
    lock.lock();
    this->Done.wait(lock, [this]() { return this->Remaining == 0; });
    this->Job = nullptr;
    lock.unlock();
    this->Busy.unlock();
    return true;
  }

private:
  void Serve(int index)
  {
    InPool = true;
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(this->Mutex);
    for (;;)
    {
      this->Start.wait(lock, [&]() { return this->Generation != seen; });
      seen = this->Generation;
      if (index >= this->Count)
        continue;
      const std::function<void(int)>* job = this->Job;
      lock.unlock();
      (*job)(index);
      lock.lock();
      if (--this->Remaining == 0)
        this->Done.notify_one();
    }
  }

  static thread_local bool InPool; // on the pool's threads, and on a caller inside its job
  std::mutex Busy;  // held by the caller whose job runs
  std::mutex Mutex; // guards the fields below
  std::condition_variable Start, Done;
  std::vector<std::thread> Workers;
  const std::function<void(int)>* Job = nullptr;
  int Count = 0, Remaining = 0;
  std::uint64_t Generation = 0;
  const pid_t Owner = getpid();
};
thread_local bool Pool::InPool = false;

Pool& ThePool()
{
  // Never destroyed: its threads wait on it until the process ends (no join at exit, no
  // dependence on the order of static destructors when a plugin unloads).
  static Pool* pool = new Pool;
  return *pool;
}
} // namespace

int AvailableCores()
{
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0)
  {
    const int n = CPU_COUNT(&set);
    if (n > 0)
      return n;
  }
#endif
  const unsigned h = std::thread::hardware_concurrency();
  return h ? static_cast<int>(h) : 1;
}

int GetNumberOfThreads()
{
  const int t = Threads.load();
  return t > 0 ? t : AvailableCores();
}

void SetNumberOfThreads(int n)
{
  Threads.store(n > 0 ? n : 0);
}

void RunWorkers(int workers, const std::function<void(int)>& job)
{
  if (workers <= 1)
  {
    job(0);
    return;
  }
  if (ThePool().Run(workers, job))
    return;
  std::vector<std::thread> own;
  for (int t = 1; t < workers; ++t)
    own.emplace_back([&job, t]() { job(t); });
  job(0);
  for (auto& th : own)
    th.join();
}
} // namespace mm
