// Benchmark "double pendulum under dopri45" (issue 16, item 5): the engine on an Acumen model
// against the same integrator (core/sim's dopri45, rtol 1e-8, atol 1e-10) on a C++ right-hand
// side, 20 s, in the same process. Prints the CPU-time ratio, the right-hand-side evaluations
// of both sides (the engine's: the derivative traversals of the pendulum, from the kernel
// report) and how far the final states are apart.
//
//   explicit: the equations of bench/dopri45_double_pendulum.cpp written in Acumen with the
//             same operations in the same order, so the final states are bit-identical.
//   paper:    the paper's form (examples/double_pendulum.acm), whose two accelerations read
//             each other; the engine repeats the traversal (at most 6 sweeps per evaluation,
//             core/sim/README.md), the C++ side solves the 2x2 system. The states differ:
//             the sweeps do not solve the system exactly (reported, not checked).
//
// `double_pendulum_bench [explicit|paper]` runs one (default both).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <regex>
#include <string>

#include "bench/bench_support.h"
#include "core/sim/ode_driver.h"
#include "core/sim/ode_integrator.h"

using namespace acumen;

namespace {

const char* kExplicit = R"(
class Pendulum(m1, m2, l1, l2)
  private
    t1 := 1.0; t2 := 0.5; t1' := 0.0; t2' := 0.0; t1'' := 0.0; t2'' := 0.0;
    g := 9.81; d := 0.0; den := 0.0
  end
  d = t1 - t2;
  den = 2*m1 + m2 - m2*cos(2*t1 - 2*t2);
  t1'' = (-g*(2*m1 + m2)*sin(t1) - m2*g*sin(t1 - 2*t2)
          - 2*sin(d)*m2*(t2'*t2'*l2 + t1'*t1'*l1*cos(d))) / (l1*den);
  t2'' = (2*sin(d)*(t1'*t1'*l1*(m1 + m2) + g*(m1 + m2)*cos(t1)
          + t2'*t2'*l2*m2*cos(d))) / (l2*den)
end
class Main(simulator)
  private p := create Pendulum(1, 1, 1, 1) end
  simulator.timeStep := 20;
  simulator.endTime := 20;
  simulator.relTol := 0.00000001;
  simulator.absTol := 0.0000000001
end
)";

