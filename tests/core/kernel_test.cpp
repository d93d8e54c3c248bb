// Kernels (core/eval/kernel.h): a differential harness that runs every model twice, with
// kernels (the default) and with Machine::useKernels = false, under the traditional semantics
// and under rk4 and dopri45 (derivative traversals without integration), and compares the
// whole trace (every row, every field, doubles by bit pattern), the final store and the error
// (message, range, time, object, field); a third run with native code for every kernel
// (kernel_jit.h: every object alone, compiled at once) must agree as well. Plus: kernels are really
// used (kernelReport), and the discrete fixed point across lanes where some lanes assign and others
// do not.
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <sstream>

#include "tests/core/kernel_compare.h"
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

const char* const kSemantics[] = {"traditional", "rk4", "dopri45"};

std::unique_ptr<Run> runWith(const std::string& text, const std::string& semantics, bool kernels,
                             sim::SimulationOptions opts = {}, bool native = false) {
  auto r = start(text, semantics, opts);
  if (!r->sim) return r;
  r->sim->state().machine.useKernels = kernels;
  if (native) {
    r->sim->state().machine.jitThreshold = 0;
    r->sim->state().machine.useBatches = false;
  }
  r->status = r->sim->run();
  return r;
}

struct Pair {
  std::unique_ptr<Run> kernels, tree, native;
};

// Runs `text` with and without kernels under `semantics`, expects identical outcomes.
Pair expectSame(const std::string& text, const std::string& semantics,
                sim::SimulationOptions opts = {}) {
  Pair p;
  p.kernels = runWith(text, semantics, true, opts);
  p.tree = runWith(text, semantics, false, opts);
  if (!p.kernels->sim || !p.tree->sim) {
    ADD_FAILURE() << "did not compile";
    return p;
  }
  std::string diff = firstDifference(*p.kernels, *p.tree);
  EXPECT_EQ(diff, "") << "semantics " << semantics << "\n"
                      << "kernels:\n"
                      << p.kernels->sim->state().machine.kernelReport() << "model:\n"
                      << text;
  p.native = runWith(text, semantics, true, opts, true);
  diff = firstDifference(*p.native, *p.tree);
  EXPECT_EQ(diff, "") << "semantics " << semantics << ", native code\n"
                      << "kernels:\n"
                      << p.native->sim->state().machine.kernelReport() << "model:\n"
                      << text;
  return p;
}

// Under all three semantics; every run must finish normally and produce rows.
void expectSameEverywhere(const std::string& text, size_t minRows = 10) {
  for (const char* s : kSemantics) {
    Pair p = expectSame(text, s);
    if (!p.kernels->sim) return;
    EXPECT_EQ(p.kernels->status, sim::RunStatus::Finished)
        << s << ": " << p.kernels->errorText() << "\n"
        << text;
    EXPECT_GE(p.kernels->trace.rowCount(), minRows) << s;
    if (std::getenv("KT_REPORT"))
      std::fprintf(stderr, "%s:\n%s", s, p.kernels->sim->state().machine.kernelReport().c_str());
  }
}

struct Lanes {
  bool found = false, compiled = false;
  uint64_t run = 0, failed = 0;
};

// "Ball discrete: 123 lanes, 4 run by the interpreter" / "Ball continuous: not compiled".
Lanes lanesOf(const std::string& report, const std::string& cls, const std::string& variant) {
  Lanes l;
  std::istringstream in(report);
  std::string line;
  const std::string head = cls + " " + variant + ": ";
  while (std::getline(in, line)) {
    if (line.rfind(head, 0) != 0) continue;
    l.found = true;
    std::smatch m;
    static const std::regex re(R"((\d+) lanes, (\d+) run by the interpreter)");
    if (std::regex_search(line, m, re)) {
      l.compiled = true;
      l.run = std::stoull(m[1]);
      l.failed = std::stoull(m[2]);
    }
  }
  return l;
}

std::string mainWith(const std::string& priv, const std::string& body, double endTime = 2,
                     double timeStep = 0.01) {
  return "class Main(simulator)\n  private done := false" + (priv.empty() ? "" : "; " + priv) +
         " end\n  simulator.endTime := " + formatDouble(endTime) +
         ";\n  simulator.timeStep := " + formatDouble(timeStep) + ";\n" + body + "\nend\n";
}

const std::string kBall =
    "class Ball(x)\n"
    "  private x' := 0; x'' := 0 end\n"
    "  x'' = -9.81;\n"
    "  if x < 0 && x' < 0  x' := -0.9*x'  end\n"
    "end\n";

std::string ballsModel(int n, double endTime = 2) {
  return mainWith("",
                  "  if not(done)  for i = 1:" + std::to_string(n) +
                      "  create Ball(0.5 + i*0.037)  end;  done := true  end",
                  endTime) +
         kBall;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// 1. The differential harness over many kinds of bodies.

TEST(KernelDifferential, ManyBouncingBalls) {
  expectSameEverywhere(ballsModel(40));
}

TEST(KernelDifferential, IfElseContinuousSameField) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 1:12  create A(i*0.11)  end;  done := true  end") +
      "class A(x)\n"
      "  private x' := 0; y := 0; k := 1.5 end\n"
      "  if x < 1  x' = k; y = x*2  else  x' = 0.5*k; y = -x  end;\n"
      "  if x > 1.2  k := k*0.5;  x := 0.0  end\n"
      "end\n");
}

TEST(KernelDifferential, IfElseWritingIntAndDouble) {
  // One branch writes an integer constant, the other a double: the field's kind follows.
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 1:8  create A(i*0.1)  end;  done := true  end") +
      "class A(x)\n"
      "  private x' := 0.0; y := 0.0 end\n"
      "  if x < 0.9  x' = 1; y = 2  else  x' = 0.25; y = 0.5  end;\n"
      "  if x > 1.5  x := 0  end\n"
      "end\n");
}

TEST(KernelDifferential, NestedIfs) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 0:9  create N(i*0.1)  end;  done := true  end") +
      "class N(x)\n"
      "  private x' := 0.0; y := 0.0; z := 0.0 end\n"
      "  if x < 0.5\n"
      "    if x < 0.25  x' = 1.0; y = 1.5  else  x' = 0.75; y = 2.5; z = x  end\n"
      "  else\n"
      "    if x > 0.8  x' = 0.25; y = 3.5  else  x' = 0.5; y = -1.0  end;\n"
      "    z = -x\n"
      "  end;\n"
      "  if x > 1.3  x := 0.0  end\n"
      "end\n");
}

