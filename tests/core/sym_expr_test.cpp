// The DAG, its simplification and the derivative rule of every operator, checked against
// central finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/sym/diff.h"
#include "core/sym/expr.h"
#include "core/sym/simplify.h"

using namespace acumen;
using namespace acumen::sym;

namespace {

struct Fixture {
  Graph g;
  NodeId x = g.symbol(Name{"x", 0});
  NodeId y = g.symbol(Name{"y", 0});
  double vx = 0, vy = 0;
  double eval(NodeId n) {
    return g.eval(n, [&](NodeId leaf) { return leaf == x ? vx : leaf == y ? vy : NAN; });
  }
};

}  // namespace

TEST(SymExpr, HashConsingSharesEqualNodes) {
  Fixture f;
  NodeId a = f.g.apply(Op::Sin, f.g.add(f.x, f.y));
  NodeId b = f.g.apply(Op::Sin, f.g.add(f.y, f.x));  // commutative: same canonical node
  EXPECT_EQ(a, b);
  size_t n = f.g.size();
  f.g.apply(Op::Sin, f.g.add(f.x, f.y));
  EXPECT_EQ(f.g.size(), n);
  EXPECT_EQ(f.g.symbol(Name{"x", 0}), f.x);
  EXPECT_NE(f.g.symbol(Name{"x", 1}), f.x);
}

TEST(SymExpr, SimplifierFoldsAndRemovesNeutralElements) {
  Fixture f;
  Graph& g = f.g;
  NodeId one = g.constant(1, true), zero = g.constant(0, true);
  EXPECT_EQ(g.add(f.x, zero), f.x);
  EXPECT_EQ(g.mul(one, f.x), f.x);
  EXPECT_EQ(g.mul(f.x, zero), zero);
  EXPECT_EQ(g.div(f.x, one), f.x);
  EXPECT_EQ(g.pow(f.x, one), f.x);
  EXPECT_EQ(g.neg(g.neg(f.x)), f.x);  // -(-u) -> u
  EXPECT_TRUE(g.isConst(g.sub(f.x, f.x), 0.0));
  NodeId folded = g.mul(g.add(g.constant(2, true), g.constant(3, true)), g.constant(1.5));
  ASSERT_TRUE(g.isConst(folded));
  EXPECT_DOUBLE_EQ(g.node(folded).value, 7.5);
  EXPECT_FALSE(g.node(folded).isInt);
  EXPECT_TRUE(g.node(g.add(g.constant(2, true), g.constant(3, true))).isInt);
  EXPECT_EQ(g.apply(Op::Cos, g.sub(f.y, f.x)), g.apply(Op::Cos, g.sub(f.x, f.y)));
  EXPECT_EQ(g.apply(Op::Sin, g.sub(f.y, f.x)), g.neg(g.apply(Op::Sin, g.sub(f.x, f.y))));
  EXPECT_EQ(g.str(g.mul(g.constant(2, true), g.pow(f.x, g.constant(2, true)))), "2*x^2");
  EXPECT_EQ(g.str(g.neg(g.add(f.x, f.y))), "-(x+y)");
}

TEST(SymExpr, NumberSpellingsReadBackAsTheSameKind) {
  EXPECT_EQ(formatNumber(2, true), "2");
  EXPECT_EQ(formatNumber(2, false), "2.0");
  EXPECT_EQ(formatNumber(1e-5, false), "1.0e-05");
  EXPECT_EQ(formatNumber(0.1, false), "0.1");
}

