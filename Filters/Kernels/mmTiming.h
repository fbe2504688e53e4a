// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmTiming.h
 * @brief Phase timings for benchmarks: printed to stderr only when an environment variable is
 * set (MM_CURE_TIMING, MM_PARTITION_TIMING, MM_FLOW_TIMING), free otherwise. Private to the
 * module (not installed).
 */
#ifndef mmTiming_h
#define mmTiming_h

#include <chrono>  // For steady_clock
#include <cstdio>  // For fprintf
#include <cstdlib> // For getenv
#include <string>  // For std::string

namespace mm
{
class PhaseTimer
{
public:
  /// `what` prefixes every line; timing is on when the variable `env` is set.
  PhaseTimer(const char* what, const char* env)
    : What(what)
    , On(std::getenv(env) != nullptr)
    , Last(std::chrono::steady_clock::now())
  {
  }
  /// Print the time since the previous Lap (or the construction), labelled `phase`.
  void Lap(const std::string& phase) { this->Lap(phase.c_str()); }
  void Lap(const char* phase)
  {
    if (!this->On)
      return;
    const auto now = std::chrono::steady_clock::now();
    std::fprintf(stderr, "%s: %s %.3f s\n", this->What, phase,
      std::chrono::duration<double>(now - this->Last).count());
    this->Last = now;
  }

private:
  const char* What;
  bool On;
  std::chrono::steady_clock::time_point Last;
};
} // namespace mm

#endif
