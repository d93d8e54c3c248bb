// The engine switches of the environment, read here in app/ only (core/ takes them as run
// options, sim::SimulationOptions::engine): ACUMEN_NO_KERNELS=1 (the reference interpreter),
// ACUMEN_NO_JIT=1 (kernels, no native code), ACUMEN_JIT_THRESHOLD=N, ACUMEN_KERNEL_DUMP=1,
// ACUMEN_JIT_DUMP=1, and ACUMEN_KERNEL_STATS=1 (print the kernel report after a run). The
// command line's flags (acumen-cli run --engine, --stats) are applied after these.
#pragma once

#include <cstdlib>

#include "core/eval/vm.h"

namespace acumen::app {

// Set at all, whatever its value (as these variables always worked).
inline bool environmentFlag(const char* name) {
  return std::getenv(name) != nullptr;
}

inline EngineOptions engineOptionsFromEnvironment() {
  EngineOptions o;
  if (environmentFlag("ACUMEN_NO_KERNELS"))
    o.engine = EngineOptions::Engine::Reference;
  else if (environmentFlag("ACUMEN_NO_JIT"))
    o.engine = EngineOptions::Engine::Kernels;
  if (const char* t = std::getenv("ACUMEN_JIT_THRESHOLD"); t && *t)
    o.jitThreshold = std::strtoull(t, nullptr, 10);
  o.kernelDump = environmentFlag("ACUMEN_KERNEL_DUMP");
  o.jitDump = environmentFlag("ACUMEN_JIT_DUMP");
  return o;
}

// ACUMEN_KERNEL_STATS=1: print the kernel report after a run (as acumen-cli run --stats).
inline bool kernelStatsFromEnvironment() {
  return environmentFlag("ACUMEN_KERNEL_STATS");
}

}  // namespace acumen::app
