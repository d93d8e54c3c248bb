// Native kernels (core/eval/kernel_jit.h): every kernel operation on the values where IEEE
// arithmetic is delicate (NaN, signed zeros, infinities), run as native code and by the tree
// walk, compared bit for bit; the results the spec's arithmetic dictates checked as well; and
// the native code really runs.
#include <cmath>
#include <string>

#include "core/eval/kernel_jit.h"
#include "tests/core/kernel_compare.h"
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

std::unique_ptr<Run> runNative(const std::string& text, bool native) {
  auto r = start(text);
  if (!r->sim) return r;
  Machine& m = r->sim->state().machine;
  m.useKernels = native;
  m.jitThreshold = native ? 0 : Machine::kNoJit;
  m.useBatches = false;
  r->status = r->sim->run();
  return r;
}

// One object computing `body` from t (0, 0.01, ...), n (a NaN), inf (+infinity), nz (-0.0).
std::string model(const std::string& fields, const std::string& body) {
  return "class Main(simulator)\n"
         "  private t := 0.0; t' := 1.0; n := 0.0; inf := 0.0; nz := 0.0; " +
         fields +
         " end\n"
         "  simulator.endTime := 0.5;\n"
         "  t' = 1.0;\n"
         "  n = (-1.0 - t)^0.5;\n"
         "  inf = exp(1000.0 + t);\n"
         "  nz = -(t - t);\n" +
         body + "end\n";
}

// Runs `text` natively and by the tree walk; expects identical runs in which the native code
// ran (at most `fallbacks` lanes handed to the interpreter).
std::unique_ptr<Run> expectNativeSame(const std::string& text) {
  auto n = runNative(text, true);
  auto t = runNative(text, false);
  if (!n->sim || !t->sim) {
    ADD_FAILURE() << "did not compile:\n" << text;
    return n;
  }
  EXPECT_EQ(n->status, sim::RunStatus::Finished) << n->errorText() << "\n" << text;
  EXPECT_EQ(firstDifference(*n, *t), "") << text;
  const std::string report = n->sim->state().machine.kernelReport();
  EXPECT_NE(report.find("Main continuous"), std::string::npos) << report;
  if (jitAvailable()) {
    EXPECT_NE(report.find("native code"), std::string::npos) << report << text;
  }
  return n;
}

}  // namespace

TEST(KernelJit, AvailableOnX86) {
#if defined(__x86_64__)
  EXPECT_TRUE(jitAvailable());
#else
  EXPECT_FALSE(jitAvailable());
#endif
}

// Comparisons give 1.0 / +0.0 masks; with a NaN every ordered comparison is false and ~= is
// true (IEEE 754, spec 6).
TEST(KernelJit, ComparisonsWithNaNAndSignedZeros) {
  auto r = expectNativeSame(
      model("lt := 0.0; gt := 0.0; le := 0.0; ge := 0.0; eq := 0.0; ne := 0.0; z := 0.0; "
            "nn := 0.0; o := 0.0; a := 0.0",
            "  if n < 1.0  lt = 1.0  else  lt = 2.0  end;\n"
            "  if n > 1.0  gt = 1.0  else  gt = 2.0  end;\n"
            "  if n <= inf  le = 1.0  else  le = 2.0  end;\n"
            "  if inf >= n  ge = 1.0  else  ge = 2.0  end;\n"
            "  if n == n  eq = 1.0  else  eq = 2.0  end;\n"
            "  if n ~= n  ne = 1.0  else  ne = 2.0  end;\n"
            "  if nz == 0.0  z = 1.0  else  z = 2.0  end;\n"
            "  if not(n < t)  nn = 1.0  else  nn = 2.0  end;\n"
            "  if n > 0.0 || t >= 0.0  o = 1.0  else  o = 2.0  end;\n"
            "  if t >= 0.0 && n < 0.0  a = 1.0  else  a = 2.0  end\n"));
  if (!r->sim) return;
  EXPECT_EQ(r->num("#0", "lt"), 2.0);
  EXPECT_EQ(r->num("#0", "gt"), 2.0);
  EXPECT_EQ(r->num("#0", "le"), 2.0);
  EXPECT_EQ(r->num("#0", "ge"), 2.0);
  EXPECT_EQ(r->num("#0", "eq"), 2.0);
  EXPECT_EQ(r->num("#0", "ne"), 1.0);
  EXPECT_EQ(r->num("#0", "z"), 1.0);  // -0.0 == 0.0
  EXPECT_EQ(r->num("#0", "nn"), 1.0);
  EXPECT_EQ(r->num("#0", "o"), 1.0);
  EXPECT_EQ(r->num("#0", "a"), 2.0);
}