TEST(KernelDifferential, StringModeSwitch) {
  expectSameEverywhere(
      mainWith("",
               "  if not(done)  for i = 1:16  create Ball(0.3 + i*0.05, \"Fly\")  end;  "
               "done := true  end") +
      "class Ball(x, mode)\n"
      "  private x' := 0; x'' := 0; bounces := 0.0 end\n"
      "  switch mode\n"
      "    case \"Fly\"\n"
      "      x'' = -9.81;\n"
      "      if x < 0 && x' < 0  mode := \"Bounce\"  end\n"
      "    case \"Bounce\"\n"
      "      x'' = -9.81;\n"
      "      x' := -0.8*x';\n"
      "      bounces := bounces + 1.0;\n"
      "      mode := \"Fly\"\n"
      "  end\n"
      "end\n");
}

TEST(KernelDifferential, NumericSwitch) {
  // An integer mode (the kernel guards against Int fields) and a double mode.
  expectSameEverywhere(
      mainWith(
          "", "  if not(done)  for i = 1:10  create S(i*0.03, 0.0, 0.5)  end;  done := true  end") +
      "class S(x, s, d)\n"
      "  private x' := 0.0; y := 0.0; z := 0.0 end\n"
      "  switch s\n"
      "    case 0.0  x' = 1.0; y = x;  if x > 0.3  s := 1.0  end\n"
      "    case 1.0  x' = -1.0; y = -x;  if x < 0.1  s := 2.0  end\n"
      "    case 2.0  x' = 0.5; y = x*x;  if x > 0.4  s := 0.0  end\n"
      "  end;\n"
      "  switch d\n"
      "    case 0.5  z = y + 1.0;  if x > 0.35  d := 1.5  end\n"
      "    case 1.5  z = y - 1.0;  if x < 0.15  d := 0.5  end\n"
      "  end\n"
      "end\n");
}

TEST(KernelDifferential, Vectors) {
  expectSameEverywhere(
      mainWith("",
               "  if not(done)  for i = 1:6  create Body([0.1*i, 0.0, 0.5 + 0.2*i])  end;  "
               "done := true  end") +
      "class Body(P)\n"
      "  private P' := [0, 0, 0]; P'' := [0, 0, 0]; g := 9.81; e := 0.0;\n"
      "    k := [1.0, 0.5, 0.25] end\n"
      "  P'' = -g*[0,0,1] + 0.1*k - 0.2*P';\n"
      "  e = dot(P', P')/2 + g*dot(P, [0,0,1]) + norm(P);\n"
      "  if dot(P, [0,0,1]) < 0 && dot(P', [0,0,1]) < 0\n"
      "    P' := [dot(P', [1,0,0]), dot(P', [0,1,0]), -0.7*dot(P', [0,0,1])]\n"
      "  end\n"
      "end\n");
}

TEST(KernelDifferential, VectorIntegration) {
  expectSameEverywhere(
      mainWith("",
               "  if not(done)  for i = 1:6  create Body([0.1*i, 0.0, 0.5 + 0.2*i])  end;  "
               "done := true  end") +
      "class Body(P)\n"
      "  private P' := [0.0, 0.0, 0.0]; P'' := [0.0, 0.0, 0.0]; g := 9.81; e := 0.0 end\n"
      "  P'' = -g*[0,0,1] + [0.1, 0.05, 0.0] - 0.2*P';\n"
      "  e = dot(P', P')/2 + g*dot(P, [0,0,1]);\n"
      "  if dot(P, [0,0,1]) < 0 && dot(P', [0,0,1]) < 0\n"
      "    P' := [dot(P', [1,0,0]), dot(P', [0,1,0]), -0.7*dot(P', [0,0,1])]\n"
      "  end\n"
      "end\n");
}

TEST(KernelDifferential, ParentWritesChildFields) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 1:4  create Ctl(0.2*i)  end;  done := true  end") +
      "class Quad(P)\n"
      "  private P' := [0.0, 0.0, 0.0]; P'' := [0.0, 0.0, 0.0]; w1 := 0.0; m := 0.5 end\n"
      "  P'' = [0, 0, w1^2*0.001/m - 9.81]\n"
      "end\n"
      "class Ctl(z0)\n"
      "  private quad := create Quad([0.0, 0.0, z0]); w := 0.0; z := 0.0; i := 0.0; "
      "i' := 0.0 end\n"
      "  z = dot(quad.P, [0,0,1]);\n"
      "  i' = 1.5 - z;\n"
      "  w = 70 + 10*(1.5 - z) + 2*i - 5*dot(quad.P', [0,0,1]);\n"
      "  quad.w1 = w;\n"
      "  if z > 1.4  quad.m := 0.6  end\n"
      "end\n");
}

TEST(KernelDifferential, MathFunctionsAndPowers) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 1:7  create F(i*0.13)  end;  done := true  end") +
      "class F(x)\n"
      "  private x' := 0.0; a := 0.0; b := 0.0; c := 0.0; d := 0.0; e := 0.0 end\n"
      "  x' = 1.0;\n"
      "  a = sqrt(x + 1) + sin(x)*cos(2*x);\n"
      "  b = atan2(x - 0.5, 0.3) + abs(x - 1) + abs(-2.5);\n"
      "  c = x^2 + (x - 0.2)^3 + 2^x + x^0.5 + (-x)^3 + (-x)^2;\n"
      "  d = sqrt(x)*sqrt(x) - x + atan2(-x, -1.0) + abs(sin(x*7));\n"
      "  e = (x + 1)^(-1) + 10^(-3)*x\n"
      "end\n");
}

TEST(KernelDifferential, IntegerConstantsMixedWithDoubles) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 1:5  create C(i*0.2)  end;  done := true  end") +
      "class C(x)\n"
      "  private x' := 0.0; a := 0.0; b := 0.0; c := 0.0; d := 0.0; e := 0.0; f := 0.0 end\n"
      "  x' = 1/2;\n"
      "  a = 1/2;\n"
      "  b = 2*3;\n"
      "  c = -(1);\n"
      "  d = 1 + 2.5;\n"
      "  e = 2*3*x - (1) + (1 + 2.5)*x + 7/2*x + 3 - 4;\n"
      "  f = 1/3 + x/3 + 2^3 + 2^(-1)\n"
      "end\n");
}

TEST(KernelDifferential, KindSensitiveEquality) {
  // x takes exactly the double 1.0 (steps of 0.25): x == 1 is false (an Int), x == 1.0 is true.
  std::string text =
      mainWith("", "  if not(done)  for i = 1:4  create K(0.0)  end;  done := true  end", 2, 0.25) +
      "class K(x)\n"
      "  private x' := 0.0; r := 0.0; q := 0.0; s := 0.0; hits := 0.0; hitsD := 0.0 end\n"
      "  x' = 1.0;\n"
      "  if x == 1  r = 1.5  else  r = 2.5  end;\n"
      "  if x == 1.0  s = 1.5  else  s = 2.5  end;\n"
      "  if x ~= 1  q = r + 0.125  else  q = r  end;\n"
      "  if x == 1 && hits == 0.0  hits := 1.0  end;\n"
      "  if x == 1.0 && hitsD == 0.0  hitsD := 1.0  end\n"
      "end\n";
  expectSameEverywhere(text, 5);
  auto r = runWith(text, "traditional", true);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_TRUE(Value::sameBits(r->field("#0.2", "hits"), Value::real(0.0)));
  EXPECT_TRUE(Value::sameBits(r->field("#0.2", "hitsD"), Value::real(1.0)));
}

