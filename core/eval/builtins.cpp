// Built-in operators and functions of spec section 6 with their domain rules, the quirks the
// spec keeps (QUIRK-7/8/9/10) and the recommended fixes FIX-9 (element-wise vector forms) and
// FIX-10 (ranges with a negative step).
#include "core/eval/builtins.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

namespace acumen {

namespace {

std::string describe(const Value& v) {
  std::string s = formatValue(v);
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

[[noreturn]] void notDefined(const char* op, const Value& a, const Value& b) {
  throw EvalError(std::string("operator ") + op + " is not defined for " + valueKindName(a.kind()) +
                  " " + describe(a) + " and " + valueKindName(b.kind()) + " " + describe(b));
}

[[noreturn]] void fnNotDefined(const char* f, const Value& a) {
  throw EvalError(std::string("function ") + f + " is not defined for " + valueKindName(a.kind()) +
                  " " + describe(a));
}

int32_t wrapAdd(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) + static_cast<uint32_t>(b));
}
int32_t wrapSub(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) - static_cast<uint32_t>(b));
}
int32_t wrapMul(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) * static_cast<uint32_t>(b));
}

bool isNumVec(const Value& v) {
  if (!v.isVector()) return false;
  for (const Value& e : v.elems())
    if (!e.isNumber()) return false;
  return true;
}

double scalarDouble(BinOp op, double x, double y) {
  switch (op) {
    case BinOp::Add:
    case BinOp::EAdd:
      return x + y;
    case BinOp::Sub:
    case BinOp::ESub:
      return x - y;
    case BinOp::Mul:
    case BinOp::EMul:
      return x * y;
    case BinOp::Div:
    case BinOp::EDiv:
      return x / y;
    case BinOp::Pow:
    case BinOp::EPow:  // x*x is the correctly rounded square
      return y == 2.0 ? x * x : std::pow(x, y);
    default:
      return 0;
  }
}

// Matrices (DIALECT-2015 2.7 item 5, HEAD's Conversions.isMatrix): a non-empty vector whose
// elements are vectors of the length of the first; a plain vector is a one-row matrix.
bool isMatrix(const Value& v) {
  if (!v.isVector() || v.size() == 0 || !v.elems()[0].isVector()) return false;
  size_t cols = v.elems()[0].size();
  for (const Value& r : v.elems())
    if (!r.isVector() || r.size() != cols) return false;
  return true;
}

using Matrix = std::vector<std::vector<double>>;

Matrix toMatrix(const char* what, const Value& v) {
  Matrix m;
  auto row = [&](const Value& r) {
    std::vector<double> out;
    for (const Value& e : r.elems()) {
      if (!e.isNumber())
        throw EvalError(std::string(what) + " needs a matrix of numbers, not " + describe(v));
      out.push_back(e.asDouble());
    }
    m.push_back(std::move(out));
  };
  if (isMatrix(v)) {
    for (const Value& r : v.elems()) row(r);
  } else if (v.isVector()) {
    row(v);
  } else {
    throw EvalError(std::string(what) + " needs a matrix or a vector, not " + describe(v));
  }
  return m;
}

// HEAD returns a result of one row as a plain vector, every other one as a vector of rows.
Value fromMatrix(const Matrix& m) {
  auto row = [](const std::vector<double>& r) {
    ValueVec out;
    out.reserve(r.size());
    for (double d : r) out.push_back(Value::real(d));
    return Value::vector(std::move(out));
  };
  if (m.size() == 1) return row(m[0]);
  ValueVec rows;
  rows.reserve(m.size());
  for (const auto& r : m) rows.push_back(row(r));
  return Value::vector(std::move(rows));
}

Value matrixProduct(const Value& a, const Value& b) {
  Matrix x = toMatrix("*", a), y = toMatrix("*", b);
  size_t n = x.size(), k = x[0].size(), m = y[0].size();
  if (k != y.size())
    throw EvalError("matrix sizes are not suitable for multiplication (" + std::to_string(n) + "x" +
                    std::to_string(k) + " * " + std::to_string(y.size()) + "x" + std::to_string(m) +
                    ")");
  if (k == 0) throw EvalError("matrix sizes are not suitable for multiplication (no columns)");
  Matrix r(n, std::vector<double>(m));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < m; ++j) {
      double s = x[i][0] * y[0][j];  // HEAD: reduceLeft(_+_) over the products
      for (size_t l = 1; l < k; ++l) s = s + x[i][l] * y[l][j];
      r[i][j] = s;
    }
  return fromMatrix(r);
}