// Negation and abs act on the sign bit only; subtraction and division keep their operand
// order (a NaN's payload and sign come from the first operand on x86, as in the tree walk).
TEST(KernelJit, SignsNaNsAndInfinities) {
  auto r = expectNativeSame(
      model("ng := 0.0; ab := 0.0; an := 0.0; s1 := 0.0; s2 := 0.0; d1 := 0.0; d2 := 0.0; "
            "d3 := 0.0; i1 := 0.0; p2 := 0.0; p3 := 0.0; ph := 0.0",
            "  ng = -nz;\n"
            "  ab = abs(nz);\n"
            "  an = abs(-n);\n"
            "  s1 = n - (-n);\n"
            "  s2 = (-n) - n;\n"
            "  d1 = 1.0 / nz;\n"
            "  d2 = n / (-n);\n"
            "  d3 = inf / inf;\n"
            "  i1 = inf - inf;\n"
            "  p2 = nz^2;\n"
            "  p3 = nz^3;\n"
            "  ph = inf^0.5\n"));
  if (!r->sim) return;
  EXPECT_FALSE(std::signbit(r->num("#0", "ng")));
  EXPECT_FALSE(std::signbit(r->num("#0", "ab")));
  EXPECT_TRUE(std::isnan(r->num("#0", "an")));
  EXPECT_FALSE(std::signbit(r->num("#0", "an")));
  EXPECT_TRUE(std::isnan(r->num("#0", "s1")));
  EXPECT_EQ(r->num("#0", "d1"), -INFINITY);
  EXPECT_TRUE(std::isnan(r->num("#0", "d3")));
  EXPECT_TRUE(std::isnan(r->num("#0", "i1")));
  EXPECT_EQ(r->num("#0", "p2"), 0.0);
  EXPECT_FALSE(std::signbit(r->num("#0", "p2")));  // (-0)^2 = +0
  EXPECT_TRUE(std::signbit(r->num("#0", "p3")));   // (-0)^3 = -0
  EXPECT_EQ(r->num("#0", "ph"), INFINITY);
}

// The library functions are the interpreter's own (bit-identical results), including
// atan2's signed zeros and powers other than 2.
TEST(KernelJit, LibraryFunctions) {
  auto r = expectNativeSame(
      model("a1 := 0.0; a2 := 0.0; a3 := 0.0; f := 0.0; g := 0.0; h := 0.0; q := 0.0; w := 0.0; "
            "e := 0.0",
            "  a1 = atan2(0.0, nz);\n"
            "  a2 = atan2(nz, nz);\n"
            "  a3 = atan2(n, 1.0);\n"
            "  f = sin(t) / cos(t) - tan(t);\n"
            "  g = exp(t) * log(1.0 + t);\n"
            "  h = sqrt(t) - t^0.5;\n"
            "  q = (t + 0.5)^t;\n"
            "  w = asin(t) + acos(t) + atan(t);\n"
            "  e = sinh(t) - cosh(t) + tanh(t)\n"));
  if (!r->sim) return;
  EXPECT_EQ(r->num("#0", "a1"), M_PI);
  EXPECT_EQ(r->num("#0", "a2"), -M_PI);
  EXPECT_TRUE(std::isnan(r->num("#0", "a3")));
  EXPECT_EQ(r->num("#0", "h"), 0.0);
}

// A NaN sum or product fails the native lane (the tree walk runs it): the run stays exact.
TEST(KernelJit, NaNSumsFallBackExactly) {
  auto r = expectNativeSame(model("s := 0.0; m := 0.0; k := 0.0",
                                  "  s = n + (-n);\n"
                                  "  m = (-n) * n;\n"
                                  "  k = t * 2.0 + 1.0\n"));
  if (!r->sim) return;
  EXPECT_TRUE(std::isnan(r->num("#0", "s")));
  EXPECT_TRUE(std::isnan(r->num("#0", "m")));
}