TEST(KernelDifferential, IntegerFieldsBecomeDoubles) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 1:6  create I(i)  end;  done := true  end") +
      "class I(x)\n"
      "  private x' := 0; y := 0; n := 0.0 end\n"
      "  x' = -0.5*x;\n"
      "  y = x*0.5;\n"
      "  if x < 0.5 && n < 0.5  x' := 0; n := 1.0  end\n"
      "end\n");
}

// Integer parameters (`create P(1, 1, 1, 1)`) are read as integers: integer + - * stays an
// integer while it fits in 32 bits; the lanes ran as kernels (before, every lane fell back).
// Two equations that read each other's derivatives, as the paper's double pendulum.
const std::string kIntParams =
    "class P(m1, m2, L1, L2)\n"
    "  private a := 1; b := 0.5; a' := 0; b' := 0; a'' := 0; b'' := 0; g := 9.81 end\n"
    "  a'' = (m2*L2*(b''*cos(a-b) + b'^2*sin(a-b)) + (m1+m2)*g*cos(a))*(-1)/((m1+m2)*L1);\n"
    "  b'' = (m2*L1*(a''*cos(a-b) - a'^2*sin(a-b)) + m2*g*cos(b))*(-1)/(m2*L2)\n"
    "end\n";

TEST(KernelDifferential, IntegerParametersRunAsKernels) {
  const std::string text =
      mainWith("p := create P(1, 1, 1, 2); q := create P(2, 1, 3, 1)", "  done := true") +
      kIntParams;
  for (const char* s : kSemantics) {
    Pair p = expectSame(text, s);
    ASSERT_TRUE(p.kernels->sim);
    ASSERT_EQ(p.kernels->status, sim::RunStatus::Finished) << p.kernels->errorText();
    const std::string report = p.kernels->sim->state().machine.kernelReport();
    Lanes l = lanesOf(report, "P", std::string(s) == "traditional" ? "continuous" : "derivatives");
    EXPECT_TRUE(l.compiled) << s << "\n" << report;
    EXPECT_GT(l.run, 2 * l.failed + 10) << s << "\n" << report;  // the kernel ran
  }
}

// Integer arithmetic that wraps at 32 bits (100000 * 100000), integer division (a double),
// integer comparisons, kind-sensitive equality, sin of an integer, and an integer parameter
// that a discrete assignment turns into a double mid-run: the lanes that cannot be run exactly
// fall back, the results are the tree walk's.
TEST(KernelDifferential, IntegerArithmeticEdgeCases) {
  const std::string text =
      mainWith("", "  if not(done)  for i = 1:5  create J(i, 20000*i)  end;  done := true  end") +
      "class J(k, n)\n"
      "  private x := 1.0; x' := 0; w := 0; d := 0; e := 0; s := 0 end\n"
      "  w = n*n*0.5 + (k - 3)*(k + 1);\n"
      "  d = k/2 + n/7 - (-k);\n"
      "  s = sin(k) + cos(n);\n"
      "  if k == 2 || k == 3.0  e = 1.5  else  if k < 4  e = 2.5  else  e = -0.5  end  end;\n"
      "  x' = -0.1*x + e*0.01 + d*0.000000001;\n"
      "  if x < 0.9 && k == 4  k := 4.5  end\n"
      "end\n";
  for (const char* s : kSemantics) {
    Pair p = expectSame(text, s);
    ASSERT_TRUE(p.kernels->sim);
    EXPECT_EQ(p.kernels->status, sim::RunStatus::Finished) << p.kernels->errorText();
  }
}

TEST(KernelDifferential, VectorLengthChanges) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 1:5  create V(i*0.1)  end;  done := true  end") +
      "class V(x)\n"
      "  private x' := 0.0; v := [0.5, 0.25]; w := 0.0; u := [0.0, 0.0]; "
      "grown := 0.0 end\n"
      "  x' = 1.0;\n"
      "  w = dot(v, v) + norm(v) + x;\n"
      "  u = v*x;\n"
      "  if x > 0.8 && grown == 0.0  v := [1.0, 2.0, 3.0];  grown := 1.0  end\n"
      "end\n");
}

TEST(KernelDifferential, StringValueNotAmongKernelStrings) {
  // Main sets each child's mode to a string the child's body never mentions: those lanes fall
  // back (no error: the comparison is simply false).
  expectSameEverywhere(
      mainWith("a := create M(0.1); b := create M(0.2); c := create M(0.3)",
               "  if simulator.time > 0.5 && not(done)  b.mode := \"elsewhere\";  done := true  "
               "end") +
      "class M(x)\n"
      "  private x' := 0.0; mode := \"a\"; y := 0.0 end\n"
      "  if mode == \"a\"  x' = 1.0; y = x  else  x' = -1.0; y = -x  end;\n"
      "  if x > 1.2 && mode == \"a\"  mode := \"b\"  end\n"
      "end\n");
}

TEST(KernelDifferential, IntAndDoubleLanesInOneBatch) {
  // Siblings of one class where some hold Int fields (falling back) and others doubles.
  expectSameEverywhere(
      mainWith("a := create K(0, 1); b := create K(0.5, 1.0); c := create K(1, 2); "
               "d := create K(0.25, 0.5); e := create K(2, 0)",
               "") +
      "class K(x, v)\n"
      "  private x' := 0; y := 0 end\n"
      "  x' = v;\n"
      "  y = x*v + 1;\n"
      "  if x > 1.5 && v > 0  v := -v  end;\n"
      "  if x < 0.2 && v < 0  v := 0.5  end\n"
      "end\n");
}

TEST(KernelDifferential, CreateAndTerminateMidRun) {
  // The batches change as balls appear (Main creates more at t > 0.5) and disappear.
  expectSameEverywhere(
      mainWith(
          "n := 0",
          "  if not(done)  for i = 1:10  create Ball(0.3 + i*0.05)  end;  done := true  end;\n"
          "  if simulator.time > 0.5 && n == 0  for i = 1:5  create Ball(0.2*i)  end;  n := 1  "
          "end") +
      "class Ball(x)\n"
      "  private x' := 0; x'' := 0; b := 0.0 end\n"
      "  x'' = -9.81;\n"
      "  if x < 0 && x' < 0  x' := -0.7*x';  b := b + 1.0  end;\n"
      "  if b > 2.5  terminate self  end\n"
      "end\n");
}