Value matrixSum(BinOp op, const Value& a, const Value& b) {
  Matrix x = toMatrix(binOpSpelling(op), a), y = toMatrix(binOpSpelling(op), b);
  if (x.size() != y.size() || x[0].size() != y[0].size())
    throw EvalError("matrix sizes are not suitable for " + std::string(binOpSpelling(op)) + " (" +
                    std::to_string(x.size()) + "x" + std::to_string(x[0].size()) + " and " +
                    std::to_string(y.size()) + "x" + std::to_string(y[0].size()) + ")");
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = 0; j < x[i].size(); ++j)
      x[i][j] = op == BinOp::Add ? x[i][j] + y[i][j] : x[i][j] - y[i][j];
  return fromMatrix(x);
}

// A vector or matrix with a scalar, element by element at any depth; doubles.
Value scaleOp(BinOp op, const Value& v, double s, bool vectorLeft) {
  ValueVec out;
  out.reserve(v.size());
  for (const Value& e : v.elems()) {
    if (e.isVector())
      out.push_back(scaleOp(op, e, s, vectorLeft));
    else if (e.isNumber())
      out.push_back(Value::real(vectorLeft ? scalarDouble(op, e.asDouble(), s)
                                           : scalarDouble(op, s, e.asDouble())));
    else
      throw EvalError(std::string("operator ") + binOpSpelling(op) + " is not defined for " +
                      valueKindName(e.kind()) + " " + describe(e) + " in a vector");
  }
  return Value::vector(std::move(out));
}

Matrix transpose(const Matrix& m) {
  Matrix t(m[0].size(), std::vector<double>(m.size()));
  for (size_t i = 0; i < m.size(); ++i)
    for (size_t j = 0; j < m[i].size(); ++j) t[j][i] = m[i][j];
  return t;
}

Matrix squareMatrix(const char* f, const Value& v) {
  Matrix m = toMatrix(f, v);
  if (m.size() != m[0].size())
    throw EvalError(std::string(f) + " needs a square matrix, not " + std::to_string(m.size()) +
                    "x" + std::to_string(m[0].size()));
  return m;
}

// Up to this size det and inv use HEAD's Laplace expansion along the first row, so results are
// HEAD's to the last bit; beyond it (where HEAD's n! terms would not finish) LU decomposition.
constexpr size_t kLaplaceLimit = 8;

double determinant(const Matrix& m) {
  size_t n = m.size();
  if (n == 1) return m[0][0];
  if (n > kLaplaceLimit) {  // Gaussian elimination with partial pivoting
    Matrix a = m;
    double d = 1.0;
    for (size_t c = 0; c < n; ++c) {
      size_t p = c;
      for (size_t r = c + 1; r < n; ++r)
        if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
      if (a[p][c] == 0.0) return 0.0;
      if (p != c) {
        std::swap(a[p], a[c]);
        d = -d;
      }
      d *= a[c][c];
      for (size_t r = c + 1; r < n; ++r) {
        double f = a[r][c] / a[c][c];
        for (size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
      }
    }
    return d;
  }
  double sum = 0;
  Matrix smaller(n - 1, std::vector<double>(n - 1));
  for (size_t i = 0; i < n; ++i) {
    for (size_t a = 1; a < n; ++a)
      for (size_t b = 0; b < n; ++b) {
        if (b < i) smaller[a - 1][b] = m[a][b];
        if (b > i) smaller[a - 1][b - 1] = m[a][b];
      }
    double s = i % 2 == 0 ? 1.0 : -1.0;
    sum = sum + s * m[0][i] * determinant(smaller);
  }
  return sum;
}

// HEAD: the transposed cofactor matrix times 1/det.
Matrix inverse(const Matrix& m) {
  size_t n = m.size();
  double det = determinant(m);
  if (det == 0.0 || !std::isfinite(det))
    throw EvalError("inv of a singular matrix (its determinant is " + formatDouble(det) + ")");
  Matrix cof(n, std::vector<double>(n));
  if (n == 1) {
    cof[0][0] = 1.0;
  } else {
    Matrix sub(n - 1, std::vector<double>(n - 1));
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) {
        for (size_t r = 0, rr = 0; r < n; ++r) {
          if (r == i) continue;
          for (size_t c = 0, cc = 0; c < n; ++c) {
            if (c == j) continue;
            sub[rr][cc++] = m[r][c];
          }
          ++rr;
        }
        double sign = ((i % 2 == 0) ? 1 : -1) * ((j % 2 == 0) ? 1 : -1);
        cof[i][j] = sign * determinant(sub);
      }
  }
  Matrix t = transpose(cof);
  double k = 1.0 / det;
  for (auto& r : t)
    for (double& d : r) d = d * k;
  return t;
}

