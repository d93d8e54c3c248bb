// Every built-in operator, function and constant of spec 6, with its domain rules.
#include <gtest/gtest.h>

#include <cmath>

#include "core/eval/builtins.h"
#include "core/lang/resolve.h"

using namespace acumen;

namespace {
Value I(int v) {
  return Value::integer(v);
}
Value D(double v) {
  return Value::real(v);
}
Value V(std::initializer_list<double> xs) {
  ValueVec v;
  for (double x : xs) v.push_back(D(x));
  return Value::vector(v);
}
Value VI(std::initializer_list<int> xs) {
  ValueVec v;
  for (int x : xs) v.push_back(I(x));
  return Value::vector(v);
}
Value call(const char* f, std::vector<Value> args) {
  return callBuiltin(*findBuiltin(f), args.data(), args.size());
}
#define EXPECT_EVAL_ERROR(expr, text)                                             \
  do {                                                                            \
    try {                                                                         \
      (void)(expr);                                                               \
      ADD_FAILURE() << "no error from " #expr;                                    \
    } catch (const EvalError& e) {                                                \
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what(); \
    }                                                                             \
  } while (0)
}  // namespace

TEST(Builtins, IntegerArithmeticWraps) {
  EXPECT_EQ(binaryOp(BinOp::Add, I(2147483647), I(1)).asInt(), -2147483647 - 1);
  EXPECT_EQ(binaryOp(BinOp::Mul, I(65536), I(65536)).asInt(), 0);
  EXPECT_EQ(binaryOp(BinOp::Sub, I(3), I(5)).asInt(), -2);
  EXPECT_TRUE(binaryOp(BinOp::Add, I(1), D(1)).isDouble());
}

TEST(Builtins, DivisionAndPowerAlwaysDouble) {
  Value q = binaryOp(BinOp::Div, I(4), I(2));
  EXPECT_TRUE(q.isDouble());
  EXPECT_EQ(q.asDouble(), 2.0);
  EXPECT_EQ(binaryOp(BinOp::Div, I(7), I(2)).asDouble(), 3.5);
  EXPECT_EQ(binaryOp(BinOp::Div, I(1), I(0)).asDouble(), INFINITY);
  EXPECT_EQ(binaryOp(BinOp::Pow, I(2), I(3)).asDouble(), 8.0);
  EXPECT_TRUE(std::isnan(binaryOp(BinOp::Pow, D(-8), binaryOp(BinOp::Div, I(1), I(3))).asDouble()));
}

TEST(Builtins, Comparisons) {
  EXPECT_TRUE(binaryOp(BinOp::Lt, I(1), I(2)).asBool());
  EXPECT_TRUE(binaryOp(BinOp::Ge, D(2.0), I(2)).asBool());
  EXPECT_FALSE(binaryOp(BinOp::Eq, I(1), D(1.0)).asBool());  // QUIRK-7
  EXPECT_TRUE(binaryOp(BinOp::Neq, D(NAN), D(NAN)).asBool());
  EXPECT_TRUE(binaryOp(BinOp::Eq, Value::string("a"), Value::string("a")).asBool());
  EXPECT_FALSE(binaryOp(BinOp::Eq, Value::string("a"), I(1)).asBool());  // == never fails
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Lt, Value::string("a"), Value::string("b")), "not defined");
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Lt, Value::boolean(true), I(1)), "not defined");
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Lt, VI({1}), I(1)), "not defined");
}

TEST(Builtins, IntegerOnlyOperators) {
  EXPECT_EQ(binaryOp(BinOp::Mod, I(-7), I(3)).asInt(), -1);
  EXPECT_EQ(binaryOp(BinOp::Mod, I(7), I(3)).asInt(), 1);
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Mod, D(7.0), I(2)), "not defined");  // QUIRK-9
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Mod, I(7), I(0)), "division by zero");
  EXPECT_EQ(binaryOp(BinOp::BitAnd, I(12), I(10)).asInt(), 8);
  EXPECT_EQ(binaryOp(BinOp::BitOr, I(12), I(10)).asInt(), 14);
  EXPECT_EQ(call("xor", {I(12), I(10)}).asInt(), 6);
  EXPECT_EQ(binaryOp(BinOp::Shl, I(1), I(33)).asInt(), 2);   // low 5 bits
  EXPECT_EQ(binaryOp(BinOp::Shr, I(-8), I(1)).asInt(), -4);  // arithmetic
  EXPECT_EQ(binaryOp(BinOp::Shl, I(1), I(31)).asInt(), -2147483647 - 1);
  EXPECT_EVAL_ERROR(binaryOp(BinOp::BitAnd, D(1), I(1)), "not defined");
  EXPECT_EVAL_ERROR(call("xor", {D(1), I(1)}), "xor");
}