TEST(KernelDifferential, InterleavedClassesAndParents) {
  // Balls interleaved with other classes and with an object that has a child: the runs of
  // childless siblings of one class are broken up.
  expectSameEverywhere(
      mainWith("",
               "  if not(done)\n"
               "    create Ball(1.0); create Ball(1.1); create Spin(0.0); create Ball(1.2);\n"
               "    create Holder(0.7); create Ball(1.3); create Ball(1.4); create Spin(1.0);\n"
               "    done := true\n"
               "  end") +
      kBall +
      "class Spin(a)\n"
      "  private a' := 1.0; s := 0.0; c := 0.0 end\n"
      "  s = sin(a); c = cos(a)\n"
      "end\n"
      "class Holder(h)\n"
      "  private b := create Ball(h); y := 0.0 end\n"
      "  y = b.x*2\n"
      "end\n");
}

TEST(KernelDifferential, SignedZerosAndBooleans) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 0:5  create Z(i*0.1 - 0.2)  end;  done := true  end") +
      "class Z(x)\n"
      "  private x' := 0.0; a := 0.0; b := 0.0; c := 0.0; d := 0.0; up := false end\n"
      "  x' = 0.5;\n"
      "  a = -(x*0.0);\n"
      "  b = 0.0*-1.0 + x*0.0;\n"
      "  c = abs(a) + -0.0;\n"
      "  d = atan2(a, -1.0) + atan2(-0.0, b);\n"
      "  up = x > 0.1 && not(x > 0.6) || x == 0.0\n"
      "end\n");
}

TEST(KernelDifferential, SeveralStringsPending) {
  expectSameEverywhere(
      mainWith("",
               "  if not(done)  for i = 1:8  create M(0.1*i, \"a\")  end;  "
               "create M(0.0, \"c\");  done := true  end") +
      "class M(x, mode)\n"
      "  private x' := 0.0; y := 0.0 end\n"
      "  switch mode\n"
      "    case \"a\"  x' = 1.0;  y = x;  if x > 0.5  mode := \"b\"  end\n"
      "    case \"b\"  x' = 0.5;  y = 2*x;  if x > 1.0  mode := \"c\"  end\n"
      "    case \"c\"  x' = 0.25;  y = -x;  if x > 1.5  x := 0.0;  mode := \"a\"  end\n"
      "  end\n"
      "end\n");
}

// Native code (kernel_jit.h): single objects with numbers, vectors, strings (loaded by the C++
// side), masks, fields of other objects, and the slow paths of the stores.
TEST(KernelDifferential, NativeSingleObjects) {
  expectSameEverywhere(
      "class Body(x, v)\n"
      "  private x' := 0; x'' := 0; k := 2.0; e := 0; s := \"start\"; n := 0 end\n"
      "  x'' = -k*x - 0.1*x';\n"
      "  e = 0.5*x'^2 + 0.5*k*x^2;\n"
      "  s = 2*x;\n"  // a string at first, then a number (the store's slow path)
      "  if x < 0.2 && n == 0  n := 1  end\n"
      "end\n"
      "class Main(simulator)\n"
      "  private b := create Body(1.0, 0); p := [1, 2, 3]; p' := [0, 0, 0];\n"
      "    p'' := [0, 0, 0]; q := [0, 0]; mode := \"A\"; m := 0; c := 0 end\n"
      "  simulator.timeStep := 0.01; simulator.endTime := 3;\n"
      "  p'' = -p + [b.x, b.e, 1];\n"
      "  q = [dot(p, [1, 0, 0]), b.x'];\n"
      "  b.k = 2 + 0.1*dot(p, [1, 0, 0]);\n"
      "  if b.x > 0.5  m = 1  else  m = atan2(b.x, 2) end;\n"
      "  switch mode\n"
      "    case \"A\"  c = sin(b.x) / cos(b.x);  if b.x < 0  mode := \"B\"  end\n"
      "    case \"B\"  c = b.x^3 + abs(b.x) ^ 0.5;  if b.x > 0  mode := \"A\"  end\n"
      "  end\n"
      "end\n");
}

// Vector fields updated in place (no trace row holds them between rows), and written by
// another object: the stamps.
TEST(KernelDifferential, NativeVectorsInPlaceAndStamps) {
  expectSameEverywhere(
      "class Arm(p)\n"
      "  private p' := [0, 0]; p'' := [0, 0]; f := [0, 0] end\n"
      "  p'' = f - p;\n"
      "end\n"
      "class Main(simulator)\n"
      "  private a := create Arm([1, 0]); t := 0; t' := 1 end\n"
      "  simulator.continuousSkip := 25;\n"
      "  t' = 1;\n"
      "  if t > 1  a.f = [0.5, -0.5]  else  a.f = [0, 0]  end\n"
      "end\n",
      5);
}

// A field holding another object now and then: the native code's bindings are made again.
TEST(KernelDifferential, NativeRebindsWhenAReferenceChanges) {
  expectSameEverywhere(
      "class P(x)\n"
      "  private x' := 1 end\n"
      "  x' = -x\n"
      "end\n"
      "class Main(simulator)\n"
      "  private a := create P(1.0); b := create P(2.0); cur := create P(3.0); y := 0;\n"
      "    t := 0; t' := 1 end\n"
      "  simulator.endTime := 3;\n"
      "  t' = 1;\n"
      "  y = cur.x * 2;\n"
      "  if t > 1 && t < 2  cur := a  end;\n"
      "  if t >= 2  cur := b  end\n"
      "end\n");
}

