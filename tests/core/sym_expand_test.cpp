// The symbolic pass on parsed programs: derived equations against hand-derived ones (spec
// 14.3's single and double pendulum), product rules, definition expansion, and every EXT error
// of Appendix B with its position.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "core/sym/emit.h"
#include "tests/core/sym_test_util.h"

using namespace acumen;
using namespace acumen::symtest;

namespace {

const char* kDoublePendulum = R"(
class DoublePendulum(m1, m2, l1, l2)
  private
    a := pi/2; a' := 0; a'' := 0;
    b := pi/2; b' := 0; b'' := 0;
    g := 9.81;  T := 0;  V := 0;  L := 0
  end
  T = 0.5*m1*(l1*a')^2
      + 0.5*m2*((l1*a')^2 + (l2*b')^2 + 2*l1*l2*a'*b'*cos(a - b));
  V = -(m1 + m2)*g*l1*cos(a) - m2*g*l2*cos(b);
  L = T - V;
  lagrange L over a, b
end
)";

// The residual rows A u + b of a SolveLinear at a state.
struct Linear {
  std::vector<double> A, b;
};

Linear evalSolve(const Stmt& s, const Env& env) {
  size_t n = s.names.size();
  Linear out;
  for (size_t k = 0; k < n * n; ++k) out.A.push_back(evalExpr(*s.exprs[k], env));
  for (size_t k = 0; k < n; ++k) out.b.push_back(evalExpr(*s.exprs[n * n + k], env));
  return out;
}

void expectClose(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, 1e-12 * std::max(1.0, std::fabs(expected))) << what;
}

}  // namespace

TEST(SymExpand, DoublePendulumMatchesTheHandDerivedEquationsAt100States) {
  auto r = expand(kDoublePendulum);
  ASSERT_TRUE(r->ok) << r->messages();
  const Stmt* s = r->solve("DoublePendulum");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->names.size(), 2u);
  EXPECT_EQ(s->names[0].str(), "a''");
  EXPECT_EQ(s->names[1].str(), "b''");
  ASSERT_EQ(s->exprs.size(), 6u);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-5.0, 5.0), pos(0.2, 3.0);
  for (int k = 0; k < 100; ++k) {
    double m1 = pos(rng), m2 = pos(rng), l1 = pos(rng), l2 = pos(rng), g = 9.81;
    double a = angle(rng), b = angle(rng), da = rate(rng), db = rate(rng);
    Env env{{"m1", m1}, {"m2", m2}, {"l1", l1}, {"l2", l2}, {"g", g},
            {"a", a},   {"b", b},   {"a'", da}, {"b'", db}};
    Linear got = evalSolve(*s, env);
    // Spec 14.3: (m1+m2) l1^2 a'' + m2 l1 l2 cos(a-b) b'' + m2 l1 l2 b'^2 sin(a-b)
    //            + (m1+m2) g l1 sin(a) = 0, and the second equation.
    expectClose(got.A[0], (m1 + m2) * l1 * l1, "A11");
    expectClose(got.A[1], m2 * l1 * l2 * std::cos(a - b), "A12");
    expectClose(got.A[2], m2 * l1 * l2 * std::cos(a - b), "A21");
    expectClose(got.A[3], m2 * l2 * l2, "A22");
    expectClose(got.b[0],
                m2 * l1 * l2 * db * db * std::sin(a - b) + (m1 + m2) * g * l1 * std::sin(a), "b1");
    expectClose(got.b[1], -m2 * l1 * l2 * da * da * std::sin(a - b) + m2 * g * l2 * std::sin(b),
                "b2");
  }
}

TEST(SymExpand, SinglePendulumGivesMinusGOverLSinA) {
  auto r = expand(R"(
class P(m, l)
  private a := 1; a' := 0; a'' := 0; g := 9.81; L := 0 end
  L = 0.5*m*l^2*a'^2 + m*g*l*cos(a);
  lagrange L over a
end)");
  ASSERT_TRUE(r->ok) << r->messages();
  const Stmt* s = r->solve("P");
  ASSERT_NE(s, nullptr);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.1, 3.0);
  for (int k = 0; k < 100; ++k) {
    double m = u(rng), l = u(rng), a = u(rng) - 1.5, da = u(rng);
    Env env{{"m", m}, {"l", l}, {"g", 9.81}, {"a", a}, {"a'", da}};
    Linear got = evalSolve(*s, env);
    expectClose(got.A[0], m * l * l, "A");
    expectClose(got.b[0], m * 9.81 * l * std::sin(a), "b");
    ASSERT_EQ(r->derived.size(), 1u);
    expectClose(evalExpr(*r->derived[0].solved[0], env), -(9.81 / l) * std::sin(a), "a''");
  }
}