TEST(Builtins, UnaryMinusAndAbsKeepKind) {
  EXPECT_TRUE(negate(I(3)).isInt());
  EXPECT_EQ(negate(I(3)).asInt(), -3);
  EXPECT_EQ(negate(D(2.5)).asDouble(), -2.5);
  EXPECT_TRUE(negate(VI({1, -2})) == V({-1, 2}));  // FIX-9
  EXPECT_EVAL_ERROR(negate(Value::string("a")), "not defined");
  EXPECT_TRUE(call("abs", {I(-3)}).isInt());
  EXPECT_EQ(call("abs", {I(-3)}).asInt(), 3);
  EXPECT_EQ(call("abs", {D(-2.5)}).asDouble(), 2.5);
}

TEST(Builtins, MathFunctions) {
  EXPECT_EQ(call("sin", {I(0)}).asDouble(), 0.0);
  EXPECT_EQ(call("cos", {I(0)}).asDouble(), 1.0);
  EXPECT_EQ(call("tan", {D(0)}).asDouble(), 0.0);
  EXPECT_TRUE(std::isnan(call("asin", {I(2)}).asDouble()));
  EXPECT_TRUE(std::isnan(call("acos", {I(2)}).asDouble()));
  EXPECT_NEAR(call("atan", {I(1)}).asDouble(), M_PI / 4, 1e-15);
  EXPECT_EQ(call("sinh", {I(0)}).asDouble(), 0.0);
  EXPECT_EQ(call("cosh", {I(0)}).asDouble(), 1.0);
  EXPECT_EQ(call("tanh", {I(0)}).asDouble(), 0.0);
  EXPECT_NEAR(call("exp", {I(1)}).asDouble(), M_E, 1e-15);
  EXPECT_EQ(call("log", {I(1)}).asDouble(), 0.0);
  EXPECT_EQ(call("log10", {I(1000)}).asDouble(), 3.0);
  EXPECT_EQ(call("sqrt", {I(16)}).asDouble(), 4.0);
  EXPECT_TRUE(std::isnan(call("sqrt", {I(-1)}).asDouble()));
  EXPECT_NEAR(call("cbrt", {I(-27)}).asDouble(), -3.0, 1e-15);
  EXPECT_EQ(call("floor", {D(2.7)}).asDouble(), 2.0);
  EXPECT_TRUE(call("floor", {D(2.7)}).isDouble());
  EXPECT_EQ(call("ceil", {D(2.1)}).asDouble(), 3.0);
  EXPECT_EQ(call("rint", {D(2.5)}).asDouble(), 2.0);  // ties to even
  EXPECT_EQ(call("rint", {D(3.5)}).asDouble(), 4.0);
  EXPECT_EQ(call("signum", {D(-3)}).asDouble(), -1.0);
  EXPECT_EQ(call("signum", {I(0)}).asDouble(), 0.0);
  EXPECT_EQ(call("toDegrees", {D(M_PI)}).asDouble(), 180.0);
  EXPECT_EQ(call("toRadians", {I(180)}).asDouble(), 3.141592653589793);
  EXPECT_NEAR(call("atan2", {I(1), I(-1)}).asDouble(), 3 * M_PI / 4, 1e-15);
  EXPECT_EQ(call("atan2", {D(0.0), I(-1)}).asDouble(), M_PI);  // in (-pi, pi]
  EXPECT_EVAL_ERROR(call("sin", {Value::string("a")}), "sin");
  EXPECT_EVAL_ERROR(call("sin", {I(1), I(2)}), "takes 1 argument");
  EXPECT_EVAL_ERROR(call("atan2", {I(1)}), "takes 2 arguments");
}

