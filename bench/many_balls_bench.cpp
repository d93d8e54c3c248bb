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

// The same model by hand, following spec 8: discrete phases to a fixed point (the reset uses
// the values at the start of the step), then one continuous step per object in pre-order:
// x'' := -9.81; x' := x' + x''*h; x := x + x'*h; and time := time + h.
static Hand handLoop() {
  Hand s;
  s.x.resize(kBalls);
  s.xd.assign(kBalls, 0.0);
  s.xdd.assign(kBalls, 0.0);
  for (int i = 0; i < kBalls; ++i) s.x[i] = 1.0 + static_cast<double>(i) / 10000.0;
  const double h = 0.001, end = kEnd;
  std::vector<int> hits;
  hits.reserve(kBalls);
  while (!(s.time > end)) {
    for (;;) {  // discrete phase
      hits.clear();
      for (int i = 0; i < kBalls; ++i)
        if (s.x[i] < 0 && s.xd[i] < 0) hits.push_back(i);
      if (hits.empty()) break;
      for (int i : hits) s.xd[i] = -0.9 * s.xd[i];
    }
    for (int i = 0; i < kBalls; ++i) {  // continuous step
      s.xdd[i] = -9.81;
      double p = s.xdd[i] * h;
      s.xd[i] = s.xd[i] + p;
      double q = s.xd[i] * h;
      s.x[i] = s.x[i] + q;
    }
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