TEST(SymExpand, PartialAndDdtCallsBecomePlainExpressions) {
  auto r = expand(R"(
class C(k)
  private x := 1; x' := 2; x'' := 0; y := 0; p := 0; v := 0; w := 0; z := 0; n := 0 end
  p = partial(k*x^3 + sin(x'), x);
  v = ddt(x^2);
  w = dif(cos(x)*x', x');
  n = partial(norm([x, 2*x, k]) + dot([x, x'], [x', x])
              + (let c = cross([x, 0, 0], [0, x, 1]) in c(1) end), x);
  z = dif(atan2(x, k) + abs(x) + exp(x)^x, x)
end)");
  ASSERT_TRUE(r->ok) << r->messages();
  double k = 1.7, x = 0.6, dx = -0.8, ddx = 0.3;
  Env env{{"k", k}, {"x", x}, {"x'", dx}, {"x''", ddx}};
  expectClose(evalExpr(*r->rhs("C", "p"), env), 3 * k * x * x, "p");
  expectClose(evalExpr(*r->rhs("C", "v"), env), 2 * x * dx, "v");
  expectClose(evalExpr(*r->rhs("C", "w"), env), std::cos(x), "w");
  // d/dx: norm = sqrt(5x^2 + k^2), dot = 2 x x', cross(...)(1) = -x.
  double dn = 5 * x / std::sqrt(5 * x * x + k * k) + 2 * dx - 1;
  expectClose(evalExpr(*r->rhs("C", "n"), env), dn, "n");
  double dz = k / (x * x + k * k) + 1 + (2 * x) * std::exp(x * x);
  expectClose(evalExpr(*r->rhs("C", "z"), env), dz, "z");
}

TEST(SymExpand, DefinitionsAreExpandedRecursivelyButTheVariableIsNot) {
  auto r = expand(R"(
class C()
  private q := 1; q' := 0.5; q'' := 0; u := 0; s := 0; d := 0; e := 0 end
  u = q^2;
  s = 3*u;
  d = partial(s, q);
  e = ddt(partial(s, q'))
end)");
  ASSERT_TRUE(r->ok) << r->messages();
  Env env{{"q", 1.3}, {"q'", 0.5}, {"q''", 0.0}};
  expectClose(evalExpr(*r->rhs("C", "d"), env), 6 * 1.3, "d");
  expectClose(evalExpr(*r->rhs("C", "e"), env), 0.0, "e");
}

TEST(SymExpand, SumsAreDifferentiatedTermByTerm) {
  auto r = expand(R"(
class C(c)
  private x := 1; y := 0 end
  y = partial(sum i*x^2 for i in c, x)
end)");
  ASSERT_TRUE(r->ok) << r->messages();
  const Expr* y = r->rhs("C", "y");
  ASSERT_NE(y, nullptr);
  EXPECT_EQ(sym::printExpr(*y), "sum 2 * (i * x) for i in c");
}

TEST(SymExpand, ImplicitBlockBecomesSolveLinear) {
  auto r = expand(R"(
class C()
  private x := 0; x' := 0; x'' := 0; y := 0; y' := 0; y'' := 0 end
  implicit x'', y''
    2*x'' + y'' = sin(x);
    x'' - y''*cos(y) = 3
  end
end)");
  ASSERT_TRUE(r->ok) << r->messages();
  const Stmt* s = r->solve("C");
  ASSERT_NE(s, nullptr);
  Env env{{"x", 0.4}, {"y", 1.1}};
  Linear got = evalSolve(*s, env);
  expectClose(got.A[0], 2, "a11");
  expectClose(got.A[1], 1, "a12");
  expectClose(got.A[2], 1, "a21");
  expectClose(got.A[3], -std::cos(1.1), "a22");
  expectClose(got.b[0], -std::sin(0.4), "b1");
  expectClose(got.b[1], -3, "b2");
}

// ---- errors (Appendix B, EXT) with their positions

TEST(SymExpandErrors, NonDifferentiableOperatorIsNamed) {
  auto r = expand("class C()\n  private x := 1; y := 0 end\n  y = partial(floor(x) + x, x)\nend\n");
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::CannotDifferentiate);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_EQ(d->message, "cannot differentiate floor(x)");
  EXPECT_EQ(r->file.slice(d->range), "floor(x)");
  EXPECT_EQ(r->file.lineCol(d->range.begin).line, 3u);
  // Independent of the variable: no error, the term vanishes.
  auto ok = expand("class C(k)\n  private x := 1; y := 0 end\n  y = partial(floor(k)*x, x)\nend\n");
  EXPECT_TRUE(ok->ok) << ok->messages();
}

TEST(SymExpandErrors, CoordinateWithoutTwoPrimes) {
  auto r = expand(
      "class C()\n  private a := 0; a' := 0; L := 0 end\n  L = a'^2;\n  lagrange L over a\nend\n");
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::BadCoordinate);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_NE(d->message.find("a'' is not declared"), std::string::npos) << d->message;
  EXPECT_EQ(r->file.slice(d->range), "a");
  EXPECT_EQ(r->file.lineCol(d->range.begin).line, 4u);
}

TEST(SymExpandErrors, MoreUnknownsThanEquations) {
  auto r = expand(
      "class C()\n  private x := 0; y := 0 end\n  implicit x, y\n    x + y = 1\n  end\nend\n");
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::UnknownsEquationsMismatch);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_EQ(d->message, "2 unknowns but 1 equation");
  EXPECT_EQ(r->file.lineCol(d->range.begin).line, 3u);
}

TEST(SymExpandErrors, NonLinearEquationNamesEquationAndUnknown) {
  auto r = expand(
      "class C()\n  private x := 0; y := 0 end\n  implicit x, y\n    x + y = 1;\n"
      "    x*y = 2\n  end\nend\n");
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::NotLinear);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_EQ(d->message, "equation 2 is not linear in x");
  EXPECT_EQ(r->file.slice(d->range), "x*y = 2");
  EXPECT_EQ(r->file.lineCol(d->range.begin).line, 5u);
}

