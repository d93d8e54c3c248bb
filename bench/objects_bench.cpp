// Benchmark "10^6 objects" (issue 16, item 5): N bouncing balls of three fields (x, x', x'')
// created by a for loop at time 0, Traditional, h = 0.001. For N = 10^4, 10^5, 10^6 it prints
// the resident memory per object, the CPU time per object of creating them (the discrete
// phase at time 0) and of a continuous step, each size in a fresh child process so that one
// size's memory does not blur the next one's. Then objects created by doubling at one instant:
// a binary tree (every object creates two children) and a population where every object
// creates one more each discrete step. Targets: <= 120 bytes and <= 0.2 us per object to
// create, a step costing per object at 10^6 what it costs at 10^4.
//
// `objects_bench` runs everything; `objects_bench N` one size; `objects_bench tree D` and
// `objects_bench doubling D` one doubling case of 2^D objects.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench/bench_support.h"

using namespace acumen;

static const char* kBalls = R"(
class Ball(x)
  private x' := 0; x'' := 0 end
  x'' = -9.81;
  if x < 0 && x' < 0  x' := -0.9*x'  end
end
class Main(simulator)
  private made := false end
  simulator.timeStep := 0.001;
  simulator.endTime := 1000;
  if not(made)
    for i = 0:%d  create Ball(1 + i/%d)  end;
    made := true
  end
end
)";

// Every node creates two children once: 2^D - 1 objects below Main after D discrete steps.
static const char* kTree = R"(
class Node(depth)
  private made := false end
  if not(made) && depth < %d  create Node(depth + 1); create Node(depth + 1); made := true  end
end
class Main(simulator)
  private root := create Node(1) end
  simulator.endTime := 0.01
end
)";

// Every cell creates one more cell in each discrete step at time 0 until there are 2^D.
static const char* kDoubling = R"(
class Cell(generation)
  if generation < %d  create Cell(generation + 1); generation := generation + 1  end
end
class Main(simulator)
  private first := create Cell(0) end
  simulator.endTime := 0.01
end
)";

static long residentBytes() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * sysconf(_SC_PAGESIZE);
}

static std::optional<CompiledModel> compileText(const std::string& text, const char* name) {
  SourceFile file(name, text);
  return bench::compileModel(file);
}

static std::unique_ptr<sim::Simulation> makeSimulation(const CompiledModel& model) {
  sim::SimulationOptions options;
  options.engine = app::engineOptionsFromEnvironment();
  return std::make_unique<sim::Simulation>(model, sim::registry().defaultSemantics(), options);
}

// One size: prints "N  bytes/object  create us/object  step us/object".
static int balls(int n) {
  char text[2048];
  std::snprintf(text, sizeof text, kBalls, n - 1, n);
  auto model = compileText(text, "objects.acm");
  if (!model) return 1;
  const long rss0 = residentBytes();
  auto simulation = makeSimulation(*model);
  if (simulation->init() != sim::RunStatus::Running) return 1;
  const Store& store = simulation->state().store();
  double c0 = bench::cpuSeconds();
  while (store.liveCount < static_cast<uint32_t>(n) + 2)
    if (simulation->stepToNextRow() != sim::RunStatus::Running) return 1;
  const double create = bench::cpuSeconds() - c0;
  const long rss1 = residentBytes();
  // Warm up (the discrete fixed point, the kernels' first runs), then time whole steps.
  const uint64_t warm = simulation->stepCount() + 20;
  while (simulation->stepCount() < warm)
    if (simulation->stepToNextRow() != sim::RunStatus::Running) return 1;
  const uint64_t steps = std::max<uint64_t>(20, static_cast<uint64_t>(2e7 / n));
  const uint64_t s0 = simulation->stepCount();
  double c1 = bench::cpuSeconds();
  while (simulation->stepCount() < s0 + steps)
    if (simulation->stepToNextRow() != sim::RunStatus::Running) return 1;
  const double step =
      (bench::cpuSeconds() - c1) / static_cast<double>(simulation->stepCount() - s0);
  const long rss2 = residentBytes();
  // The hand-written step over plain arrays (as in many_balls_bench), for the same sizes: the
  // growth of a step's cost per object from 10^4 to 10^6 that memory alone explains.
  std::vector<double> x(n), xd(n, 0.0), xdd(n, 0.0);
  for (int i = 0; i < n; ++i) x[i] = 1.0 + static_cast<double>(i) / n;
  const double h = 0.001;
  double c2 = bench::cpuSeconds();
  for (uint64_t k = 0; k < steps; ++k) {
    for (int i = 0; i < n; ++i)
      if (x[i] < 0 && xd[i] < 0) xd[i] = -0.9 * xd[i];
    for (int i = 0; i < n; ++i) {
      xdd[i] = -9.81;
      xd[i] = xd[i] + xdd[i] * h;
      x[i] = x[i] + xd[i] * h;
    }
  }
  const double hand = (bench::cpuSeconds() - c2) / static_cast<double>(steps);
  volatile double sink = x[static_cast<size_t>(n) / 2];
  (void)sink;
  std::printf("  %8d  %10.1f  %10.1f  %12.3f  %12.4f  %12.4f\n", n,
              static_cast<double>(rss1 - rss0) / n, static_cast<double>(rss2 - rss0) / n,
              1e6 * create / n, 1e6 * step / n, 1e6 * hand / n);
  return 0;
}

static int doubling(bool tree, int d) {
  char text[2048];
  std::snprintf(text, sizeof text, tree ? kTree : kDoubling, d);
  auto model = compileText(text, "doubling.acm");
  if (!model) return 1;
  const long rss0 = residentBytes();
  auto simulation = makeSimulation(*model);
  double c0 = bench::cpuSeconds();
  sim::RunStatus status = simulation->run();
  const double cpu = bench::cpuSeconds() - c0;
  const long rss1 = residentBytes();
  if (status != sim::RunStatus::Finished) {
    std::fprintf(stderr, "engine run failed: %s\n",
                 simulation->error() ? simulation->error()->message.c_str() : "?");
    return 1;
  }
  const uint32_t live = simulation->state().store().liveCount;
  std::printf("  %-9s 2^%d: %u objects, %.3f s CPU, %.2f us/object, %.1f MB resident\n",
              tree ? "tree" : "doubling", d, live, cpu, 1e6 * cpu / live, (rss1 - rss0) / 1e6);
  return 0;
}

// Runs `f` in a child process (a fresh heap for each measurement).
template <class F>
static int isolated(F&& f) {
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    int rc = f();
    std::fflush(stdout);
    _exit(rc);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

int main(int argc, char** argv) {
  const char* header =
      "  objects   B/object    B/object   create us/obj  step us/obj  hand-written\n"
      "            (created)  (stepped)                             step us/obj\n";
  if (argc == 2) {
    std::printf("%s", header);
    return balls(std::atoi(argv[1]));
  }
  if (argc == 3) return doubling(std::strcmp(argv[1], "tree") == 0, std::atoi(argv[2]));
  std::printf("bouncing balls (3 fields), traditional, targets <= 120 B and <= 0.2 us/object:\n%s",
              header);
  int rc = 0;
  for (int n : {10000, 100000, 1000000}) rc |= isolated([n] { return balls(n); });
  std::printf("objects created by doubling at one instant:\n");
  rc |= isolated([] { return doubling(true, 17); });
  rc |= isolated([] { return doubling(false, 17); });
  return rc;
}