// Continuous bodies that write `_3D` (nested vectors of strings, numbers and vectors built from
// fields each step), integers, strings and booleans: built values (KTemplate), committed as the
// tree walk writes them. Sibling balls run as batches, Main (reading another object's fields) as
// a single object, with native code; both kernels must have run (lanes, no fallback after the
// first steps).
TEST(KernelDifferential, BuiltValuesRunAsKernels) {
  const std::string text =
      mainWith("v := create Viewer()",
               "  if not(done)  for i = 1:6  create Ball(0.5 + i*0.037)  end;  done := true  end",
               3) +
      "class Viewer()\n"
      "  private b := create Ball(0.7); m := 0; label := \"\"; up := false; _3D := [] end\n"
      "  _3D = [[\"Box\", [b.x, 0, b.x'], [0.16, 0.16, 0.05], [0.2, 0.2, 0.25],\n"
      "          [b.x, -b.x', 0]], [\"Text\", [0, 0, 1], 0.1, red, [0, 0, 0], label]];\n"
      "  m = 3;\n"
      "  if b.x' > 0  label = \"up\"; up = true  else  label = \"down\"; up = false  end\n"
      "end\n"
      "class Ball(x)\n"
      "  private x' := 0; x'' := 0; _3D := []; k := 2 end\n"
      "  x'' = -9.81;\n"
      "  if x < 0 && x' < 0  x' := -0.9*x'  end;\n"
      "  if x > 0.3\n"
      "    _3D = [\"Sphere\", [0, k, x + 0.1], 0.1, [1, 0.5, 0], [0, 0, 0]]\n"
      "  else\n"
      "    _3D = [[\"Cylinder\", [x, 0, 0], [0.02, x*x], [0, 0, 1], [k, 0, 0]], []]\n"
      "  end\n"
      "end\n";
  for (const char* s : kSemantics) {
    Pair p = expectSame(text, s);
    ASSERT_TRUE(p.kernels->sim);
    EXPECT_EQ(p.kernels->status, sim::RunStatus::Finished) << p.kernels->errorText();
    const std::string report = p.kernels->sim->state().machine.kernelReport();
    SCOPED_TRACE(std::string(s) + "\n" + report);
    const char* variant = std::string(s) == "traditional" ? "continuous" : "derivatives";
    for (const char* cls : {"Ball", "Viewer"}) {
      Lanes l = lanesOf(report, cls, variant);
      EXPECT_TRUE(l.compiled) << cls;
      EXPECT_GT(l.run, 250u) << cls;
      EXPECT_LE(l.failed, 14u) << cls;  // the first steps, while x' and x'' are integers
    }
    // The value itself: the tree walk's kinds (the integer k stays an integer).
    const Value ball = p.kernels->field("#0.3", "_3D");
    ASSERT_TRUE(ball.isVector()) << s;
    EXPECT_TRUE(ball.size() == 5 || ball.size() == 2) << s;
  }
  auto n = runWith(text, "traditional", true, {}, true);
  const std::vector<KernelStat> stats = n->sim->state().machine.kernelStats();
  bool viewerNative = false;
  for (const KernelStat& st : stats)
    if (st.cls == "Viewer" && st.variant == "continuous") viewerNative = st.native > 250;
  EXPECT_TRUE(viewerNative) << n->sim->state().machine.kernelReport();
  const Value label = n->field("#0.1", "label");
  ASSERT_TRUE(label.isString());
  EXPECT_TRUE(label.str() == "up" || label.str() == "down");
  EXPECT_TRUE(n->field("#0.1", "m").isInt());
  EXPECT_TRUE(n->field("#0.1", "up").isBool());
}

// A built value written into another object's field (the paper's mass_1d: `s.p = [0, 0, p]`,
// integers and a double), which that object reads for its own `_3D`: the write is stamped, the
// reader sees it in traversal order, and a second writer of the same field in one traversal
// makes the tree walk report the conflict.
TEST(KernelDifferential, BuiltValueWrittenIntoAnotherObject) {
  const std::string model =
      "class S(m)\n"
      "  private p := [0, 0, 1]; _3D := [] end\n"
      "  _3D = [[\"Sphere\", p, 0.03*sqrt(m), [1, 1, 1], [0, 0, 0]]]\n"
      "end\n"
      "class M(p0)\n"
      "  private p := p0; p' := 0; p'' := 0; s := create S(10) end\n"
      "  p'' = -9.81;\n"
      "  if p < 0 && p' < 0  p' := -0.9*p'  end;\n"
      "  s.p = [0, 0, p]\n"
      "end\n";
  const std::string text =
      mainWith("", "  if not(done)  for i = 1:3  create M(1 + i*0.5)  end;  done := true  end") +
      model;
  for (const char* s : kSemantics) {
    Pair p = expectSame(text, s);
    ASSERT_TRUE(p.kernels->sim);
    EXPECT_EQ(p.kernels->status, sim::RunStatus::Finished) << p.kernels->errorText();
    const std::string report = p.native->sim->state().machine.kernelReport();
    Lanes l = lanesOf(report, "M", std::string(s) == "traditional" ? "continuous" : "derivatives");
    EXPECT_TRUE(l.compiled) << s << "\n" << report;
    EXPECT_GT(l.run, 2 * l.failed + 100) << s << "\n" << report;
    // S reads p = [0, 0, p] (integers and a double): compiled again with those kinds after
    // its first guess (all integers, p's initial value) failed.
    Lanes r = lanesOf(report, "S", std::string(s) == "traditional" ? "continuous" : "derivatives");
    EXPECT_TRUE(r.compiled) << s << "\n" << report;
    EXPECT_LE(r.failed, 12u) << s << "\n" << report;
    EXPECT_GT(r.run, 100u) << s << "\n" << report;
  }
  // Two writers of one field in a traversal: the repeated assignment error, as the tree walk.
  const std::string two =
      mainWith(
          "s := create S(1); a := 0; b := 0",
          "  if not(done)  a := create W(s, 1.0);  b := create W(s, 2.0);  done := true  end") +
      "class W(t, q)\n"
      "  private q' := 0.5 end\n"
      "  q' = 0.5;\n"
      "  t.p = [0, 0, q]\n"
      "end\n" +
      model;
  Pair p = expectSame(two, "traditional");
  ASSERT_TRUE(p.tree->sim);
  EXPECT_NE(p.tree->errorText().find("repeated continuous assignment"), std::string::npos)
      << p.tree->errorText();
}

// A second write of a built value with another value: the lane fails and the tree walk reports
// the repeated assignment, with its message and position.
TEST(KernelDifferential, BuiltValueWrittenTwice) {
  expectSame(mainWith("x := 0.0; x' := 1.0; _3D := []",
                      "  x' = 1.0;\n"
                      "  _3D = [\"Sphere\", [x, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]];\n"
                      "  if x > 0.5  _3D = [\"Box\", [x, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]]  end"),
             "traditional");
  expectSame(
      mainWith("x := 0.0; x' := 1.0; _3D := []",
               "  x' = 1.0;\n"
               "  _3D = [\"Sphere\", [1, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]];\n"
               "  if x > 0.5  _3D = [\"Sphere\", [1, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]]  end"),
      "traditional");
}

// A vector literal over max-vector-length: the kernel is not used, the tree walk's error stands.
TEST(KernelDifferential, BuiltValueOverTheVectorLimit) {
  sim::SimulationOptions opts;
  opts.limits.maxVectorLength = 4;
  expectSame(mainWith("x := 0.0; x' := 1.0; _3D := []",
                      "  x' = 1.0;\n"
                      "  _3D = [\"Sphere\", [x, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]]"),
             "traditional", opts);
}

// ---------------------------------------------------------------------------------------------
// 2. Kernels are really used.