TEST(Builtins, RoundQuirk10) {
  Value r = call("round", {D(2.7)});
  EXPECT_TRUE(r.isInt());
  EXPECT_EQ(r.asInt(), 2);
  EXPECT_EQ(call("round", {D(-2.7)}).asInt(), -2);
  EXPECT_EQ(call("round", {D(1e20)}).asInt(), 2147483647);
  EXPECT_EQ(call("round", {D(-1e20)}).asInt(), -2147483647 - 1);
  EXPECT_EQ(call("round", {D(NAN)}).asInt(), 0);
  Value i = call("round", {I(3)});
  EXPECT_TRUE(i.isDouble());
  EXPECT_EQ(i.asDouble(), 3.0);
}

TEST(Builtins, VectorArithmetic) {
  EXPECT_TRUE(binaryOp(BinOp::Add, VI({1, 2}), VI({3, 4})) == V({4, 6}));         // doubles
  EXPECT_TRUE(binaryOp(BinOp::Add, VI({1, 2, 3}), VI({10, 20})) == V({11, 22}));  // QUIRK-8
  EXPECT_TRUE(binaryOp(BinOp::Sub, VI({5, 5}), VI({1, 2})) == V({4, 3}));
  EXPECT_TRUE(binaryOp(BinOp::EMul, VI({2, 3}), VI({4, 5})) == V({8, 15}));
  EXPECT_TRUE(binaryOp(BinOp::EDiv, VI({1, 3}), VI({2, 4})) == V({0.5, 0.75}));
  EXPECT_TRUE(binaryOp(BinOp::EAdd, VI({1}), VI({2})) == V({3}));     // FIX-9
  EXPECT_TRUE(binaryOp(BinOp::ESub, VI({1}), VI({2})) == V({-1}));    // FIX-9
  EXPECT_TRUE(binaryOp(BinOp::EPow, VI({2, 3}), I(2)) == V({4, 9}));  // FIX-9
  EXPECT_TRUE(binaryOp(BinOp::EPow, VI({2, 3}), VI({3, 2})) == V({8, 9}));
  EXPECT_TRUE(binaryOp(BinOp::Add, I(1), VI({1, 2})) == V({2, 3}));
  EXPECT_TRUE(binaryOp(BinOp::Mul, I(2), VI({1, 2})) == V({2, 4}));
  EXPECT_TRUE(binaryOp(BinOp::Mul, VI({1, 2}), D(0.5)) == V({0.5, 1}));
  EXPECT_TRUE(binaryOp(BinOp::Div, VI({1, 2}), I(2)) == V({0.5, 1}));
  EXPECT_TRUE(binaryOp(BinOp::Sub, VI({1, 2}), I(1)) == V({0, 1}));       // FIX-9
  EXPECT_TRUE(binaryOp(BinOp::Sub, I(1), VI({1, 2})) == V({0, -1}));      // FIX-9
  EXPECT_TRUE(binaryOp(BinOp::Div, I(1), VI({2, 4})) == V({0.5, 0.25}));  // FIX-9
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Mul, VI({1}), VI({2})),
                    "not a valid operation on vectors (vector-vector)");
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Pow, VI({1}), I(2)),
                    "not a valid operation on vectors (vector-scalar)");
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Add, Value::vector({VI({1})}), VI({1})),
                    "not defined");  // no matrices
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Add, VI({1}), Value::string("a")), "not defined");
}

TEST(Builtins, VectorFunctions) {
  EXPECT_EQ(call("dot", {VI({1, 2, 3}), VI({4, 5, 6})}).asDouble(), 32.0);
  EXPECT_EQ(call("dot", {VI({1, 2, 3}), VI({4})}).asDouble(), 4.0);  // QUIRK-8
  EXPECT_TRUE(call("cross", {VI({1, 0, 0}), VI({0, 1, 0})}) == V({0, 0, 1}));
  EXPECT_EVAL_ERROR(call("cross", {VI({1, 0}), VI({0, 1})}),
                    "cross product needs two vectors of length 3");
  EXPECT_EQ(call("norm", {VI({3, 4})}).asDouble(), 5.0);
  EXPECT_EQ(call("length", {Value::vector({I(1), Value::string("a"), VI({1})})}).asInt(), 3);
  EXPECT_EQ(call("length", {Value::list({Value::object(1)})}).asInt(), 1);
  EXPECT_EVAL_ERROR(call("length", {I(1)}), "length");
  EXPECT_TRUE(call("floor", {V({1.5, -1.5})}) == V({1, -2}));
  EXPECT_TRUE(call("ceil", {V({1.5, -1.5})}) == V({2, -1}));
  EXPECT_TRUE(call("sqrt", {VI({4, 9})}) == V({2, 3}));  // FIX-9
  EXPECT_TRUE(call("not", {Value::boolean(false)}).asBool());
  EXPECT_EVAL_ERROR(call("not", {I(0)}), "not");
}