// The paper's form: t1 = t_1 and so on, angles from the horizontal; released at rest from the
// same angles as the explicit model.
const char* kPaper = R"(
class Pendulum(m1, m2, l1, l2)
  private
    t1 := 1.0; t2 := 0.5; t1' := 0.0; t2' := 0.0; t1'' := 0.0; t2'' := 0.0; g := 9.81
  end
  t1'' = (m2*l2*(t2''*cos(t1-t2) + t2'^2*sin(t1-t2)) + (m1+m2)*g*cos(t1))*(-1)/((m1+m2)*l1);
  t2'' = (m2*l1*(t1''*cos(t1-t2) - t1'^2*sin(t1-t2)) + m2*g*cos(t2))*(-1)/(m2*l2)
end
class Main(simulator)
  private p := create Pendulum(1, 1, 1, 1) end
  simulator.timeStep := 20;
  simulator.endTime := 20;
  simulator.relTol := 0.00000001;
  simulator.absTol := 0.0000000001
end
)";

using sim::OdeSystem;

// bench/dopri45_double_pendulum.cpp's right-hand side (y = t1, t2, t1', t2').
class Explicit final : public OdeSystem {
 public:
  std::size_t size() const override { return 4; }
  bool derivative(double, const double* y, double* f) override {
    const double g = 9.81, m1 = 1, m2 = 1, l1 = 1, l2 = 1;
    const double t1 = y[0], t2 = y[1], w1 = y[2], w2 = y[3];
    const double d = t1 - t2;
    const double den = 2 * m1 + m2 - m2 * std::cos(2 * t1 - 2 * t2);
    f[0] = w1;
    f[1] = w2;
    f[2] = (-g * (2 * m1 + m2) * std::sin(t1) - m2 * g * std::sin(t1 - 2 * t2) -
            2 * std::sin(d) * m2 * (w2 * w2 * l2 + w1 * w1 * l1 * std::cos(d))) /
           (l1 * den);
    f[3] = (2 * std::sin(d) *
            (w1 * w1 * l1 * (m1 + m2) + g * (m1 + m2) * std::cos(t1) +
             w2 * w2 * l2 * m2 * std::cos(d))) /
           (l2 * den);
    return true;
  }
};

// The paper's equations, a = t1'', b = t2'': a = p + q b, b = r + s a, solved exactly.
class Paper final : public OdeSystem {
 public:
  std::size_t size() const override { return 4; }
  bool derivative(double, const double* y, double* f) override {
    const double g = 9.81, m1 = 1, m2 = 1, l1 = 1, l2 = 1;
    const double t1 = y[0], t2 = y[1], w1 = y[2], w2 = y[3];
    const double c = std::cos(t1 - t2), s = std::sin(t1 - t2);
    const double k1 = -1 / ((m1 + m2) * l1), k2 = -1 / (m2 * l2);
    const double p = (m2 * l2 * w2 * w2 * s + (m1 + m2) * g * std::cos(t1)) * k1;
    const double q = m2 * l2 * c * k1;
    const double r = (-m2 * l1 * w1 * w1 * s + m2 * g * std::cos(t2)) * k2;
    const double sa = m2 * l1 * c * k2;
    const double a = (p + q * r) / (1 - q * sa);
    f[0] = w1;
    f[1] = w2;
    f[2] = a;
    f[3] = r + sa * a;
    return true;
  }
};

struct Hand {
  double y[4] = {0, 0, 0, 0};
  long rhs = 0, steps = 0;
};

template <class System>
Hand handRun() {
  sim::OdeOptions o;
  o.relTol = 1e-8;
  o.absTol = 1e-10;
  const double y0[4] = {1.0, 0.5, 0.0, 0.0};
  System sys;
  auto integrator = sim::makeOdeIntegrator("dopri45", o);
  sim::OdeDriver driver(*integrator);
  Hand h;
  if (!driver.start(sys, 0.0, y0) ||
      driver.advance(20.0, 0, false, false) != sim::Advance::Reached) {
    std::fprintf(stderr, "hand-written run failed: %s\n", driver.error().c_str());
    std::exit(1);
  }
  std::memcpy(h.y, driver.y(), sizeof h.y);
  h.rhs = driver.stats().rhsEvals;
  h.steps = driver.stats().steps;
  return h;
}

// "Pendulum derivatives: N lanes, F run by the interpreter": N (each lane one evaluation).
long engineEvaluations(const std::string& report, long& failed) {
  std::smatch m;
  static const std::regex re(R"(Pendulum derivatives: (\d+) lanes, (\d+) run by the interpreter)");
  static const std::regex off(R"(Pendulum derivatives: not compiled, (\d+) run)");
  if (std::regex_search(report, m, re)) {
    failed = std::stol(m[2]);
    return std::stol(m[1]);
  }
  if (std::regex_search(report, m, off)) {
    failed = std::stol(m[1]);
    return failed;
  }
  failed = -1;
  return -1;
}

template <class System>
bool runCase(const char* name, const char* text, bool mustMatch) {
  SourceFile file(std::string("double_pendulum_") + name + ".acm", text);
  auto model = bench::compileModel(file);
  if (!model) return false;
  Hand hand;
  bench::Times times;
  auto run = bench::runSideBySide([&] { hand = handRun<System>(); }, *model, times, "dopri45");
  if (!run) return false;
  const Store& store = run->state().store();
  const uint32_t p = 2;  // #0.1
  const ClassInfo& c = model->classes[static_cast<size_t>(store.objects[p].cls)];
  const char* names[4] = {"t1", "t2", "t1'", "t2'"};
  double worst = 0;
  bool same = true;
  for (int i = 0; i < 4; ++i)
    for (size_t k = 0; k < c.fields.size(); ++k)
      if (c.fields[k].str() == names[i]) {
        const double e = store.slot(p, static_cast<int32_t>(k)).asDouble();
        same = same && bench::same(e, hand.y[i]);
        worst = std::max(worst, std::fabs(e - hand.y[i]) / std::max(1e-300, std::fabs(hand.y[i])));
      }
  long failed = 0;
  const long evals = engineEvaluations(run->state().machine.kernelReport(), failed);
  std::printf("double pendulum (%s), dopri45 rtol 1e-8 atol 1e-10, 20 s: %ld steps\n", name,
              hand.steps);
  bench::printTimes(times, "dopri45");
  std::printf(
      "  right-hand-side evaluations: hand-written %ld, engine %ld traversals (%ld of them "
      "by the interpreter)\n",
      hand.rhs, evals, failed);
  std::printf("  final states: %s (largest relative difference %.3g)\n",
              same ? "bit-identical" : "differ", worst);
  return !mustMatch || same;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "both";
  if (which != "both" && which != "explicit" && which != "paper") {
    std::fprintf(stderr, "usage: double_pendulum_bench [explicit|paper]\n");
    return 2;
  }
  bool ok = true;
  if (which != "paper") ok = runCase<Explicit>("explicit", kExplicit, true) && ok;
  if (which != "explicit") ok = runCase<Paper>("paper", kPaper, false) && ok;
  return ok ? 0 : 1;
}