// The element-wise forms of 6.6 and FIX-9. Results are doubles; lengths mismatch truncates to
// the shorter operand (QUIRK-8).
Value vectorOp(BinOp op, const Value& a, const Value& b) {
  const char* spell = binOpSpelling(op);
  bool av = a.isVector(), bv = b.isVector();
  if (av != bv && ((av && isMatrix(a)) || (bv && isMatrix(b))) &&
      (av ? b.isNumber() : a.isNumber()))
    return scaleOp(op, av ? a : b, av ? b.asDouble() : a.asDouble(), av);
  if ((av && !isNumVec(a)) || (bv && !isNumVec(b)) || (!av && !a.isNumber()) ||
      (!bv && !b.isNumber()))
    notDefined(spell, a, b);
  bool allowed = false;
  if (av && bv) {
    allowed = op == BinOp::Add || op == BinOp::Sub || op == BinOp::EAdd || op == BinOp::ESub ||
              op == BinOp::EMul || op == BinOp::EDiv || op == BinOp::EPow;
    if (!allowed)
      throw EvalError(std::string(spell) + " is not a valid operation on vectors (vector-vector)");
    const ValueVec& u = a.elems();
    const ValueVec& v = b.elems();
    size_t n = std::min(u.size(), v.size());
    ValueVec out;
    out.reserve(n);
    for (size_t i = 0; i < n; ++i)
      out.push_back(Value::real(scalarDouble(op, u[i].asDouble(), v[i].asDouble())));
    return Value::vector(std::move(out));
  }
  allowed = op != BinOp::Pow;
  if (!allowed)
    throw EvalError(std::string(spell) + " is not a valid operation on vectors (" +
                    (av ? "vector-scalar" : "scalar-vector") + ")");
  return scaleOp(op, av ? a : b, av ? b.asDouble() : a.asDouble(), av);
}

Value arith(BinOp op, const Value& a, const Value& b) {
  if (a.isInt() && b.isInt()) {
    switch (op) {
      case BinOp::Add:
        return Value::integer(wrapAdd(a.asInt(), b.asInt()));
      case BinOp::Sub:
        return Value::integer(wrapSub(a.asInt(), b.asInt()));
      case BinOp::Mul:
        return Value::integer(wrapMul(a.asInt(), b.asInt()));
      default:
        break;
    }
  }
  if (a.isNumber() && b.isNumber())
    return Value::real(scalarDouble(op, a.asDouble(), b.asDouble()));
  if (a.isVector() || b.isVector()) return vectorOp(op, a, b);
  notDefined(binOpSpelling(op), a, b);
}

Value compare(BinOp op, const Value& a, const Value& b) {
  if (!a.isNumber() || !b.isNumber()) notDefined(binOpSpelling(op), a, b);
  bool r;
  if (a.isInt() && b.isInt()) {
    int32_t x = a.asInt(), y = b.asInt();
    r = op == BinOp::Lt ? x < y : op == BinOp::Gt ? x > y : op == BinOp::Le ? x <= y : x >= y;
  } else {
    double x = a.asDouble(), y = b.asDouble();
    r = op == BinOp::Lt ? x < y : op == BinOp::Gt ? x > y : op == BinOp::Le ? x <= y : x >= y;
  }
  return Value::boolean(r);
}

Value integerOp(BinOp op, const Value& a, const Value& b) {
  if (!a.isInt() || !b.isInt()) notDefined(binOpSpelling(op), a, b);
  int32_t x = a.asInt(), y = b.asInt();
  switch (op) {
    case BinOp::Mod:
      if (y == 0) throw EvalError("division by zero in %");
      if (y == -1) return Value::integer(0);  // INT_MIN % -1 would trap in C++
      return Value::integer(x % y);
    case BinOp::BitAnd:
      return Value::integer(x & y);
    case BinOp::BitOr:
      return Value::integer(x | y);
    case BinOp::Shl:
      return Value::integer(static_cast<int32_t>(static_cast<uint32_t>(x) << (y & 31)));
    case BinOp::Shr:
      return Value::integer(x >> (y & 31));  // arithmetic on two's complement
    default:
      notDefined(binOpSpelling(op), a, b);
  }
}

using UnaryFn = double (*)(double);

double javaSignum(double x) {
  if (std::isnan(x) || x == 0) return x;
  return x > 0 ? 1.0 : -1.0;
}
double toRad(double x) {
  return x / 180.0 * 3.141592653589793;
}
double toDeg(double x) {
  return x * 180.0 / 3.141592653589793;
}
double rintFn(double x) {
  return std::nearbyint(x);
}