TEST(KernelUse, ManyBallsRunAsKernels) {
  const int balls = 40;
  auto r = runWith(ballsModel(balls), "traditional", true);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  std::string report = r->sim->state().machine.kernelReport();
  SCOPED_TRACE(report);
  Lanes d = lanesOf(report, "Ball", "discrete");
  Lanes c = lanesOf(report, "Ball", "continuous");
  ASSERT_TRUE(d.found);
  ASSERT_TRUE(c.found);
  ASSERT_TRUE(d.compiled);
  ASSERT_TRUE(c.compiled);
  // 200 continuous steps of 40 balls; the interpreter only runs the first steps, while
  // x' and x'' are still integers.
  EXPECT_GE(c.run, 150u * balls);
  EXPECT_GE(d.run, 150u * balls);
  EXPECT_LE(c.failed, 3u * balls);
  EXPECT_LE(d.failed, 3u * balls);
  EXPECT_GT(c.failed + d.failed, 0u);  // the integer start values did fall back

  auto t = runWith(ballsModel(balls), "traditional", false);
  EXPECT_EQ(t->sim->state().machine.kernelReport().find(" lanes, "), std::string::npos);
  EXPECT_NE(t->sim->state().machine.kernelReport().find("Ball continuous: kernels off, "),
            std::string::npos);
  EXPECT_EQ(firstDifference(*r, *t), "");
}

TEST(KernelUse, NativeCodeForSingleObjects) {
  const std::string text =
      "class Body(x)\n"
      "  private x' := 0.0; x'' := 0.0 end\n"
      "  x'' = -4.0*x\n"
      "end\n"
      "class Main(simulator)\n"
      "  private b := create Body(1.0); e := 0.0 end\n"
      "  simulator.endTime := 5;\n"
      "  e = b.x^2 + b.x'^2/4\n"
      "end\n";
  auto r = runWith(text, "traditional", true);  // the default threshold (200 runs)
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  std::string report = r->sim->state().machine.kernelReport();
  SCOPED_TRACE(report);
  for (const char* cls : {"Body", "Main"}) {
    Lanes c = lanesOf(report, cls, "continuous");
    EXPECT_GE(c.run, 500u) << cls;
    EXPECT_EQ(c.failed, 0u) << cls;
    EXPECT_NE(report.find(std::string(cls) + " continuous: " + std::to_string(c.run) +
                          " lanes, 0 run by the interpreter, native code"),
              std::string::npos)
        << cls;
  }
  // x'' = -4x from x = 1, x' = 0: e = x^2 + x'^2/4 starts at 1; semi-implicit Euler keeps it
  // within O(h) of that.
  EXPECT_NEAR(r->num("#0", "e"), 1.0, 0.05);
  auto t = runWith(text, "traditional", false);
  EXPECT_EQ(firstDifference(*r, *t), "");
}

// The kernel report's numbers (Machine::kernelStats, acumen-cli run --stats) on a small model:
// each object of each class is counted once per traversal, by the path that completed it or
// by why the tree walk ran it instead.
TEST(KernelStats, CountsEachPathAndEachReason) {
  const std::string text =
      "class Ball(x)\n"
      "  private x' := 0; x'' := 0 end\n"  // integer start values: the first step falls back
      "  x'' = -9.8\n"
      "end\n"
      "class Spin(a)\n"
      "  private a' := 1.0 end\n"
      "  a' = -a\n"
      "end\n"
      "class Loop(n)\n"
      "  private s := 0.0 end\n"
      "  for i = 1:n  s = n*0.5  end\n"  // a for: not compiled
      "end\n"
      "class Main(simulator)\n"
      "  private b1 := create Ball(1.0); b2 := create Ball(2.0); b3 := create Ball(3.0);\n"
      "    sp := create Spin(1.0); l := create Loop(2) end\n"
      "  simulator.endTime := 3\n"
      "end\n";
  auto find = [](const std::vector<KernelStat>& stats, const std::string& cls,
                 const std::string& variant) -> const KernelStat* {
    for (const KernelStat& s : stats)
      if (s.cls == cls && s.variant == variant) return &s;
    return nullptr;
  };
  auto at = [](const KernelStat& s, Fallback f) { return s.interpreted[static_cast<size_t>(f)]; };
  auto r = runWith(text, "traditional", true);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  const std::string report = r->sim->state().machine.kernelReport();
  SCOPED_TRACE(report);
  const std::vector<KernelStat> stats = r->sim->state().machine.kernelStats();
  const KernelStat* spin = find(stats, "Spin", "continuous");
  const KernelStat* ball = find(stats, "Ball", "continuous");
  const KernelStat* loop = find(stats, "Loop", "continuous");
  ASSERT_TRUE(spin && ball && loop);
  // One Spin per continuous traversal, never falling back: the continuous traversals.
  EXPECT_EQ(spin->fellBack(), 0u);
  const uint64_t steps = spin->threaded + spin->native;
  EXPECT_GE(steps, 300u);  // 3 s at the default time step 0.01
  EXPECT_LE(steps, 302u);
  // A single object: the threaded interpreter until native code, after 200 runs.
  EXPECT_EQ(spin->threaded, 200u);
  EXPECT_EQ(spin->native, steps - 200);
  EXPECT_EQ(spin->batch, 0u);
  EXPECT_GT(spin->nativeBytes, 0u);
  // Three childless sibling balls: batch lanes, but the first step, where x' is the integer 0.
  EXPECT_TRUE(ball->compiled);
  EXPECT_EQ(ball->batch, 3 * steps - 3);
  EXPECT_EQ(at(*ball, Fallback::FieldKind), 3u);
  EXPECT_EQ(ball->fellBack(), 3u);
  EXPECT_EQ(ball->threaded + ball->native, 0u);
  // The for loop: not compiled, every object run by the tree walk, and the report says why.
  EXPECT_FALSE(loop->compiled);
  EXPECT_EQ(at(*loop, Fallback::NotCompiled), steps);
  EXPECT_NE(loop->stoppedAt.find("11:3: for i = 1:n"), std::string::npos) << loop->stoppedAt;
  EXPECT_NE(loop->stoppedAt.find("a statement the kernels do not compile: for"), std::string::npos)
      << loop->stoppedAt;
  EXPECT_NE(report.find("Ball continuous: " + std::to_string(3 * steps) +
                        " lanes, 3 run by the interpreter (batch " + std::to_string(3 * steps - 3) +
                        "; fell back: 3 a field of another kind than compiled)"),
            std::string::npos);
  EXPECT_NE(report.find("Loop continuous: not compiled, " + std::to_string(steps) +
                        " run by the interpreter (stopped at 11:3:"),
            std::string::npos);

  // The reference engine: every object by the tree walk, counted as "kernels off".
  auto t = runWith(text, "traditional", false);
  ASSERT_EQ(t->status, sim::RunStatus::Finished) << t->errorText();
  const std::vector<KernelStat> off = t->sim->state().machine.kernelStats();
  const KernelStat* ballOff = find(off, "Ball", "continuous");
  ASSERT_TRUE(ballOff);
  EXPECT_EQ(at(*ballOff, Fallback::EngineReference), 3 * steps);
  EXPECT_EQ(ballOff->fellBack(), 0u);
  EXPECT_EQ(ballOff->batch + ballOff->threaded + ballOff->native, 0u);
  EXPECT_NE(t->sim->state().machine.kernelReport().find(
                "Ball continuous: kernels off, " + std::to_string(3 * steps) +
                " run by the interpreter (engine reference " + std::to_string(3 * steps) + ")"),
            std::string::npos)
      << t->sim->state().machine.kernelReport();
  EXPECT_EQ(firstDifference(*r, *t), "");
}