// Every operator with a rule, at points inside its domain, against a central difference.
TEST(SymExpr, EveryDerivativeRuleMatchesFiniteDifferences) {
  struct Case {
    Op op;
    double x, y;
  };
  const Case cases[] = {
      {Op::Add, 0.7, -1.3},   {Op::Sub, 0.7, -1.3},    {Op::Mul, 0.7, -1.3},
      {Op::Div, 0.7, -1.3},   {Op::Neg, 0.7, 0},       {Op::Pow, 1.7, 0.6},
      {Op::Sin, 0.7, 0},      {Op::Cos, 0.7, 0},       {Op::Tan, 0.7, 0},
      {Op::Asin, 0.4, 0},     {Op::Acos, 0.4, 0},      {Op::Atan, 0.7, 0},
      {Op::Atan2, 0.7, -1.3}, {Op::Sinh, 0.7, 0},      {Op::Cosh, 0.7, 0},
      {Op::Tanh, 0.7, 0},     {Op::Exp, 0.7, 0},       {Op::Log, 0.7, 0},
      {Op::Log10, 0.7, 0},    {Op::Sqrt, 0.7, 0},      {Op::Cbrt, 0.7, 0},
      {Op::Abs, -0.7, 0},     {Op::ToRadians, 0.7, 0}, {Op::ToDegrees, 0.7, 0},
  };
  size_t covered = 0;
  for (const Case& c : cases) {
    Fixture f;
    const OpInfo& info = opInfo(c.op);
    ASSERT_NE(info.diff, nullptr) << info.name;
    NodeId e = info.arity == 1 ? f.g.make(c.op, f.x) : f.g.make(c.op, f.x, f.y);
    for (NodeId var : {f.x, f.y}) {
      if (info.arity == 1 && var == f.y) continue;
      DiffFailure fail;
      NodeId d = partial(f.g, e, var, &fail);
      ASSERT_NE(d, kNoNode) << info.name;
      f.vx = c.x;
      f.vy = c.y;
      double analytic = f.eval(d);
      const double h = 1e-6;
      double& v = var == f.x ? f.vx : f.vy;
      double v0 = v;
      v = v0 + h;
      double up = f.eval(e);
      v = v0 - h;
      double down = f.eval(e);
      double fd = (up - down) / (2 * h);
      EXPECT_NEAR(analytic, fd, 1e-6 * std::max(1.0, std::fabs(fd)))
          << info.name << " d/d" << (var == f.x ? "x" : "y") << ": " << f.g.str(d);
    }
    ++covered;
  }
  // Every operator that has a rule is in the list above.
  size_t withRule = 0;
  for (int i = 0; i < static_cast<int>(Op::Count); ++i) {
    if (opInfo(static_cast<Op>(i)).diff) ++withRule;
  }
  EXPECT_EQ(covered, withRule);
}

TEST(SymExpr, PowerRuleWithConstantAndVariableExponents) {
  Fixture f;
  Graph& g = f.g;
  // x^3: constant exponent gives 3*x^2 (no log, so it holds for negative x too).
  NodeId d = partial(g, g.pow(f.x, g.constant(3, true)), f.x, nullptr);
  EXPECT_EQ(g.str(d), "3*x^2");
  f.vx = -2.0;
  EXPECT_DOUBLE_EQ(f.eval(d), 12.0);
  // x^y with respect to y: x^y*log(x).
  NodeId e = g.pow(f.x, f.y);
  NodeId dy = partial(g, e, f.y, nullptr);
  f.vx = 1.5;
  f.vy = 2.5;
  EXPECT_NEAR(f.eval(dy), std::pow(1.5, 2.5) * std::log(1.5), 1e-14);
}

TEST(SymExpr, SignumHasNoRule) {
  Fixture f;
  NodeId e = partial(f.g, f.g.apply(Op::Abs, f.x), f.x, nullptr);  // signum(x)
  DiffFailure fail;
  EXPECT_EQ(partial(f.g, e, f.x, &fail), kNoNode);
  EXPECT_EQ(f.g.node(fail.node).op, Op::Signum);
  // Independent of the variable: derivative 0 whatever the operator.
  EXPECT_TRUE(f.g.isConst(partial(f.g, e, f.y, &fail), 0.0));
}

TEST(SymExpr, SharedSubexpressionsAreDifferentiatedOnce) {
  // A chain w_k = sin(w_{k-1}) * w_{k-1}: the tree has 2^k leaves, the DAG k nodes per level.
  Fixture f;
  NodeId w = f.x;
  for (int k = 0; k < 40; ++k) w = f.g.mul(f.g.apply(Op::Sin, w), w);
  size_t before = f.g.size();
  NodeId d = partial(f.g, w, f.x, nullptr);
  ASSERT_NE(d, kNoNode);
  EXPECT_LT(f.g.size() - before, 40u * 8);
}

TEST(SymExpr, BudgetStopsGrowthInsteadOfExhaustingMemory) {
  Graph g(2000);
  NodeId x = g.symbol(Name{"x", 0});
  NodeId e = g.mul(g.apply(Op::Tan, x), g.apply(Op::Exp, g.apply(Op::Sin, x)));
  for (int k = 0; k < 60 && !g.overflowed(); ++k) e = partial(g, e, x, nullptr);
  EXPECT_TRUE(g.overflowed());
  EXPECT_LE(g.size(), 2000u);
}

TEST(SymExpr, SubstituteReplacesLeavesAndResimplifies) {
  Fixture f;
  Graph& g = f.g;
  NodeId e = g.add(g.mul(f.x, f.y), g.apply(Op::Cos, f.y));
  NodeId r = substitute(g, e, {{f.x, g.constant(0, true)}});
  EXPECT_EQ(r, g.apply(Op::Cos, f.y));
  EXPECT_EQ(symbolsIn(g, e), (std::vector<NodeId>{f.x, f.y}));
}
