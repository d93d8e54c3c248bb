// Built-in operators, functions and constants (spec section 6), each evaluated in one place.
// Domain errors throw EvalError; the interpreter attaches the source position, the object and
// the simulated time before it becomes a Diagnostic (never thrown past the engine's API).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/eval/value.h"
#include "core/lang/ast.h"

namespace acumen {

// A run-time error of the model (spec 5.4, Appendix B). `field` names the field concerned when
// there is one.
struct EvalError : std::runtime_error {
  explicit EvalError(const std::string& m, std::string f = {})
      : std::runtime_error(m), field(std::move(f)) {}
  std::string field;
};

// Functions of section 6 called by name (`and`/`or` are operators, handled by the interpreter
// because they short-circuit).
enum class Builtin : uint8_t {
  Not,
  Xor,
  Atan2,
  Dot,
  Cross,
  Norm,
  Length,
  Sin,
  Cos,
  Tan,
  Asin,
  Acos,
  Atan,
  Sinh,
  Cosh,
  Tanh,
  Exp,
  Log,
  Log10,
  Sqrt,
  Cbrt,
  Floor,
  Ceil,
  Rint,
  Round,
  Signum,
  Abs,
  ToRadians,
  ToDegrees,
};

std::optional<Builtin> findBuiltin(const std::string& name);
const char* builtinName(Builtin f);
// The number of arguments the function takes.
int builtinArity(Builtin f);

// Binary operators except && and || (short-circuit) and +/- (removed by the resolver, 4.6).
Value binaryOp(BinOp op, const Value& a, const Value& b);
// Unary minus: int to int (wrapping), dbl to dbl, vectors element-wise (FIX-9).
Value negate(const Value& a);
Value callBuiltin(Builtin f, const Value* args, size_t n);
// The one-argument math functions of 6.5 that return a double (not abs, round), on a double.
double mathDouble(Builtin f, double x);
// The same function as a pointer (kernels call it directly); nullptr for the others.
using MathFn = double (*)(double);
MathFn mathFunction(Builtin f);

// a:b and a:s:b (6.7, FIX-10).
Value rangeValue(const Value& a, const Value* step, const Value& b);
// v(i) (6.7): vectors only, integer index in range.
Value indexValue(const Value& v, const Value& i);

// The constants of 6.8; nullopt for other names.
std::optional<Value> builtinConstant(const std::string& name);

// dbl(v) for numbers; EvalError "cannot convert V to a number" otherwise.
double toDouble(const Value& v);

}  // namespace acumen
