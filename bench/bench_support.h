// What every engine benchmark shares: compile the model, time a hand-written loop and the
// engine side by side in this process, print the times and the ratio.
#pragma once

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/engine_environment.h"
#include "core/sim/pipeline.h"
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

// Best (smallest) times over the rounds, and each round's CPU-time ratio.
struct Times {
  double handWall = 0, handCpu = 0, engineWall = 0, engineCpu = 0;
  std::vector<double> ratios;
};

// Rounds of the hand loop and the engine (the default semantics, Traditional), alternating
// (ACUMEN_BENCH_ROUNDS, default 3): on a shared machine the best of a few runs of each is the
// steadiest figure. Each round builds a fresh simulation (not timed). Returns the last round's
// simulation, for the comparison of final states; nullptr (with a message) when the engine
// fails.
template <class HandLoop>
std::unique_ptr<sim::Simulation> runSideBySide(HandLoop&& hand, const CompiledModel& model,
                                               Times& times, const char* semantics = nullptr) {
  using Clock = std::chrono::steady_clock;
  const char* env = std::getenv("ACUMEN_BENCH_ROUNDS");
  const int rounds = env && std::atoi(env) > 0 ? std::atoi(env) : 3;
  std::unique_ptr<sim::Simulation> simulation;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = Clock::now();
    double c0 = cpuSeconds();
    hand();
    auto t1 = Clock::now();
    double c1 = cpuSeconds();
    sim::SimulationOptions options;
    options.engine = app::engineOptionsFromEnvironment();  // ACUMEN_NO_KERNELS and the others
    const std::string id = semantics ? semantics : sim::registry().defaultSemantics().info().id;
    const sim::Semantics* sem = sim::registry().find(id);
    if (!sem) {
      std::fprintf(stderr, "no semantics %s\n", id.c_str());
      return nullptr;
    }
    simulation = std::make_unique<sim::Simulation>(model, *sem, options);
    auto t2 = Clock::now();
    double c2 = cpuSeconds();
    sim::RunStatus status = simulation->run();
    auto t3 = Clock::now();
    double c3 = cpuSeconds();
    const double hw = std::chrono::duration<double>(t1 - t0).count(), hc = c1 - c0;
    const double ew = std::chrono::duration<double>(t3 - t2).count(), ec = c3 - c2;
    if (r == 0 || hc < times.handCpu) times.handCpu = hc;
    if (r == 0 || hw < times.handWall) times.handWall = hw;
    if (r == 0 || ec < times.engineCpu) times.engineCpu = ec;
    if (r == 0 || ew < times.engineWall) times.engineWall = ew;
    times.ratios.push_back(ec / hc);
    if (std::getenv("ACUMEN_KERNEL_STATS") && r + 1 == rounds)
      std::fprintf(stderr, "%s", simulation->state().machine.kernelReport().c_str());
    if (status != sim::RunStatus::Finished) {
      std::fprintf(stderr, "engine run failed: %s\n",
                   simulation->error() ? simulation->error()->message.c_str() : "?");
      return nullptr;
    }
  }
  return simulation;
}

inline void printTimes(const Times& t, const char* semantics = "traditional") {
  std::printf("  hand-written loop: %.3f s wall, %.3f s CPU (best of %zu)\n", t.handWall, t.handCpu,
              t.ratios.size());
  std::printf("  engine (%s): %.3f s wall, %.3f s CPU (best of %zu)\n", semantics, t.engineWall,
              t.engineCpu, t.ratios.size());
  std::string rounds;
  for (double r : t.ratios) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.2f", rounds.empty() ? "" : ", ", r);
    rounds += buf;
  }
  // CPU time is the figure to compare (the machine may be shared); issue 3's target is <= 5.
  std::printf("  ratio engine / hand-written: %.2f (CPU time), %.2f (wall time); rounds: %s\n",
              t.engineCpu / t.handCpu, t.engineWall / t.handWall, rounds.c_str());
}

}  // namespace acumen::bench
