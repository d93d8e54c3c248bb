// The 2016 derivative notation and undirected equations (DIALECT-2015 6.1, 6.2, 6.5), lowered
// by the symbolic pass (core/sym/expand.cpp) to directed equations every semantics runs: the
// parse of each form, derivatives of known expressions evaluated, a pendulum written with
// L'[q']' - L'[q] = 0 against the same pendulum written explicitly and with `lagrange`, linear
// systems whose solutions are known, and the positioned errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/lang/parser.h"
#include "core/lang/pretty.h"
#include "core/lang/resolve.h"
#include "tests/core/sim_helpers.h"

namespace acumen {
namespace {

using testing::run;

// The right side of the first statement of `model Main(simulator) = initially ... always x = E`.
const Expr& firstValue(const ParseResult& r) {
  return *r.program.classes.at(0).body.at(0)->exprs.at(1);
}

ParseResult parse2015(const std::string& expr, Diagnostics& d) {
  SourceFile f("t.acm", "model Main(simulator) = initially x = 0 always x = " + expr + "\n");
  return parseProgram(f, d);
}

TEST(Notation2016, ParsesToMarkedSymbolicOperators) {
  struct Case {
    const char* text;
    const char* dump;
  };
  const Case cases[] = {
      {"(a*b)'", "(call ddt (* a b))"},
      {"(a)''", "(call ddt (call ddt a))"},
      {"L'[q]", "(call partial L q)"},
      {"L''[q]", "(call partial (call partial L q) q)"},
      {"L'[q']'", "(call ddt (call partial L q'))"},
      {"L'[q, r]", "(vec (call partial L q) (call partial L r))"},
      {"(sin(a))'[a]", "(call partial (call sin a) a)"},
      {"L'[(q(i))']", "(call partial L (call ddt (call q i)))"},
  };
  for (const Case& c : cases) {
    Diagnostics d;
    ParseResult r = parse2015(c.text, d);
    ASSERT_TRUE(d.all().empty()) << c.text << ": " << d.all()[0].message;
    EXPECT_EQ(dumpExpr(firstValue(r)), c.dump) << c.text;
    const Expr& e = firstValue(r);
    const Expr& op = e.kind == ExprKind::Vector ? *e.args[0] : e;
    EXPECT_EQ(op.text, kDerivativeNotation) << c.text;
  }
}

TEST(Notation2016, ZeroOrderBracketIsTheNameWithAWarning) {
  Diagnostics d;
  ParseResult r = parse2015("L[q]", d);
  EXPECT_EQ(dumpExpr(firstValue(r)), "L");
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].severity, Severity::Warning);
  EXPECT_NE(d.all()[0].message.find("QUIRK-17"), std::string::npos);
}

TEST(Notation2016, PrettyPrintsBackInTheSameNotation) {
  Diagnostics d;
  SourceFile f("t.acm",
               "model Main(simulator) = initially x = 1, x' = 0, y = 0 always\n"
               "  y = (x^2)'[x] + (sin(x))' + (x)''[x]\n");
  ParseResult a = parseProgram(f, d);
  ASSERT_TRUE(d.all().empty());
  std::string text = printProgramAs(a.program, Dialect::Acumen2015, d);
  EXPECT_NE(text.find("(x ^ 2)'[x]"), std::string::npos) << text;
  Diagnostics d2;
  ParseResult b = parseProgram(SourceFile("u.acm", text), d2);
  EXPECT_TRUE(equalProgram(a.program, b.program)) << text;
}

