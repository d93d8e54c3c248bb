// Benchmark "many balls": 10 000 Ball objects created at time 0 by a for loop, x'' = -9.81,
// bounce x' := -0.9*x' when x < 0 && x' < 0, Traditional semantics, h = 0.001, 10 s.
// Prints the engine's time as a ratio against a hand-written C++ loop of the same model (same
// scheme, same order of operations), run in the same process, and checks that both final
// states are bit-identical.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include "bench/bench_support.h"

using namespace acumen;

// %d: the last ball's index, %g: the end time (command-line overridable for profiling runs).
static const char* kModel = R"(
class Ball(x)
  private x' := 0; x'' := 0 end
  x'' = -9.81;
  if x < 0 && x' < 0  x' := -0.9*x'  end
end
class Main(simulator)
  private made := false end
  simulator.timeStep := 0.001;
  simulator.endTime := %g;
  if not(made)
    for i = 0:%d  create Ball(1 + i/10000)  end;
    made := true
  end
end
)";

// Defaults: 10 000 balls, 10 s; `many_balls_bench BALLS END` for shorter (profiling) runs.
static int kBalls = 10000;
static double kEnd = 10.0;

struct Hand {
  std::vector<double> x, xd, xdd;
  double time = 0;
};

// The same model by hand, as a C++ programmer writing it for speed would: plain arrays, one
// pass of resets (a reset makes x' positive, so a second discrete pass can find nothing: the
// fixed point is reached after one), then one update loop, both branch-free so that GCC
// vectorises them (-O3, no trapping math (which only concerns exception flags: the results are
// the same) and an AVX2 clone for these two functions, as the engine's batch code
// has). Spec 8's order of operations per ball: x'' := -9.81; x' := x' + x''*h; x := x + x'*h;
// then time := time + h.
#define ACUMEN_HAND_LOOP \
  __attribute__((optimize("O3", "no-trapping-math"), target_clones("avx2", "default")))
ACUMEN_HAND_LOOP static void resets(int n, const double* __restrict x, double* __restrict xd) {
  for (int i = 0; i < n; ++i) {
    const double v = xd[i], bounced = -0.9 * v;  // (unconditional, so the loop is if-converted)
    xd[i] = (x[i] < 0) & (v < 0) ? bounced : v;
  }
}
ACUMEN_HAND_LOOP static void update(int n, double h, double* __restrict x, double* __restrict xd,
                                    double* __restrict xdd) {
  for (int i = 0; i < n; ++i) {
    xdd[i] = -9.81;
    xd[i] = xd[i] + -9.81 * h;
    x[i] = x[i] + xd[i] * h;
  }
}

static Hand handLoop() {
  Hand s;
  s.x.resize(kBalls);
  s.xd.assign(kBalls, 0.0);
  s.xdd.assign(kBalls, 0.0);
  for (int i = 0; i < kBalls; ++i) s.x[i] = 1.0 + static_cast<double>(i) / 10000.0;
  const double h = 0.001, end = kEnd;
  while (!(s.time > end)) {
    resets(kBalls, s.x.data(), s.xd.data());
    update(kBalls, h, s.x.data(), s.xd.data(), s.xdd.data());
    s.time = s.time + h;
  }
  return s;
}

int main(int argc, char** argv) {
  if (argc > 1) kBalls = std::atoi(argv[1]);
  if (argc > 2) kEnd = std::atof(argv[2]);
  if (kBalls < 1 || !(kEnd > 0)) {
    std::fprintf(stderr, "usage: many_balls_bench [BALLS [END_TIME]]\n");
    return 2;
  }
  char text[1024];
  std::snprintf(text, sizeof text, kModel, kEnd, kBalls - 1);
  SourceFile file("many_balls.acm", text);
  auto model = bench::compileModel(file);
  if (!model) return 1;
  Hand hand;
  bench::Times times;
  auto run = bench::runSideBySide([&] { hand = handLoop(); }, *model, times);
  if (!run) return 1;
  const sim::Simulation& simulation = *run;
  // Compare final states bit for bit.
  const Store& store = simulation.state().store();
  const ClassInfo& ball = model->classes[static_cast<size_t>(model->classIndex("Ball"))];
  int sx = -1, sxd = -1, sxdd = -1;
  for (size_t k = 0; k < ball.fields.size(); ++k) {
    std::string n = ball.fields[k].str();
    if (n == "x") sx = static_cast<int>(k);
    if (n == "x'") sxd = static_cast<int>(k);
    if (n == "x''") sxdd = static_cast<int>(k);
  }
  int mismatches = 0, found = 0;
  for (uint32_t o = 0; o < store.objects.size(); ++o) {
    if (store.objects[o].cls != model->classIndex("Ball")) continue;
    int i = store.objects[o].ordinal - 1;  // #0.(i+1)
    ++found;
    if (!bench::same(store.slot(o, sx).asDouble(), hand.x[i]) ||
        !bench::same(store.slot(o, sxd).asDouble(), hand.xd[i]) ||
        !bench::same(store.slot(o, sxdd).asDouble(), hand.xdd[i]))
      ++mismatches;
  }
  bool timeSame = bench::same(simulation.time(), hand.time);
  std::printf("many balls: %d balls, h = 0.001, %g s, final time %s\n", found, kEnd,
              formatDouble(simulation.time()).c_str());
  bench::printTimes(times);
  std::printf("  final states bit-identical: %s\n",
              mismatches == 0 && timeSame && found == kBalls ? "yes" : "NO");
  return mismatches == 0 && timeSame && found == kBalls ? 0 : 1;
}
