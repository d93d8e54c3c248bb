// The canonical simplification of issue 15: each rule on a small case, and the value of the
// simplified form against the original at random points for a family of expressions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/sym/normal.h"
#include "core/sym/present.h"
#include "core/sym/simplify.h"

using namespace acumen;
using namespace acumen::sym;

namespace {

struct Fixture {
  Graph g;
  Simplifier s{g};
  NodeId x = g.symbol(Name{"x", 0});
  NodeId y = g.symbol(Name{"y", 0});
  NodeId a = g.symbol(Name{"a", 0});
  NodeId l = g.symbol(Name{"l", 0});
  NodeId m = g.symbol(Name{"m", 0});
  NodeId k(double v) { return g.constant(v, v == std::nearbyint(v)); }
  NodeId sin(NodeId u) { return g.make(Op::Sin, u); }
  NodeId cos(NodeId u) { return g.make(Op::Cos, u); }
  NodeId sq(NodeId u) { return g.make(Op::Pow, u, g.constant(2, true)); }
  std::string text(NodeId n) { return formatNode(g, s.simplify(n), Notation::Acumen); }
};

}  // namespace

TEST(SymNormal, FoldsCollectsAndCancels) {
  Fixture f;
  Graph& g = f.g;
  // Raw (unsimplified) nodes, as a derivative may leave them.
  EXPECT_EQ(f.text(g.make(Op::Sub, f.x, g.make(Op::Neg, f.x))), "2*x");  // x - -x
  EXPECT_EQ(f.text(g.make(Op::Neg, g.make(Op::Neg, f.x))), "x");
  EXPECT_EQ(f.text(g.make(Op::Mul, f.k(4), g.make(Op::Div, f.m, f.k(4)))), "m");  // 4*(m/4)
  EXPECT_EQ(f.text(g.make(Op::Add, g.make(Op::Mul, f.k(2), f.x), g.make(Op::Mul, f.x, f.k(3)))),
            "5*x");
  // Products of powers merge: x*x*x/x -> x^2.
  NodeId xxx = g.make(Op::Mul, g.make(Op::Mul, f.x, f.x), f.x);
  EXPECT_EQ(f.text(g.make(Op::Div, xxx, f.x)), "x^2");
  // The pendulum: -(l*(m*g)*sin(a)/(m*(l*l))) -> -g*sin(a)/l.
  NodeId gg = g.symbol(Name{"g", 0});
  NodeId num = g.make(Op::Mul, g.make(Op::Mul, f.l, g.make(Op::Mul, f.m, gg)), f.sin(f.a));
  NodeId den = g.make(Op::Mul, f.m, g.make(Op::Mul, f.l, f.l));
  EXPECT_EQ(f.text(g.make(Op::Neg, g.make(Op::Div, num, den))), "-g*sin(a)/l");
  // A quotient of proportional sums is a number.
  NodeId s1 = g.make(Op::Add, f.x, f.y);
  NodeId s2 = g.make(Op::Add, g.make(Op::Mul, f.k(3), f.y), g.make(Op::Mul, f.k(3), f.x));
  EXPECT_EQ(f.text(g.make(Op::Div, s2, s1)), "3");
  // Common content of a denominator cancels: (l*x)/(l*x + l*y) -> x/(x + y).
  NodeId lx = g.make(Op::Mul, f.l, f.x), ly = g.make(Op::Mul, f.l, f.y);
  EXPECT_EQ(f.text(g.make(Op::Div, lx, g.make(Op::Add, lx, ly))), "x/(x + y)");
}

TEST(SymNormal, IdenticallyZeroBecomesZero) {
  Fixture f;
  Graph& g = f.g;
  // (x + y)^2 - x^2 - 2*x*y - y^2
  NodeId e = g.make(Op::Sub, f.sq(g.make(Op::Add, f.x, f.y)), f.sq(f.x));
  e = g.make(Op::Sub, e, g.make(Op::Mul, f.k(2), g.make(Op::Mul, f.x, f.y)));
  e = g.make(Op::Sub, e, f.sq(f.y));
  NodeId r = f.s.simplify(e);
  EXPECT_TRUE(g.isConst(r, 0.0)) << formatNode(g, r, Notation::Acumen);
}

TEST(SymNormal, PythagoreanIdentities) {
  Fixture f;
  Graph& g = f.g;
  NodeId one = f.s.simplify(g.make(Op::Add, f.sq(f.sin(f.a)), f.sq(f.cos(f.a))));
  EXPECT_TRUE(g.isConst(one, 1.0)) << formatNode(g, one, Notation::Acumen);
  // I*cos(b)^2*cos(c)^2 + I*cos(b)^2*sin(c)^2 + I*sin(b)^2 -> I (the RiceWrist's inertias).
  NodeId I = g.symbol(Name{"I", 0}), b = f.x, c = f.y;
  NodeId t1 = g.make(Op::Mul, g.make(Op::Mul, I, f.sq(f.cos(b))), f.sq(f.cos(c)));
  NodeId t2 = g.make(Op::Mul, g.make(Op::Mul, I, f.sq(f.cos(b))), f.sq(f.sin(c)));
  NodeId t3 = g.make(Op::Mul, I, f.sq(f.sin(b)));
  EXPECT_EQ(f.text(g.make(Op::Add, g.make(Op::Add, t1, t2), t3)), "I");
  // 1 - cos^2 -> sin^2 (fewer terms), but x*sin^2 alone stays.
  EXPECT_EQ(f.text(g.make(Op::Sub, f.k(1), f.sq(f.cos(f.a)))), "sin(a)^2");
  EXPECT_EQ(f.text(g.make(Op::Mul, f.x, f.sq(f.sin(f.a)))), "x*sin(a)^2");
  // cosh^2 - sinh^2 = 1
  NodeId h = g.make(Op::Sub, f.sq(g.make(Op::Cosh, f.x)), f.sq(g.make(Op::Sinh, f.x)));
  EXPECT_TRUE(g.isConst(f.s.simplify(h), 1.0));
}