TEST(Builtins, RangesAndIndexing) {
  EXPECT_TRUE(rangeValue(I(1), nullptr, I(4)) == VI({1, 2, 3, 4}));
  EXPECT_TRUE(rangeValue(I(4), nullptr, I(1)) == Value::vector({}));
  Value s2 = I(2), sm1 = I(-1), s0 = I(0);
  EXPECT_TRUE(rangeValue(I(1), &s2, I(6)) == VI({1, 3, 5}));
  EXPECT_TRUE(rangeValue(I(5), &sm1, I(1)) == VI({5, 4, 3, 2, 1}));  // FIX-10
  EXPECT_EVAL_ERROR(rangeValue(I(1), &s0, I(3)), "must not be 0");
  EXPECT_EVAL_ERROR(rangeValue(D(1), nullptr, I(3)), "integers");
  Value v = Value::vector({I(1), D(2.5), I(-3)});
  EXPECT_EQ(indexValue(v, I(1)).asDouble(), 2.5);
  EXPECT_EVAL_ERROR(indexValue(v, I(3)), "index 3 out of bounds");
  EXPECT_EVAL_ERROR(indexValue(v, I(-1)), "out of bounds");
  EXPECT_EVAL_ERROR(indexValue(v, D(1.0)), "an index must be an integer");
  EXPECT_EVAL_ERROR(indexValue(I(3), I(0)), "only vectors can be indexed");
  EXPECT_EVAL_ERROR(indexValue(Value::list({}), I(0)), "only vectors can be indexed");
}

TEST(Builtins, Constants) {
  EXPECT_EQ(builtinConstant("pi")->asDouble(), 3.141592653589793);
  EXPECT_TRUE(*builtinConstant("red") == V({1, 0, 0}));
  EXPECT_TRUE(*builtinConstant("green") == V({0, 1, 0}));
  EXPECT_TRUE(*builtinConstant("blue") == V({0, 0, 1}));
  EXPECT_TRUE(*builtinConstant("white") == V({1, 1, 1}));
  EXPECT_TRUE(*builtinConstant("black") == V({0, 0, 0}));
  EXPECT_TRUE(*builtinConstant("yellow") == V({1, 1, 0}));
  EXPECT_TRUE(*builtinConstant("cyan") == V({0, 1, 1}));
  EXPECT_TRUE(*builtinConstant("magenta") == V({1, 0, 1}));
  EXPECT_FALSE(builtinConstant("e").has_value());
}

TEST(Builtins, ResolverKnowsExactlyTheseFunctions) {
  for (const char* f :
       {"not",       "xor",       "atan2", "dot",   "cross", "norm",  "length", "sin",    "cos",
        "tan",       "asin",      "acos",  "atan",  "sinh",  "cosh",  "tanh",   "exp",    "log",
        "log10",     "sqrt",      "cbrt",  "floor", "ceil",  "rint",  "round",  "signum", "abs",
        "toRadians", "toDegrees", "trans", "det",   "inv",   "print", "format"}) {
    EXPECT_TRUE(findBuiltin(f).has_value()) << f;
    EXPECT_TRUE(isKnownFunction(f)) << f;
  }
  EXPECT_FALSE(isKnownFunction("min"));
  EXPECT_FALSE(findBuiltin("max").has_value());
}

// DIALECT-2015 2.7 item 5: HEAD's evalOp on matrices, under the 2015 rules only.
namespace {
Value M(std::initializer_list<std::initializer_list<double>> rows) {
  ValueVec out;
  for (auto r : rows) out.push_back(V(r));
  return Value::vector(out);
}
constexpr OpRules k15 = OpRules::Acumen2015;
}  // namespace