UnaryFn mathFn(Builtin f) {
  switch (f) {
    case Builtin::Sin:
      return [](double x) { return std::sin(x); };
    case Builtin::Cos:
      return [](double x) { return std::cos(x); };
    case Builtin::Tan:
      return [](double x) { return std::tan(x); };
    case Builtin::Asin:
      return [](double x) { return std::asin(x); };
    case Builtin::Acos:
      return [](double x) { return std::acos(x); };
    case Builtin::Atan:
      return [](double x) { return std::atan(x); };
    case Builtin::Sinh:
      return [](double x) { return std::sinh(x); };
    case Builtin::Cosh:
      return [](double x) { return std::cosh(x); };
    case Builtin::Tanh:
      return [](double x) { return std::tanh(x); };
    case Builtin::Exp:
      return [](double x) { return std::exp(x); };
    case Builtin::Log:
      return [](double x) { return std::log(x); };
    case Builtin::Log10:
      return [](double x) { return std::log10(x); };
    case Builtin::Sqrt:
      return [](double x) { return std::sqrt(x); };
    case Builtin::Cbrt:
      return [](double x) { return std::cbrt(x); };
    case Builtin::Floor:
      return [](double x) { return std::floor(x); };
    case Builtin::Ceil:
      return [](double x) { return std::ceil(x); };
    case Builtin::Rint:
      return rintFn;
    case Builtin::Signum:
      return javaSignum;
    case Builtin::ToRadians:
      return toRad;
    case Builtin::ToDegrees:
      return toDeg;
    default:
      return nullptr;
  }
}

// round (QUIRK-10) and abs keep their special result kinds on scalars.
Value scalarFn(Builtin f, const Value& a) {
  if (f == Builtin::Abs) {
    if (a.isInt()) return Value::integer(a.asInt() < 0 ? wrapSub(0, a.asInt()) : a.asInt());
    return Value::real(std::fabs(a.asDouble()));
  }
  if (f == Builtin::Round) {
    if (a.isInt()) return Value::real(static_cast<double>(a.asInt()));
    double d = a.asDouble();
    if (std::isnan(d)) return Value::integer(0);
    if (d >= 2147483647.0) return Value::integer(std::numeric_limits<int32_t>::max());
    if (d <= -2147483648.0) return Value::integer(std::numeric_limits<int32_t>::min());
    return Value::integer(static_cast<int32_t>(d));  // truncation toward zero, like Java (int)
  }
  return Value::real(mathFn(f)(a.asDouble()));
}

const struct {
  const char* name;
  Builtin f;
  int minArity, arity;
} kBuiltins[] = {
#define ACUMEN_BUILTIN_ROW(E, name, lo, hi, d2015) {name, Builtin::E, lo, hi},
    ACUMEN_BUILTIN_FUNCTIONS(ACUMEN_BUILTIN_ROW)
#undef ACUMEN_BUILTIN_ROW
};

const ValueVec& numVec(const char* f, const Value& v) {
  if (!isNumVec(v)) fnNotDefined(f, v);
  return v.elems();
}

// dot(u, v), also `u * v` under the 2015 rules: over the shorter length (QUIRK-8).
Value dotValue(const char* name, const Value& a, const Value& b) {
  const ValueVec& u = numVec(name, a);
  const ValueVec& v = numVec(name, b);
  double s = 0.0;
  for (size_t i = 0; i < std::min(u.size(), v.size()); ++i)
    s = s + u[i].asDouble() * v[i].asDouble();
  return Value::real(s);
}

}  // namespace

MathFn mathFunction(Builtin f) {
  return mathFn(f);
}

double mathDouble(Builtin f, double x) {
  UnaryFn fn = mathFn(f);
  return fn ? fn(x) : std::nan("");
}

std::optional<Builtin> findBuiltin(const std::string& name) {
  for (const auto& b : kBuiltins)
    if (name == b.name) return b.f;
  return std::nullopt;
}

const char* builtinName(Builtin f) {
  for (const auto& b : kBuiltins)
    if (b.f == f) return b.name;
  return "?";
}

int builtinArity(Builtin f) {
  for (const auto& b : kBuiltins)
    if (b.f == f) return b.arity;
  return 0;
}

int builtinMinArity(Builtin f) {
  for (const auto& b : kBuiltins)
    if (b.f == f) return b.minArity;
  return 0;
}

bool builtinIsNumeric(Builtin f) {
  return f == Builtin::Atan2 || f == Builtin::Abs || mathFn(f) != nullptr;
}