TEST(SymNormal, CanonicalOrderAndSigns) {
  Fixture f;
  Graph& g = f.g;
  NodeId ab = g.make(Op::Add, g.make(Op::Mul, f.y, f.x), f.a);
  NodeId ba = g.make(Op::Add, f.a, g.make(Op::Mul, f.x, f.y));
  EXPECT_EQ(f.s.simplify(ab), f.s.simplify(ba));  // equal expressions, one node
  EXPECT_EQ(f.text(ab), "a + x*y");
  // Odd and even functions take the argument whose first term is positive.
  EXPECT_EQ(f.text(f.sin(g.make(Op::Sub, f.y, f.x))), "-sin(x - y)");
  EXPECT_EQ(f.text(f.cos(g.make(Op::Sub, f.y, f.x))), "cos(x - y)");
  // The content of a sum comes out: l*m + l*x -> l*(m + x); -l*m - l*x -> -l*(m + x).
  NodeId lm = g.make(Op::Mul, f.l, f.m), lx = g.make(Op::Mul, f.l, f.x);
  EXPECT_EQ(f.text(g.make(Op::Add, lm, lx)), "l*(m + x)");
  EXPECT_EQ(f.text(g.make(Op::Neg, g.make(Op::Add, lm, lx))), "-l*(m + x)");
}

TEST(SymNormal, TooLargeExpansionsAreKept) {
  Fixture f;
  Graph& g = f.g;
  // A product of 12 sums of 4 symbols: 4^12 terms expanded, far over the budget.
  NodeId p = g.constant(1, true);
  for (int i = 0; i < 12; ++i) {
    NodeId s = g.symbol(Name{"u" + std::to_string(i), 0});
    for (int j = 0; j < 3; ++j) s = g.make(Op::Add, s, g.symbol(Name{"v" + std::to_string(j), 0}));
    p = g.make(Op::Mul, p, s);
  }
  EXPECT_EQ(f.s.simplify(p), p);
}

// Random expressions over x, y and a, simplified, keep their values to 1e-12 relative.
TEST(SymNormal, SimplifiedValuesMatchTheOriginal) {
  std::mt19937 rng(15);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  for (int round = 0; round < 300; ++round) {
    Fixture f;
    Graph& g = f.g;
    std::vector<NodeId> pool = {f.x, f.y, f.a, f.k(2), f.k(0.5), f.k(-3)};
    for (int step = 0; step < 12; ++step) {
      NodeId u = pool[static_cast<size_t>(pick(static_cast<int>(pool.size())))];
      NodeId v = pool[static_cast<size_t>(pick(static_cast<int>(pool.size())))];
      static const Op ops[] = {Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Neg,
                               Op::Sin, Op::Cos, Op::Pow, Op::Exp};
      Op op = ops[pick(9)];
      NodeId n;
      if (op == Op::Pow) {
        n = g.make(Op::Pow, u, g.constant(pick(4), true));
      } else if (op == Op::Div) {
        n = g.make(Op::Div, u, g.make(Op::Add, g.make(Op::Mul, v, v), f.k(1)));  // no pole
      } else if (opInfo(op).arity == 1) {
        n = g.make(op, u);
      } else {
        n = g.make(op, u, v);
      }
      pool.push_back(n);
    }
    NodeId e = pool.back();
    NodeId s = f.s.simplify(e);
    for (int point = 0; point < 3; ++point) {
      double vx = 0.3 + point * 0.41, vy = -0.7 + point * 0.23, va = 1.1 - point * 0.37;
      auto leaf = [&](NodeId n) { return n == f.x ? vx : n == f.y ? vy : va; };
      double want = g.eval(e, leaf), got = g.eval(s, leaf);
      if (!std::isfinite(want) || std::fabs(want) > 1e12) continue;
      EXPECT_NEAR(got, want, 1e-12 * std::max(1.0, std::fabs(want)))
          << formatNode(g, e, Notation::Acumen) << "\n -> " << formatNode(g, s, Notation::Acumen);
    }
  }
}

TEST(SymPresent, LatexNamesAndFormulas) {
  EXPECT_EQ(latexName(Name{"theta1", 2}), "\\ddot{\\theta}_{1}");
  EXPECT_EQ(latexName(Name{"omega", 0}), "\\omega");
  EXPECT_EQ(latexName(Name{"m_1", 0}), "m_{1}");
  EXPECT_EQ(latexName(Name{"t1", 1}), "\\dot{t}_{1}");
  EXPECT_EQ(latexName(Name{"Lx", 0}), "\\mathrm{Lx}");
  EXPECT_EQ(latexName(Name{"v", 0}, 2), "v_{2}");
  Fixture f;
  Graph& g = f.g;
  NodeId e = g.make(Op::Div, f.sq(f.sin(f.a)), g.make(Op::Add, f.l, f.m));
  EXPECT_EQ(formatNode(g, e, Notation::Latex), "\\frac{\\sin^{2}(a)}{l + m}");
  // Acumen notation: unary minus binds tighter than ^ (QUIRK-3), so -(x^2) keeps its
  // parentheses; a right operand of - that is a sum too.
  EXPECT_EQ(formatNode(g, g.make(Op::Neg, f.sq(f.x)), Notation::Acumen), "-(x^2)");
  NodeId d = g.make(Op::Sub, f.x, g.make(Op::Sub, f.y, f.a));
  EXPECT_EQ(formatNode(g, d, Notation::Acumen), "x - (y - a)");
}