TEST(Builtins, MatrixArithmetic2015) {
  Value a = M({{1, 2}, {3, 4}});
  EXPECT_TRUE(binaryOp(BinOp::Mul, a, a, k15) == M({{7, 10}, {15, 22}}));
  EXPECT_TRUE(binaryOp(BinOp::Add, a, a, k15) == M({{2, 4}, {6, 8}}));
  EXPECT_TRUE(binaryOp(BinOp::Sub, a, a, k15) == M({{0, 0}, {0, 0}}));
  EXPECT_TRUE(binaryOp(BinOp::Mul, I(10), a, k15) == M({{10, 20}, {30, 40}}));
  EXPECT_TRUE(binaryOp(BinOp::Add, I(1), a, k15) == M({{2, 3}, {4, 5}}));
  EXPECT_TRUE(binaryOp(BinOp::Div, a, D(0.5), k15) == M({{2, 4}, {6, 8}}));
  EXPECT_TRUE(binaryOp(BinOp::EPow, a, I(2), k15) == M({{1, 4}, {9, 16}}));
  EXPECT_TRUE(negate(a, k15) == M({{-1, -2}, {-3, -4}}));
  // a plain vector is one row; a one-row product is a plain vector
  EXPECT_TRUE(binaryOp(BinOp::Mul, V({1, 1}), a, k15) == V({4, 6}));
  EXPECT_TRUE(binaryOp(BinOp::Mul, a, M({{1}, {1}}), k15) == M({{3}, {7}}));
  // two plain vectors: the dot product
  EXPECT_TRUE(binaryOp(BinOp::Mul, VI({1, 2, 3}), VI({4, 5, 6}), k15) == D(32));
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Mul, a, V({1, 1}), k15), "not suitable for multiplication");
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Add, a, M({{1, 2, 3}}), k15), "not suitable for +");
  // the 2013 rules have no matrices and no vector product (spec 6.6)
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Mul, a, a), "operator * is not defined");
  EXPECT_EVAL_ERROR(binaryOp(BinOp::Mul, VI({1}), VI({2})), "vector-vector");
}

TEST(Builtins, TransDetInv) {
  EXPECT_TRUE(call("trans", {M({{1, 2, 3}, {4, 5, 6}})}) == M({{1, 4}, {2, 5}, {3, 6}}));
  EXPECT_TRUE(call("trans", {VI({1, 2, 3})}) == M({{1}, {2}, {3}}));  // a column
  EXPECT_TRUE(call("trans", {M({{1}, {2}, {3}})}) == V({1, 2, 3}));   // back to a row
  EXPECT_EQ(call("det", {M({{1, 2}, {3, 4}})}).asDouble(), -2.0);
  // expansion along the first row: 2*(3*1-0*0) - 0 + 1*(1*0-3*0) = 6
  EXPECT_EQ(call("det", {M({{2, 0, 1}, {1, 3, 0}, {0, 0, 1}})}).asDouble(), 6.0);
  EXPECT_TRUE(call("inv", {M({{1, 2}, {3, 4}})}) == M({{-2, 1}, {1.5, -0.5}}));
  Value big = M({{4, 1, 0, 0, 0, 0, 0, 0, 0, 0},
                 {1, 4, 1, 0, 0, 0, 0, 0, 0, 0},
                 {0, 1, 4, 1, 0, 0, 0, 0, 0, 0},
                 {0, 0, 1, 4, 1, 0, 0, 0, 0, 0},
                 {0, 0, 0, 1, 4, 1, 0, 0, 0, 0},
                 {0, 0, 0, 0, 1, 4, 1, 0, 0, 0},
                 {0, 0, 0, 0, 0, 1, 4, 1, 0, 0},
                 {0, 0, 0, 0, 0, 0, 1, 4, 1, 0},
                 {0, 0, 0, 0, 0, 0, 0, 1, 4, 1},
                 {0, 0, 0, 0, 0, 0, 0, 0, 1, 4}});
  // tridiagonal (1, 4, 1): D(n) = 4 D(n-1) - D(n-2), D(1) = 4, D(2) = 15, 56, 209, 780, 2911,
  // 10864, 40545, 151316, D(10) = 564719
  EXPECT_NEAR(call("det", {big}).asDouble(), 564719.0, 1e-6);  // beyond 8x8: LU
  EXPECT_EVAL_ERROR(call("det", {M({{1, 2, 3}, {4, 5, 6}})}), "needs a square matrix");
  EXPECT_EVAL_ERROR(call("inv", {M({{1, 2}, {2, 4}})}), "singular");
  EXPECT_EVAL_ERROR(call("trans", {I(3)}), "needs a matrix or a vector");
}