TEST(SymExpandErrors, DefinitionCycle) {
  auto r = expand(
      "class C()\n  private x := 0; u := 0; w := 0; y := 0 end\n  u = w + x;\n  w = 2*u;\n"
      "  y = partial(u, x)\nend\n");
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::DefinitionCycle);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_EQ(d->message, "definition cycle through u");
  EXPECT_EQ(r->file.lineCol(d->range.begin).line, 3u);
  ASSERT_EQ(d->notes.size(), 2u);
}

TEST(SymExpandErrors, TimeDerivativeUnknown) {
  auto r = expand(
      "class C()\n  private x := 0; y := 0; z := 0 end\n  if x > 0 y = 1 else y = 2 end;\n"
      "  z = ddt(y*x)\nend\n");
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::TimeDerivativeUnknown);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_EQ(d->message,
            "time derivative of y unknown: y' is not declared, but y is assigned continuously");
  EXPECT_EQ(r->file.lineCol(d->range.begin).line, 4u);
  // x changes only discretely (never continuously): a constant, so ddt(x) = 0.
  auto ok = expand("class C()\n  private x := 0; z := 0 end\n  z = ddt(3*x)\nend\n");
  EXPECT_TRUE(ok->ok) << ok->messages();
}

TEST(SymExpandErrors, FieldOfAnotherObjectInDdt) {
  auto r = expand("class C(o)\n  private x := 0; x' := 1; z := 0 end\n  z = ddt(o.v * x)\nend\n");
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::TimeDerivativeUnknown);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_EQ(r->file.slice(d->range), "o.v");
}

TEST(SymExpandErrors, ExpansionThatGrowsWithoutBound) {
  // Each definition differentiates the previous one: the expression doubles at every level.
  std::string text = "class C()\n  private x := 1; y := 0";
  for (int k = 1; k <= 40; ++k) text += "; p" + std::to_string(k) + " := 0";
  text += " end\n  p1 = partial(tan(x)*exp(sin(x))*x^x, x);\n";
  for (int k = 2; k <= 40; ++k) {
    text += "  p" + std::to_string(k) + " = partial(p" + std::to_string(k - 1) + "*p" +
            std::to_string(k - 1) + ", x);\n";
  }
  text += "  y = p40\nend\n";
  sym::ExpandOptions opts;
  opts.maxNodes = 20000;
  auto r = expand(text, opts);
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::ExpansionTooLarge);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_NE(d->message.find("more than 20000 expression nodes"), std::string::npos);
}

TEST(SymExpandErrors, PartialWithRespectToNonField) {
  auto r = expand("class C()\n  private x := 0; y := 0 end\n  y = partial(x, 2*x)\nend\n");
  EXPECT_FALSE(r->ok);
  const Diagnostic* d = r->first(DiagKind::CannotDifferentiate);
  ASSERT_NE(d, nullptr) << r->messages();
  EXPECT_EQ(r->file.slice(d->range), "2*x");
}