double toDouble(const Value& v) {
  if (!v.isNumber()) throw EvalError("cannot convert " + describe(v) + " to a number");
  return v.asDouble();
}

Value binaryOp(BinOp op, const Value& a, const Value& b, OpRules rules) {
  if (rules == OpRules::Acumen2015 && a.isVector() && b.isVector()) {
    bool ma = isMatrix(a), mb = isMatrix(b);
    if (op == BinOp::Mul) {
      if (ma || mb) return matrixProduct(a, b);
      return dotValue("*", a, b);
    }
    if ((op == BinOp::Add && (ma || mb)) || (op == BinOp::Sub && ma && mb))
      return matrixSum(op, a, b);
  }
  switch (op) {
    case BinOp::Eq:
      return Value::boolean(a == b);
    case BinOp::Neq:
      return Value::boolean(!(a == b));
    case BinOp::Lt:
    case BinOp::Gt:
    case BinOp::Le:
    case BinOp::Ge:
      return compare(op, a, b);
    case BinOp::Add:
    case BinOp::Sub:
    case BinOp::Mul:
      return arith(op, a, b);
    case BinOp::Div:
    case BinOp::Pow:
      if (a.isNumber() && b.isNumber())
        return Value::real(scalarDouble(op, a.asDouble(), b.asDouble()));
      if (a.isVector() || b.isVector()) {
        // 6.6: v / s is element-wise, s / v is FIX-9; ^ with a vector stays an error.
        return vectorOp(op, a, b);
      }
      notDefined(binOpSpelling(op), a, b);
    case BinOp::EAdd:
    case BinOp::ESub:
    case BinOp::EMul:
    case BinOp::EDiv:
    case BinOp::EPow:
      if (a.isNumber() && b.isNumber())
        return Value::real(scalarDouble(op, a.asDouble(), b.asDouble()));
      return vectorOp(op, a, b);
    case BinOp::Mod:
    case BinOp::BitAnd:
    case BinOp::BitOr:
    case BinOp::Shl:
    case BinOp::Shr:
      return integerOp(op, a, b);
    case BinOp::And:
    case BinOp::Or:
    case BinOp::PlusMinus:
      break;
  }
  notDefined(binOpSpelling(op), a, b);
}

Value negate(const Value& a, OpRules rules) {
  if (a.isInt()) return Value::integer(wrapSub(0, a.asInt()));
  if (a.isDouble()) return Value::real(-a.asDouble());
  if (rules == OpRules::Acumen2015 && isMatrix(a))  // HEAD: -1 * m
    return scaleOp(BinOp::Mul, a, -1.0, true);
  if (isNumVec(a)) {
    ValueVec out;
    for (const Value& e : a.elems()) out.push_back(Value::real(-e.asDouble()));
    return Value::vector(std::move(out));
  }
  throw EvalError(std::string("operator - is not defined for ") + valueKindName(a.kind()) + " " +
                  describe(a));
}

