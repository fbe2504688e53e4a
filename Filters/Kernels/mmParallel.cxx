// SPDX-License-Identifier: BSD-3-Clause
#include "mmParallel.h"

#include <atomic>

namespace mm
{
namespace
{
std::atomic<int> Threads{ 0 };
}
int GetNumberOfThreads()
{
  const int t = Threads.load();
  if (t > 0)
    return t;
  const unsigned h = std::thread::hardware_concurrency();
  return h ? static_cast<int>(h) : 1;
}
void SetNumberOfThreads(int n)
{
  Threads.store(n > 0 ? n : 0);
}
} // namespace mm
