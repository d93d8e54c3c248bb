// Built-in operators and functions of spec section 6 with their domain rules, the quirks the
// spec keeps (QUIRK-7/8/9/10) and the recommended fixes FIX-9 (element-wise vector forms) and
// FIX-10 (ranges with a negative step).
#include "core/eval/builtins.h"

#include <cmath>
#include <limits>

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

// The element-wise forms of 6.6 and FIX-9. Results are doubles; lengths mismatch truncates to
// the shorter operand (QUIRK-8).
Value vectorOp(BinOp op, const Value& a, const Value& b) {
  const char* spell = binOpSpelling(op);
  bool av = a.isVector(), bv = b.isVector();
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
  const ValueVec& u = av ? a.elems() : b.elems();
  double s = av ? b.asDouble() : a.asDouble();
  ValueVec out;
  out.reserve(u.size());
  for (const Value& e : u)
    out.push_back(
        Value::real(av ? scalarDouble(op, e.asDouble(), s) : scalarDouble(op, s, e.asDouble())));
  return Value::vector(std::move(out));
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
  int arity;
} kBuiltins[] = {
    {"not", Builtin::Not, 1},
    {"xor", Builtin::Xor, 2},
    {"atan2", Builtin::Atan2, 2},
    {"dot", Builtin::Dot, 2},
    {"cross", Builtin::Cross, 2},
    {"norm", Builtin::Norm, 1},
    {"length", Builtin::Length, 1},
    {"sin", Builtin::Sin, 1},
    {"cos", Builtin::Cos, 1},
    {"tan", Builtin::Tan, 1},
    {"asin", Builtin::Asin, 1},
    {"acos", Builtin::Acos, 1},
    {"atan", Builtin::Atan, 1},
    {"sinh", Builtin::Sinh, 1},
    {"cosh", Builtin::Cosh, 1},
    {"tanh", Builtin::Tanh, 1},
    {"exp", Builtin::Exp, 1},
    {"log", Builtin::Log, 1},
    {"log10", Builtin::Log10, 1},
    {"sqrt", Builtin::Sqrt, 1},
    {"cbrt", Builtin::Cbrt, 1},
    {"floor", Builtin::Floor, 1},
    {"ceil", Builtin::Ceil, 1},
    {"rint", Builtin::Rint, 1},
    {"round", Builtin::Round, 1},
    {"signum", Builtin::Signum, 1},
    {"abs", Builtin::Abs, 1},
    {"toRadians", Builtin::ToRadians, 1},
    {"toDegrees", Builtin::ToDegrees, 1},
};

const ValueVec& numVec(const char* f, const Value& v) {
  if (!isNumVec(v)) fnNotDefined(f, v);
  return v.elems();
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

double toDouble(const Value& v) {
  if (!v.isNumber()) throw EvalError("cannot convert " + describe(v) + " to a number");
  return v.asDouble();
}

Value binaryOp(BinOp op, const Value& a, const Value& b) {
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

Value negate(const Value& a) {
  if (a.isInt()) return Value::integer(wrapSub(0, a.asInt()));
  if (a.isDouble()) return Value::real(-a.asDouble());
  if (isNumVec(a)) {
    ValueVec out;
    for (const Value& e : a.elems()) out.push_back(Value::real(-e.asDouble()));
    return Value::vector(std::move(out));
  }
  throw EvalError(std::string("operator - is not defined for ") + valueKindName(a.kind()) + " " +
                  describe(a));
}

Value callBuiltin(Builtin f, const Value* args, size_t n) {
  int arity = builtinArity(f);
  if (static_cast<int>(n) != arity)
    throw EvalError(std::string("function ") + builtinName(f) + " takes " + std::to_string(arity) +
                    " argument" + (arity == 1 ? "" : "s") + ", not " + std::to_string(n));
  const char* name = builtinName(f);
  switch (f) {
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
    case Builtin::Dot: {
      const ValueVec& u = numVec(name, args[0]);
      const ValueVec& v = numVec(name, args[1]);
      double s = 0.0;
      for (size_t i = 0; i < std::min(u.size(), v.size()); ++i)
        s = s + u[i].asDouble() * v[i].asDouble();
      return Value::real(s);
    }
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