Value callBuiltin(Builtin f, const Value* args, size_t n) {
  int arity = builtinArity(f), least = builtinMinArity(f);
  if (static_cast<int>(n) > arity || static_cast<int>(n) < least)
    throw EvalError(std::string("function ") + builtinName(f) + " takes " +
                    (least == arity ? std::to_string(arity)
                     : arity == 255 ? "at least " + std::to_string(least)
                                    : std::to_string(least) + " or " + std::to_string(arity)) +
                    " argument" + (arity == 1 ? "" : "s") + ", not " + std::to_string(n));
  const char* name = builtinName(f);
  switch (f) {
    case Builtin::Trans: {
      Matrix m = toMatrix(name, args[0]);
      if (m[0].empty()) throw EvalError("trans of an empty matrix");
      return fromMatrix(transpose(m));
    }
    case Builtin::Det:
      return Value::real(determinant(squareMatrix(name, args[0])));
    case Builtin::Inv:
      return fromMatrix(inverse(squareMatrix(name, args[0])));
    case Builtin::Print:
      (void)printText(args, n);  // checks the label; the interpreter writes the text
      return args[n - 1];
    case Builtin::Format:
      if (!args[0].isString())
        throw EvalError("the first argument of format must be a string, not " + describe(args[0]));
      return Value::string(javaFormat(args[0].str(), args + 1, n - 1));
    case Builtin::Not:
      if (!args[0].isBool()) fnNotDefined(name, args[0]);
      return Value::boolean(!args[0].asBool());
    case Builtin::Xor:
      if (!args[0].isInt() || !args[1].isInt())
        throw EvalError("function xor is not defined for " + describe(args[0]) + " and " +
                        describe(args[1]));
      return Value::integer(args[0].asInt() ^ args[1].asInt());
    case Builtin::Atan2:
      if (!args[0].isNumber() || !args[1].isNumber())
        throw EvalError("function atan2 is not defined for " + describe(args[0]) + " and " +
                        describe(args[1]));
      return Value::real(std::atan2(args[0].asDouble(), args[1].asDouble()));
    case Builtin::Dot:
      return dotValue(name, args[0], args[1]);
    case Builtin::Cross: {
      if (!isNumVec(args[0]) || !isNumVec(args[1]) || args[0].size() != 3 || args[1].size() != 3)
        throw EvalError("cross product needs two vectors of length 3");
      const ValueVec& u = args[0].elems();
      const ValueVec& v = args[1].elems();
      double u0 = u[0].asDouble(), u1 = u[1].asDouble(), u2 = u[2].asDouble();
      double v0 = v[0].asDouble(), v1 = v[1].asDouble(), v2 = v[2].asDouble();
      return Value::vector({Value::real(u1 * v2 - u2 * v1), Value::real(u2 * v0 - u0 * v2),
                            Value::real(u0 * v1 - u1 * v0)});
    }
    case Builtin::Norm: {
      const ValueVec& u = numVec(name, args[0]);
      double s = 0.0;
      for (const Value& e : u) s = s + e.asDouble() * e.asDouble();
      return Value::real(std::sqrt(s));
    }
    case Builtin::Length:
      if (!args[0].isVector() && !args[0].isList()) fnNotDefined(name, args[0]);
      return Value::integer(static_cast<int32_t>(args[0].size()));
    default:
      break;
  }
  const Value& a = args[0];
  if (a.isNumber()) return scalarFn(f, a);
  if (isNumVec(a)) {  // floor and ceil (6.6), and FIX-9 for the other math functions
    ValueVec out;
    out.reserve(a.size());
    for (const Value& e : a.elems()) out.push_back(Value::real(scalarFn(f, e).asDouble()));
    return Value::vector(std::move(out));
  }
  fnNotDefined(name, a);
}

Value rangeValue(const Value& a, const Value* step, const Value& b) {
  if (!a.isInt() || !b.isInt() || (step && !step->isInt()))
    throw EvalError("the bounds and step of a range must be integers");
  int64_t lo = a.asInt(), hi = b.asInt(), s = step ? step->asInt() : 1;
  if (s == 0) throw EvalError("the step of a range must not be 0");
  int64_t count = s > 0 ? (hi >= lo ? (hi - lo) / s + 1 : 0) : (lo >= hi ? (lo - hi) / -s + 1 : 0);
  if (count > 10'000'000)
    throw EvalError("range with " + std::to_string(count) + " elements is too large");
  ValueVec out;
  out.reserve(static_cast<size_t>(count));
  for (int64_t k = 0; k < count; ++k)
    out.push_back(Value::integer(static_cast<int32_t>(lo + k * s)));
  return Value::vector(std::move(out));
}

Value indexValue(const Value& v, const Value& i) {
  if (!v.isVector()) throw EvalError("only vectors can be indexed, not " + describe(v));
  if (!i.isInt()) throw EvalError("an index must be an integer, not " + describe(i));
  int32_t k = i.asInt();
  if (k < 0 || static_cast<size_t>(k) >= v.size())
    throw EvalError("index " + std::to_string(k) + " out of bounds for a vector of length " +
                    std::to_string(v.size()));
  return v.elems()[static_cast<size_t>(k)];
}

std::optional<Value> builtinConstant(const std::string& name) {
  auto rgb = [](double r, double g, double b) {
    return Value::vector({Value::real(r), Value::real(g), Value::real(b)});
  };
  if (name == "pi") return Value::real(3.141592653589793);
  if (name == "red") return rgb(1, 0, 0);
  if (name == "green") return rgb(0, 1, 0);
  if (name == "blue") return rgb(0, 0, 1);
  if (name == "white") return rgb(1, 1, 1);
  if (name == "black") return rgb(0, 0, 0);
  if (name == "yellow") return rgb(1, 1, 0);
  if (name == "cyan") return rgb(0, 1, 1);
  if (name == "magenta") return rgb(1, 0, 1);
  return std::nullopt;
}

}  // namespace acumen

