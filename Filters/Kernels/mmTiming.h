// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file mmTiming.h
 * @brief The one stopwatch: phase times returned, and printed to stderr for benchmarks when an
 * environment variable is set (MM_CURE_TIMING, MM_PARTITION_TIMING, MM_FLOW_TIMING). Private to
 * the build tree (not installed).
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
  /// `what` prefixes every line; lines are printed when the variable `env` is set (never when
  /// `env` is null: a plain stopwatch).
  PhaseTimer(const char* what, const char* env)
    : What(what)
    , On(env && std::getenv(env) != nullptr)
    , Last(std::chrono::steady_clock::now())
  {
  }
  /// The seconds since the previous Lap (or the construction), printed labelled `phase` when on.
  double Lap(const std::string& phase) { return this->Lap(phase.c_str()); }
  double Lap(const char* phase)
  {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - this->Last).count();
    this->Last = now;
    if (this->On)
      std::fprintf(stderr, "%s: %s %.3f s\n", this->What, phase, seconds);
    return seconds;
  }

private:
  const char* What;
  bool On;
  std::chrono::steady_clock::time_point Last;
};
} // namespace mm

#endif