// d/dx x^3 = 3 x^2, d/dt sin(x) = cos(x) x', d2/dx2 x^3 = 6x: evaluated in the first store.
TEST(Notation2016, DerivativesOfKnownExpressionsEvaluate) {
  auto r =
      run("model Main(simulator) =\n"
          "initially x = 2, x' = 0.5, x'' = 0, a = 0, b = 0, c = 0, v = (0, 0)\n"
          "always\n"
          "  x'' = 0,\n"
          "  a = (x^3)'[x], b = (sin(x))', c = (x^3)''[x], v = (x*x' + x)'[x, x']\n",
          "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  double x = r->num("#0", "x"), xd = r->num("#0", "x'");
  EXPECT_NEAR(x, 2.0 + 0.5 * r->time(), 1e-12);
  EXPECT_NEAR(r->num("#0", "a"), 3 * x * x, 1e-12);
  EXPECT_NEAR(r->num("#0", "b"), std::cos(x) * xd, 1e-15);
  EXPECT_NEAR(r->num("#0", "c"), 6 * x, 1e-12);
  Value v = r->field("#0", "v");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_DOUBLE_EQ(v.elems()[0].asDouble(), xd + 1.0);  // d/dx (x x' + x) = x' + 1
  EXPECT_DOUBLE_EQ(v.elems()[1].asDouble(), x);         // d/dx' = x
}

// A field named `dif` or `ddt` does not turn the notation into indexing.
TEST(Notation2016, AFieldNamedDdtDoesNotShadowTheNotation) {
  auto r =
      run("model Main(simulator) =\n"
          "initially x = 3, ddt = 0, partial = 0, a = 0\n"
          "always a = (x^2)'[x]\n",
          "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  EXPECT_DOUBLE_EQ(r->num("#0", "a"), 6.0);
}

std::string pendulum(const std::string& dynamics) {
  return "model Main(simulator) =\n"
         "initially t = 1, t' = 0, t'' = 0, g = 0, l = 0, L = 0, q = (0, 0)\n"
         "always\n"
         "  simulator.endTime + = 2, g = 9.81, l = 2,\n"
         "  L = 0.5*l^2*t'^2 + g*l*cos(t),\n"
         "  " +
         dynamics + "\n";
}

// The Euler-Lagrange equation of L = l^2 t'^2 / 2 + g l cos t is l^2 t'' + g l sin t = 0.
TEST(Notation2016, PendulumAsEulerLagrangeMatchesTheExplicitForm) {
  for (const char* sem : {"reference-2015", "reference-2014", "traditional"}) {
    auto a = run(pendulum("L'[t']' - L'[t] = 0"), sem);
    auto b = run(pendulum("t'' = -(9.81/2)*sin(t)"), sem);
    ASSERT_EQ(a->status, sim::RunStatus::Finished) << sem << a->errorText() << a->diagText();
    ASSERT_EQ(b->status, sim::RunStatus::Finished) << sem << b->errorText();
    EXPECT_NEAR(a->num("#0", "t"), b->num("#0", "t"), 1e-12) << sem;
    EXPECT_NEAR(a->num("#0", "t'"), b->num("#0", "t'"), 1e-12) << sem;
    EXPECT_GT(std::fabs(a->num("#0", "t") - 1.0), 0.1) << sem;  // it moved
  }
}

TEST(Notation2016, PendulumAsEulerLagrangeMatchesLagrange) {
  auto a = run(pendulum("L'[t']' - L'[t] = 0"));
  auto b = run(pendulum("lagrange L over t"));
  ASSERT_EQ(a->status, sim::RunStatus::Finished) << a->errorText() << a->diagText();
  ASSERT_EQ(b->status, sim::RunStatus::Finished) << b->errorText() << b->diagText();
  EXPECT_NEAR(a->num("#0", "t"), b->num("#0", "t"), 1e-12);
  EXPECT_NEAR(a->num("#0", "t'"), b->num("#0", "t'"), 1e-12);
}

// Two coordinates through a static foreach over q = (x, y), as the HEAD examples write it:
// L = (x'^2 + y'^2)/2 - (x^2 + 4 y^2)/2 gives x'' = -x, y'' = -4y.
TEST(Notation2016, ForeachOverCoordinatesIsUnrolled) {
  auto r =
      run("model Main(simulator) =\n"
          "initially x = 1, x' = 0, x'' = 0, y = 1, y' = 0, y'' = 0, q = (0, 0), L = 0\n"
          "always\n"
          "  simulator.timeStep + = 0.001, simulator.endTime + = 1,\n"
          "  q = (x, y),\n"
          "  L = 0.5*(x'^2 + y'^2) - 0.5*(x^2 + 4*y^2),\n"
          "  foreach i in 0 : (length(q) - 1) do\n"
          "    L'[(q(i))']' - L'[q(i)] = 0\n",
          "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  double T = r->time();
  EXPECT_NEAR(r->num("#0", "x"), std::cos(T), 1e-9);
  EXPECT_NEAR(r->num("#0", "y"), std::cos(2 * T), 1e-9);
}

// ((2,1),(1,3)) (x', y')^T = (1, 2)^T: x' = 0.2, y' = 0.6, so x = 0.2 t and y = 0.6 t.
TEST(Notation2016, MatrixEquationIsSolved) {
  auto r =
      run("model Main(simulator) =\n"
          "initially x = 0, x' = 0, y = 0, y' = 0, q = (0, 0)\n"
          "always\n"
          "  simulator.endTime + = 1,\n"
          "  q = (x, y),\n"
          "  ((2, 1), (1, 3)) * trans((q)') = trans((1, 2))\n",
          "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  EXPECT_NEAR(r->num("#0", "x'"), 0.2, 1e-15);
  EXPECT_NEAR(r->num("#0", "y'"), 0.6, 1e-15);
  EXPECT_NEAR(r->num("#0", "x"), 0.2 * r->time(), 1e-12);
}

// Undirected algebraic equations beside directed ones: x = 1, y = 2 are known, so
// x + y + z = 4 and x + y + w + z = 4 give z = 1, w = 0.
TEST(Notation2016, AlgebraicSystemWithKnownNames) {
  auto r =
      run("model Main(simulator) =\n"
          "initially x = 0, y = 0, z = 0, w = 0\n"
          "always x = 1, y = 2, x + y + z = 4, x + y + w + z = 4\n",
          "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  EXPECT_DOUBLE_EQ(r->num("#0", "z"), 1.0);
  EXPECT_DOUBLE_EQ(r->num("#0", "w"), 0.0);
}

// A discrete implicit assignment: 2a + b = 3, a + 3b = 5 give a = 0.8, b = 1.4.
TEST(Notation2016, DiscreteImplicitAssignment) {
  auto r = run(
      "model Main(simulator) =\n"
      "initially a = 0, b = 0, done = false\n"
      "always\n"
      "  if done == false then ((2, 1), (1, 3)) * trans((a, b)) + = trans((3, 5)), done + = true\n"
      "  noelse\n",
      "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  EXPECT_NEAR(r->num("#0", "a"), 0.8, 1e-15);
  EXPECT_NEAR(r->num("#0", "b"), 1.4, 1e-15);
}

// Equations in the branches of a dynamic `if` are solved per branch (04_IODEsInIfs's shape):
// cos(x) x' + 2 y' = 1 and cos(x) x' - 2 y' = 1 give y' = 0, x' = 1/cos(x).
TEST(Notation2016, EquationsInsideABranch) {
  auto r =
      run("model Main(simulator) =\n"
          "initially x = 0, x' = 0, y = 0, y' = 0, on = true\n"
          "always\n"
          "  simulator.endTime + = 0.5,\n"
          "  if on then (sin(x) + 2*y)' = 1, (sin(x) - 2*y)' = 1 else (x' = 0, y' = 0)\n",
          "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  EXPECT_NEAR(r->num("#0", "y"), 0.0, 1e-15);
  // sin(x(t)) = t exactly: the integral of cos(x) x' = 1.
  EXPECT_NEAR(std::sin(r->num("#0", "x")), r->time(), 1e-8);
}

TEST(Notation2016, DuplicateInitialValueWarnsAndTheLastCounts) {
  auto r =
      run("model Main(simulator) =\n"
          "initially r = 1, s = 0, r = 2\n"
          "always s = r\n",
          "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  EXPECT_DOUBLE_EQ(r->num("#0", "s"), 2.0);
  EXPECT_NE(r->diagText().find("test.acm:2:25: warning: r declared twice"), std::string::npos)
      << r->diagText();
}

// ---- bad input: each a positioned error, never a crash

std::string errorsOf(const std::string& always, const std::string& init = "x = 0, x' = 0, y = 0") {
  auto r = testing::compileOnly("model Main(simulator) =\ninitially " + init + "\nalways\n" +
                                always + "\n");
  EXPECT_FALSE(r->model) << always;
  return r->diagText();
}

TEST(Notation2016Errors, NonLinearEquation) {
  std::string t = errorsOf("  x'*x' + y = 1, y = 2");
  EXPECT_NE(t.find("test.acm:4:3: error: Non-linear equations"), std::string::npos) << t;
}

TEST(Notation2016Errors, MoreUnknownsThanEquations) {
  std::string t = errorsOf("  x' + y = 1");
  EXPECT_NE(t.find("test.acm:4:3: error: found 1 equation and 2 unknowns (x', y)"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("y = 2"), std::string::npos) << t;  // the hint names a known-value equation
}

TEST(Notation2016Errors, NotAVariableForPartialDifferentiation) {
  std::string t = errorsOf("  y = (x^2)'[sin(x)]");
  EXPECT_NE(t.find("test.acm:4:14: error: sin(x) is not a variable for partial differentiation"),
            std::string::npos)
      << t;
}

TEST(Notation2016Errors, CannotDifferentiate) {
  std::string t = errorsOf("  y = (floor(x))'[x]");
  EXPECT_NE(t.find("error: cannot differentiate floor(x)"), std::string::npos) << t;
  EXPECT_NE(t.find("test.acm:4:"), std::string::npos) << t;
}

TEST(Notation2016Errors, ForeachWithUnknownCollection) {
  std::string t = errorsOf("  foreach i in 0 : n do x' + i = y", "x = 0, x' = 0, y = 0, n = 1");
  EXPECT_NE(t.find("test.acm:4:16: error: the collection of a foreach that holds implicit "
                   "equations must be known"),
            std::string::npos)
      << t;
}

TEST(Notation2016Errors, UndeclaredUnknown) {
  std::string t = errorsOf("  (x)'' = 1, y = 0", "x = 0, x' = 0, y = 0");
  EXPECT_NE(t.find("test.acm:4:3: error: time derivative of x' unknown: x'' is not declared"),
            std::string::npos)
      << t;
}

TEST(Notation2016Errors, SingularSystem) {
  std::string t = errorsOf("  x' + y = 1, 2*x' + 2*y = 3");
  EXPECT_NE(t.find("error: Matrix is singular"), std::string::npos) << t;
}

}  // namespace
}  // namespace acumen
