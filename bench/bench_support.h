// What every engine benchmark shares: compile the model, time a hand-written loop and the
// engine side by side in this process, print the times and the ratio.
#pragma once

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <optional>

#include "core/sim/model.h"
#include "core/sim/simulation.h"

namespace acumen::bench {

// CPU time of this thread: the machine may be shared, so wall time alone is noisy.
inline double cpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Bit-for-bit equality of two doubles.
inline bool same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

inline std::optional<CompiledModel> compileModel(const SourceFile& file) {
  Diagnostics diags;
  auto model = compile(file, diags);
  if (!model) std::fprintf(stderr, "%s", renderDiagnostics(file, diags.all()).c_str());
  return model;
}

struct Times {
  double handWall = 0, handCpu = 0, engineWall = 0, engineCpu = 0;
};

// Runs `hand()` and then the engine to its end; false (with a message) when the engine fails.
template <class HandLoop>
bool runSideBySide(HandLoop&& hand, sim::Simulation& simulation, Times& times) {
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  double c0 = cpuSeconds();
  hand();
  auto t1 = Clock::now();
  double c1 = cpuSeconds();
  sim::RunStatus status = simulation.run();
  auto t2 = Clock::now();
  double c2 = cpuSeconds();
  times.handWall = std::chrono::duration<double>(t1 - t0).count();
  times.engineWall = std::chrono::duration<double>(t2 - t1).count();
  times.handCpu = c1 - c0;
  times.engineCpu = c2 - c1;
  if (std::getenv("ACUMEN_KERNEL_STATS"))
    std::fprintf(stderr, "%s", simulation.state().machine.kernelReport().c_str());
  if (status != sim::RunStatus::Finished) {
    std::fprintf(stderr, "engine run failed: %s\n",
                 simulation.error() ? simulation.error()->message.c_str() : "?");
    return false;
  }
  return true;
}

inline void printTimes(const Times& t) {
  std::printf("  hand-written loop: %.3f s wall, %.3f s CPU\n", t.handWall, t.handCpu);
  std::printf("  engine (traditional): %.3f s wall, %.3f s CPU\n", t.engineWall, t.engineCpu);
  // CPU time is the figure to compare (the machine may be shared); issue 3's target is <= 5.
  std::printf("  ratio engine / hand-written: %.2f (CPU time), %.2f (wall time)\n",
              t.engineCpu / t.handCpu, t.engineWall / t.handWall);
}

}  // namespace acumen::bench