TEST(Builtins, IndexSlicing2015) {
  Value a = M({{1, 2, 3}, {4, 5, 6}, {7, 8, 9}});
  auto at = [&](std::vector<Value> ks) { return indexPath(a, ks.data(), ks.size()); };
  EXPECT_TRUE(at({I(2), I(1)}) == D(8));
  EXPECT_TRUE(at({VI({0, 1}), VI({0, 1})}) == M({{1, 2}, {4, 5}}));
  EXPECT_TRUE(at({I(1), VI({0, 2})}) == V({4, 6}));
  EXPECT_TRUE(at({VI({0, 2}), I(0)}) == M({{1}, {7}}));  // a column stays a column
  EXPECT_TRUE(at({VI({2, 0})}) == Value::vector({V({7, 8, 9}), V({1, 2, 3})}));
  EXPECT_EVAL_ERROR(at({I(3)}), "out of bounds");
  EXPECT_EVAL_ERROR(at({D(1.0)}), "must be an integer");
}

TEST(Builtins, FormatIsJavasStringFormat) {
  auto fmt = [](const char* f, std::vector<Value> a) { return javaFormat(f, a.data(), a.size()); };
  EXPECT_EQ(fmt("%.2f", {D(0.125)}), "0.13");  // half-up on the decimal digits, like Java
  EXPECT_EQ(fmt("%.1f", {D(-0.01)}), "-0.0");
  EXPECT_EQ(fmt("%.0f", {I(2)}), "2");
  EXPECT_EQ(fmt("%f", {I(3)}), "3.000000");  // integers become doubles
  EXPECT_EQ(fmt("%s", {I(3)}), "3.0");
  EXPECT_EQ(fmt("x=%6.2f|", {D(3.14159)}), "x=  3.14|");
  EXPECT_EQ(fmt("%-6.1f|%06.1f", {D(2.25), D(-2.25)}), "2.3   |-002.3");
  EXPECT_EQ(fmt("%.3e", {D(12345.678)}), "1.235e+04");
  EXPECT_EQ(fmt("%.2g", {D(0.0123)}), "0.012");
  EXPECT_EQ(fmt("%.3g", {D(2.0)}), "2.00");  // Java keeps the zeros
  EXPECT_EQ(fmt("%.2g", {D(123456.0)}), "1.2e+05");
  EXPECT_EQ(fmt("%g", {D(1e-5)}), "1.00000e-05");
  EXPECT_EQ(fmt("%.1f", {D(9.96)}), "10.0");
  EXPECT_EQ(fmt("%s and %S, 100%%", {Value::string("a"), Value::string("b")}), "a and B, 100%");
  EXPECT_EQ(fmt("%f", {D(std::nan(""))}), "NaN");
  EXPECT_EVAL_ERROR(fmt("%d", {I(1)}), "needs an integer");  // FIX-26
  EXPECT_EVAL_ERROR(fmt("%f %f", {D(1)}), "no argument for %f");
  EXPECT_EVAL_ERROR(fmt("%f", {Value::string("a")}), "needs a number");
  EXPECT_TRUE(call("format", {Value::string("%.1f"), D(1.25)}) == Value::string("1.3"));
}

TEST(Builtins, PrintReturnsItsValue) {
  Value v = V({1, 2.5});
  EXPECT_TRUE(call("print", {v}) == v);
  EXPECT_TRUE(call("print", {Value::string("v="), v}) == v);
  Value args[] = {Value::string("v="), v};
  EXPECT_EQ(printText(args, 2), "v=(1.0, 2.5)");
  EXPECT_EQ(printText(args + 1, 1), "(1.0, 2.5)");
  EXPECT_EVAL_ERROR(call("print", {I(1), v}), "is not a valid value name to print");
  EXPECT_EVAL_ERROR(call("print", {}), "takes 1 or 2 arguments");
}