namespace acumen {

Value indexPath(const Value& v, const Value* idx, size_t n) {
  if (n == 0) return v;
  if (!v.isVector()) throw EvalError("only vectors can be indexed, not " + describe(v));
  const Value& i = idx[0];
  if (n == 1) {
    if (!i.isVector()) return indexValue(v, i);
    ValueVec out;  // v(is): each index in turn
    out.reserve(i.size());
    for (const Value& k : i.elems()) out.push_back(indexPath(v, &k, 1));
    return Value::vector(std::move(out));
  }
  if (n == 2 && i.isVector()) {  // m(rows, cols): the rows, then the columns of each
    Value cols = idx[1].isVector() ? idx[1] : Value::vector({idx[1]});
    ValueVec out;
    out.reserve(i.size());
    for (const Value& r : i.elems()) out.push_back(indexPath(indexPath(v, &r, 1), &cols, 1));
    return Value::vector(std::move(out));
  }
  return indexPath(indexPath(v, idx, 1), idx + 1, n - 1);
}

namespace {

// Pretty's text of a value as `print` writes it: vectors in parentheses.
std::string printForm(const Value& v, const std::function<std::string(uint32_t)>& objectName) {
  if (v.isVector()) {
    std::string s = "(";
    const ValueVec& e = v.elems();
    for (size_t k = 0; k < e.size(); ++k) {
      if (k) s += ", ";
      s += printForm(e[k], objectName);
    }
    return s + ")";
  }
  return formatValue(v, objectName);
}

// The shortest decimal digits of a finite |d| > 0 that read back as d: |d| = 0.D * 10^point.
struct Digits {
  std::string d;
  int point = 0;
};

Digits shortestDigits(double d) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, std::fabs(d), std::chars_format::scientific);
  std::string s(buf, r.ptr);
  size_t e = s.find('e');
  Digits out;
  for (size_t k = 0; k < e; ++k)
    if (s[k] != '.') out.d += s[k];
  out.point = std::stoi(s.substr(e + 1)) + 1;
  return out;
}

// Keeps the first `keep` digits (keep may be <= 0), rounding half-up on the decimal digits as
// Java's FormattedFloatingDecimal does.
Digits roundDigits(Digits x, int keep) {
  if (keep >= static_cast<int>(x.d.size())) return x;
  if (keep < 0) return {"0", x.point};
  bool up = x.d[static_cast<size_t>(keep)] >= '5';
  x.d.resize(static_cast<size_t>(keep));
  if (up) {
    int k = keep - 1;
    for (; k >= 0; --k) {
      if (x.d[static_cast<size_t>(k)] == '9') {
        x.d[static_cast<size_t>(k)] = '0';
      } else {
        ++x.d[static_cast<size_t>(k)];
        break;
      }
    }
    if (k < 0) {
      x.d.insert(x.d.begin(), '1');
      ++x.point;
    }
  }
  if (x.d.empty()) x.d = "0";
  return x;
}

// |d| in fixed notation with `prec` decimals.
std::string fixedText(double d, int prec) {
  if (d == 0) return prec > 0 ? "0." + std::string(static_cast<size_t>(prec), '0') : "0";
  Digits x = roundDigits(shortestDigits(d), shortestDigits(d).point + prec);
  std::string intPart, frac;
  for (int k = 0; k < x.point; ++k)
    intPart += k < static_cast<int>(x.d.size()) ? x.d[static_cast<size_t>(k)] : '0';
  if (intPart.empty()) intPart = "0";
  for (int k = x.point; k < x.point + prec; ++k)
    frac += (k >= 0 && k < static_cast<int>(x.d.size())) ? x.d[static_cast<size_t>(k)] : '0';
  // digits rounded away to nothing: "0"
  if (x.d == "0") {
    intPart = "0";
    frac = std::string(static_cast<size_t>(prec), '0');
  }
  return prec > 0 ? intPart + "." + frac : intPart;
}

// |d| in scientific notation with `prec` decimals: 1.50e+01.
std::string scientificText(double d, int prec, bool upper) {
  int exp10 = 0;
  std::string mant;
  if (d == 0) {
    mant = "0";
  } else {
    Digits x = roundDigits(shortestDigits(d), prec + 1);
    exp10 = x.point - 1;
    mant = x.d;
  }
  mant.resize(static_cast<size_t>(prec) + 1, '0');
  std::string s = mant.substr(0, 1);
  if (prec > 0) s += "." + mant.substr(1);
  std::string e = std::to_string(std::abs(exp10));
  if (e.size() < 2) e = "0" + e;
  return s + (upper ? "E" : "e") + (exp10 < 0 ? "-" : "+") + e;
}