// Why lanes fall back, one reason at a time: NaN reaching a state variable and a switch without
// a matching case (the tree walk then reports the error), an integer leaving 32 bits.
TEST(KernelStats, NamesTheReasonOfEachFallback) {
  auto reasonOf = [](const std::string& text, const char* cls, const char* variant, Fallback f,
                     bool native) {
    auto r = runWith(text, "traditional", true, {}, native);
    const std::vector<KernelStat> stats = r->sim->state().machine.kernelStats();
    for (const KernelStat& s : stats)
      if (s.cls == cls && s.variant == variant) return s.interpreted[static_cast<size_t>(f)];
    return uint64_t{0};
  };
  const std::string nan =
      "class Main(simulator)\n"
      "  private x := 1.0; x' := 1.0; t := 0.0; t' := 1.0 end\n"
      "  simulator.endTime := 1;\n"
      "  t' = 1.0;\n"
      "  if t > 0.5  x' = 0.0/0.0  else  x' = 1.0  end\n"
      "end\n";
  for (bool native : {false, true})
    EXPECT_EQ(reasonOf(nan, "Main", "continuous", Fallback::NanState, native), 1u) << native;
  const std::string noCase =
      "class Main(simulator)\n"
      "  private m := \"a\"; y := 0.0; t := 0.0; t' := 1.0 end\n"
      "  simulator.endTime := 1;\n"
      "  t' = 1.0;\n"
      "  if t > 0.5  m := \"b\"  end;\n"
      "  switch m  case \"a\"  y = 1.0  end\n"
      "end\n";
  EXPECT_EQ(reasonOf(noCase, "Main", "discrete", Fallback::NoCase, false), 1u);  // an error
  const std::string wide =
      "class J(n)\n"
      "  private w := 0.0 end\n"
      "  w = n*n*0.5\n"
      "end\n"
      "class Main(simulator)\n"
      "  private j := create J(100000) end\n"
      "  simulator.endTime := 0.1\n"
      "end\n";
  EXPECT_GT(reasonOf(wide, "J", "continuous", Fallback::IntRange, false), 5u);
}