TEST(SymExpand, FieldNamedPartialMakesItIndexing) {
  auto r = expand("class C()\n  private partial := [1, 2]; y := 0 end\n  y = partial(1)\nend\n");
  EXPECT_TRUE(r->ok) << r->messages();
  const Expr* y = r->rhs("C", "y");
  ASSERT_NE(y, nullptr);
  EXPECT_EQ(y->kind, ExprKind::Call);
  EXPECT_EQ(y->name.id, "partial");
}

TEST(SymExpand, RiceWristExpansionStaysCompact) {
  std::ifstream in(std::string(ACUMEN_SOURCE_DIR) + "/examples/lagrange_ricewrist.acm");
  std::stringstream ss;
  ss << in.rdbuf();
  auto shared = expand(ss.str());
  ASSERT_TRUE(shared->ok) << shared->messages();
  sym::ExpandOptions plain;
  plain.share = false;
  auto unshared = expand(ss.str(), plain);
  ASSERT_TRUE(unshared->ok) << unshared->messages();
  auto size = [](const Stmt* s) {
    size_t n = 0;
    for (const ExprPtr& e : s->exprs) n += countNodes(*e);
    return n;
  };
  const Stmt* a = shared->solve("RiceWrist");
  const Stmt* b = unshared->solve("RiceWrist");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(a->exprs.size(), 12u);  // 3x3 A and 3 b
  std::cout << "RiceWrist-S: " << size(a) << " AST nodes with let, " << size(b) << " without\n";
  EXPECT_LT(size(a), 150u);     // simplified (issue 15): 78 nodes; 535 before simplification
  EXPECT_LE(size(a), size(b));  // the simplified entries repeat little, so let rarely helps
  // Both forms denote the same numbers.
  Env env{{"m1", 0.5},  {"m2", 0.3}, {"m3", 0.2},  {"I1", 0.02},  {"I2", 0.015},
          {"I3", 0.01}, {"l2", 0.3}, {"l3", 0.25}, {"g", 9.81},   {"t1", 0.7},
          {"t2", -0.4}, {"t3", 1.1}, {"t1'", 0.3}, {"t2'", -1.2}, {"t3'", 0.8}};
  for (size_t k = 0; k < 12; ++k) {
    expectClose(evalExpr(*a->exprs[k], env), evalExpr(*b->exprs[k], env), "entry");
  }
  // The mass matrix is symmetric, as for any Lagrangian with T quadratic in the velocities.
  for (size_t i = 0; i < 3; ++i) {
    for (size_t j = 0; j < i; ++j) {
      expectClose(evalExpr(*a->exprs[i * 3 + j], env), evalExpr(*a->exprs[j * 3 + i], env),
                  "symmetry");
    }
  }
}

TEST(SymExpand, VectorFieldsAreDifferentiatedElementByElement) {
  auto r = expand(R"(
class C()
  private c := [1, 2, 3]; c' := [0, 0, 0]; x := 0.5; x' := 1; p := [0, 0]; e := 0; d := [0, 0] end
  p = [x^2, sin(x)];
  d = partial(p, x);
  e = ddt(dot(c, c) + x*c(1))
end)");
  ASSERT_TRUE(r->ok) << r->messages();
  const Expr* d = r->rhs("C", "d");
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->kind, ExprKind::Vector);
  Env env{{"x", 0.5}, {"x'", 1.0}};
  expectClose(evalExpr(*d->args[0], env), 1.0, "d0");
  expectClose(evalExpr(*d->args[1], env), std::cos(0.5), "d1");
  // ddt(c.c + x c(1)) = 2 c.c' + x' c(1) + x c'(1): element leaves print as c'(1).
  EXPECT_NE(sym::printExpr(*r->rhs("C", "e")).find("c'(1)"), std::string::npos)
      << sym::printExpr(*r->rhs("C", "e"));
}

TEST(SymExpand, VectorEquationCountsOneEquationPerElement) {
  auto r = expand(R"(
class C()
  private x := 0; y := 0 end
  implicit x, y
    [x + y, x - y] = [3, 1]
  end
end)");
  ASSERT_TRUE(r->ok) << r->messages();
  const Stmt* s = r->solve("C");
  ASSERT_NE(s, nullptr);
  Linear got = evalSolve(*s, {});
  EXPECT_EQ(got.A, (std::vector<double>{1, 1, 1, -1}));
  EXPECT_EQ(got.b, (std::vector<double>{-3, -1}));
}