// Java's %g: `prec` significant digits, scientific when the rounded value is below 1e-4 or
// at least 10^prec.
std::string generalText(double d, int prec, bool upper) {
  if (prec == 0) prec = 1;
  if (d == 0) return fixedText(0, prec - 1);
  Digits x = roundDigits(shortestDigits(d), prec);
  int e = x.point - 1;
  if (e < -4 || e >= prec) return scientificText(d, prec - 1, upper);
  return fixedText(d, prec - 1 - e);
}

[[noreturn]] void formatError(const std::string& m) {
  throw EvalError("format: " + m);
}

}  // namespace

std::string printText(const Value* args, size_t n,
                      const std::function<std::string(uint32_t)>& objectName) {
  if (n == 2 && !args[0].isString())
    throw EvalError(printForm(args[0], objectName) +
                    " is not a valid value name to print. The value name should be a string.");
  std::string label = n == 2 ? args[0].str() : std::string();
  return label + printForm(args[n - 1], objectName);
}

std::string javaFormat(const std::string& fmt, const Value* args, size_t n) {
  std::string out;
  size_t next = 0;
  for (size_t k = 0; k < fmt.size(); ++k) {
    if (fmt[k] != '%') {
      out += fmt[k];
      continue;
    }
    size_t start = k++;
    bool left = false, plus = false, space = false, zero = false;
    for (; k < fmt.size(); ++k) {
      char c = fmt[k];
      if (c == '-')
        left = true;
      else if (c == '+')
        plus = true;
      else if (c == ' ')
        space = true;
      else if (c == '0')
        zero = true;
      else if (c == ',' || c == '(' || c == '#' || c == '<')
        formatError(std::string("the flag '") + c + "' is not supported");
      else
        break;
    }
    int width = -1, prec = -1;
    for (; k < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[k])); ++k)
      width = (width < 0 ? 0 : width) * 10 + (fmt[k] - '0');
    if (k < fmt.size() && fmt[k] == '$') formatError("argument indices (n$) are not supported");
    if (k < fmt.size() && fmt[k] == '.') {
      prec = 0;
      for (++k; k < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[k])); ++k)
        prec = prec * 10 + (fmt[k] - '0');
    }
    if (width > 1000 || prec > 1000) formatError("width or precision above 1000");
    if (k >= fmt.size()) formatError("incomplete conversion at the end of \"" + fmt + "\"");
    char conv = fmt[k];
    std::string spec = fmt.substr(start, k - start + 1);
    if (conv == '%' || conv == 'n') {
      out += conv == '%' ? "%" : "\n";
      continue;
    }
    if (conv == 'd' || conv == 'x' || conv == 'X' || conv == 'o' || conv == 'c')
      formatError(spec +
                  " needs an integer, but format converts every number to a double (FIX-26; "
                  "use %.0f)");
    bool upper = std::isupper(static_cast<unsigned char>(conv)) != 0;
    char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(conv)));
    if (lower != 's' && lower != 'f' && lower != 'e' && lower != 'g')
      formatError("unknown conversion " + spec);
    if (next >= n) formatError("no argument for " + spec);
    const Value& a = args[next++];
    std::string body, sign;
    if (lower == 's') {
      if (a.isString())
        body = a.str();
      else if (a.isNumber())
        body = formatDouble(a.asDouble());
      else if (a.isBool())
        body = a.asBool() ? "true" : "false";
      else
        formatError(spec + " needs a number or a string, not " + describe(a));
      if (prec >= 0 && static_cast<size_t>(prec) < body.size())
        body.resize(static_cast<size_t>(prec));
      if (upper)
        for (char& c : body) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      zero = false;
    } else {
      if (!a.isNumber()) formatError(spec + " needs a number, not " + describe(a));
      double d = a.asDouble();
      if (std::isnan(d)) {
        body = "NaN";
        zero = false;
      } else {
        if (std::signbit(d))
          sign = "-";
        else if (plus)
          sign = "+";
        else if (space)
          sign = " ";
        if (std::isinf(d)) {
          body = "Infinity";
          zero = false;
        } else if (lower == 'f') {
          body = fixedText(d, prec < 0 ? 6 : prec);
        } else if (lower == 'e') {
          body = scientificText(d, prec < 0 ? 6 : prec, upper);
        } else {
          body = generalText(d, prec < 0 ? 6 : prec, upper);
        }
      }
    }
    size_t len = sign.size() + body.size();
    if (width > 0 && len < static_cast<size_t>(width)) {
      size_t pad = static_cast<size_t>(width) - len;
      if (left)
        body += std::string(pad, ' ');
      else if (zero)
        body = std::string(pad, '0') + body;
      else
        sign = std::string(pad, ' ') + sign;
    }
    out += sign + body;
  }
  return out;
}

}  // namespace acumen