TEST(KernelUse, DerivativeKernelUnderRk4) {
  auto r = runWith(ballsModel(10, 1), "rk4", true);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  std::string report = r->sim->state().machine.kernelReport();
  SCOPED_TRACE(report);
  Lanes v = lanesOf(report, "Ball", "derivatives");
  Lanes d = lanesOf(report, "Ball", "discrete");
  EXPECT_TRUE(d.compiled && d.run > 0);
  // The derivative traversal may be run with a guard recorder (kernels off), so only check
  // what the report says when it is there.
  if (v.found && v.compiled) {
    EXPECT_GT(v.run, 0u);
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Errors found by the kernel's fallback are the interpreter's errors.

namespace {

void expectSameError(const std::string& text, const std::string& words) {
  for (const char* s : kSemantics) {
    Pair p = expectSame(text, s);
    if (!p.kernels->sim) return;
    // Event location of the solver semantics may avoid the error (it stops at the first
    // crossing); the traditional semantics must report it. Both runs agree in any case.
    if (std::string(s) == "traditional") {
      EXPECT_EQ(p.kernels->status, sim::RunStatus::Error) << s << "\n" << text;
      EXPECT_EQ(p.tree->status, sim::RunStatus::Error) << s;
    }
    if (std::getenv("KT_REPORT"))
      std::fprintf(stderr, "%s: %s\n%s", s, p.kernels->errorText().c_str(),
                   p.kernels->sim->state().machine.kernelReport().c_str());
    const Diagnostic* a = p.kernels->sim->error();
    const Diagnostic* b = p.tree->sim->error();
    if (!a || !b) continue;
    EXPECT_EQ(a->message, b->message) << s;
    EXPECT_EQ(a->range.begin, b->range.begin) << s;
    EXPECT_EQ(a->range.end, b->range.end) << s;
    EXPECT_NE(a->message.find(words), std::string::npos) << s << ": " << a->message;
  }
}

}  // namespace

TEST(KernelErrors, RepeatedContinuousAssignment) {
  expectSameError(
      mainWith("", "  if not(done)  for i = 1:6  create E(i*0.1)  end;  done := true  end") +
          "class E(x)\n"
          "  private x' := 0.0; y := 0.0 end\n"
          "  x' = 1.0;\n"
          "  y = 1.0;\n"
          "  if x > 0.55  y = 2.0  end\n"
          "end\n",
      "repeated continuous assignment to y");
}

TEST(KernelErrors, NoMatchingCase) {
  expectSameError(
      mainWith("", "  if not(done)  for i = 1:6  create S(i*0.1, 0.5)  end;  done := true  end") +
          "class S(x, s)\n"
          "  private x' := 0.0; y := 0.0 end\n"
          "  x' = 1.0;\n"
          "  switch s\n"
          "    case 0.5  y = x;  if x > 0.75  s := 2.5  end\n"
          "    case 1.5  y = -x\n"
          "  end\n"
          "end\n",
      "no case matching 2.5");
}

TEST(KernelErrors, NoMatchingStringCase) {
  expectSameError(
      mainWith("a := create M(0.1); b := create M(0.2); c := create M(0.3)",
               "  if simulator.time > 0.5 && not(done)  c.mode := \"zzz\";  done := true  end") +
          "class M(x)\n"
          "  private x' := 0.0; mode := \"a\"; y := 0.0 end\n"
          "  x' = 1.0;\n"
          "  switch mode\n"
          "    case \"a\"  y = x\n"
          "    case \"b\"  y = -x\n"
          "  end\n"
          "end\n",
      "no case matching \"zzz\"");
}

// The same runs with and without kernels under every semantics, each run ended (an error, or
// the end time when event location avoids the error).
void expectSameAndEnded(const std::string& text) {
  for (const char* s : kSemantics) {
    Pair p = expectSame(text, s);
    if (p.kernels->sim) {
      EXPECT_NE(p.kernels->status, sim::RunStatus::Running) << s;
    }
  }
}

TEST(KernelErrors, NaNReachesStateVariable) {
  std::string text =
      mainWith("", "  if not(done)  for i = 1:6  create Q(i*0.1)  end;  done := true  end") +
      "class Q(x)\n"
      "  private x' := 0.0; y := 0.0 end\n"
      "  x' = sqrt(0.5 - x);\n"
      "  y = x\n"
      "end\n";
  expectSameAndEnded(text);
}

TEST(KernelErrors, DivisionByZeroIntegrated) {
  std::string text =
      mainWith("", "  if not(done)  for i = 1:6  create Q(i*0.1)  end;  done := true  end") +
      "class Q(x)\n"
      "  private x' := 0.0; x'' := 0.0 end\n"
      "  if x > 0.3  x'' = 1/0  else  x'' = 1.0  end;\n"
      "  x' = x' + 0.0\n"
      "end\n";
  expectSameAndEnded(text);
}

TEST(KernelErrors, InfiniteDerivative) {
  std::string text =
      mainWith("", "  if not(done)  for i = 1:6  create Q(0.05*i)  end;  done := true  end") +
      "class Q(x)\n"
      "  private x' := 0.0; x'' := 0.0 end\n"
      "  x'' = 1/(x - 0.3)\n"
      "end\n";
  for (const char* s : kSemantics) expectSame(text, s);
}

TEST(KernelErrors, RepeatedDiscreteAssignmentInSomeLanes) {
  expectSameError(
      mainWith("", "  if not(done)  for i = 1:8  create B(0.2 + i*0.1)  end;  done := true  end") +
          "class B(x)\n"
          "  private x' := 0.0; x'' := 0.0 end\n"
          "  x'' = -9.81;\n"
          "  if x < 0.5 && x' < 0  x' := 1.0  end;\n"
          "  if x < 0.3 && x' < 0  x' := 2.0  end\n"
          "end\n",
      "repeated discrete assignment to x'");
}

// A first write of the bits the field holds is settled by native code without being pending;
// a later, different write to the field (here by the child itself) must still conflict, with
// the same message (first value, then second) as the tree walk gives.
TEST(KernelErrors, UnchangedFirstWriteThenConflict) {
  expectSameError(
      "class C(x)\n"
      "  private x' := 1.0; t := 0.0; t' := 1.0 end\n"
      "  t' = 1.0; x' = 0.5;\n"
      "  if t > 1  x := x + 1  end\n"
      "end\n"
      "class Main(simulator)\n"
      "  private c := create C(2.0); y := 0.0 end\n"
      "  c.x := c.x;\n"
      "  y = c.x\n"
      "end\n",
      "repeated discrete assignment to x");
  // Within one body: a changing write, then an unchanged one (handed over in order).
  expectSameError(
      "class Main(simulator)\n"
      "  private x := 1.0; x' := 0.0; t := 0.0; t' := 1.0 end\n"
      "  t' = 1.0;\n"
      "  if t > 1  x := x + 1  end;\n"
      "  x := x\n"
      "end\n",
      "repeated discrete assignment to x");
}

TEST(KernelErrors, RepeatedDiscreteAssignmentSameValueIsFine) {
  expectSameEverywhere(
      mainWith("", "  if not(done)  for i = 1:8  create B(0.2 + i*0.1)  end;  done := true  end") +
      "class B(x)\n"
      "  private x' := 0.0; x'' := 0.0 end\n"
      "  x'' = -9.81;\n"
      "  if x < 0 && x' < 0  x' := 3.0  end;\n"
      "  if x < 0.1 && x' < 0  x' := 3.0  end\n"
      "end\n");
}

TEST(KernelErrors, FirstErrorInTraversalOrderWins) {
  // Two lanes of one batch fail at the same step with different errors: the one met first in
  // traversal order is reported, with its own object and field.
  const std::string cls =
      "class Q(x, c)\n"
      "  private x' := 0.0; y := 0.0 end\n"
      "  x' = 1.0;\n"
      "  switch c\n"
      "    case 1.0  y = x\n"
      "    case 2.0  y = x;  x := 1.0;  x := 2.0\n"
      "  end\n"
      "end\n";
  expectSameError(mainWith("a := create Q(0.0, 1.0); b := create Q(0.0, 2.0); "
                           "c := create Q(0.5, 1.0); d := create Q(0.0, 3.0)",
                           "") +
                      cls,
                  "repeated discrete assignment to x");
  expectSameError(mainWith("a := create Q(0.0, 1.0); b := create Q(0.0, 3.0); "
                           "c := create Q(0.5, 1.0); d := create Q(0.0, 2.0)",
                           "") +
                      cls,
                  "no case matching 3.0");
}

TEST(KernelErrors, ErrorAfterKernelsRanForAWhile) {
  // Runs many steps as kernels, then one lane conflicts; the other lanes are still fine.
  expectSameError(
      mainWith("", "  if not(done)  for i = 1:9  create B(i*0.1)  end;  done := true  end") +
          "class B(x)\n"
          "  private x' := 0.0; n := 0.0 end\n"
          "  x' = 1.0;\n"
          "  if x > 1.234  n := 1.0  end;\n"
          "  if x > 1.3 && x < 1.32  n := 2.0  end\n"
          "end\n",
      "repeated discrete assignment to n");
}

// ---------------------------------------------------------------------------------------------
// 4. The discrete fixed point across lanes: some lanes assign, others do not, in one batch.

TEST(KernelFixedPoint, HundredBallsAtDifferentHeights) {
  std::string text =
      mainWith("",
               "  if not(done)  for i = 1:100  create Ball(0.05 + i*0.0173)  end;  "
               "done := true  end",
               1.5) +
      "class Ball(x)\n"
      "  private x' := 0.0; x'' := 0.0; n := 0; k := 0.0 end\n"
      "  x'' = -9.81;\n"
      "  if x < 0 && x' < 0  x' := -0.9*x';  n := n + 1  end;\n"
      "  if n > k  k := k + 1  end\n"  // a second discrete step, only in lanes that bounced
      "end\n";
  for (const char* s : kSemantics) {
    Pair p = expectSame(text, s);
    if (!p.kernels->sim) return;
    ASSERT_EQ(p.kernels->status, sim::RunStatus::Finished) << p.kernels->errorText();
    EXPECT_EQ(p.kernels->sim->stepCount(), p.tree->sim->stepCount()) << s;
    EXPECT_EQ(p.kernels->trace.rowCount(), p.tree->trace.rowCount()) << s;
    size_t discreteRows = 0, discreteRowsT = 0;
    for (size_t r = 0; r < p.kernels->trace.rowCount(); ++r)
      discreteRows += p.kernels->trace.resultType(r) != ResultType::Continuous;
    for (size_t r = 0; r < p.tree->trace.rowCount(); ++r)
      discreteRowsT += p.tree->trace.resultType(r) != ResultType::Continuous;
    EXPECT_EQ(discreteRows, discreteRowsT) << s;
    if (std::string(s) == "traditional") {
      // The balls bounce at different instants: many discrete rows.
      EXPECT_GT(discreteRows, 50u);
      Lanes d = lanesOf(p.kernels->sim->state().machine.kernelReport(), "Ball", "discrete");
      EXPECT_TRUE(d.compiled);
      EXPECT_GT(d.run, 100u * 100u);
    }
  }
}
