// Built-in operators, functions and constants (spec section 6), each evaluated in one place.
// Domain errors throw EvalError; the interpreter attaches the source position, the object and
// the simulated time before it becomes a Diagnostic (never thrown past the engine's API).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/eval/value.h"
#include "core/lang/ast.h"
#include "core/lang/functions.h"

namespace acumen {

// A run-time error of the model (spec 5.4, Appendix B). `field` names the field concerned when
// there is one.
struct EvalError : std::runtime_error {
  explicit EvalError(const std::string& m, std::string f = {})
      : std::runtime_error(m), field(std::move(f)) {}
  std::string field;
};

// Functions called by name (spec 6, DIALECT-2015 5.3), generated from THE table of
// core/lang/functions.h (`and`/`or` are operators, handled by the interpreter because they
// short-circuit).
enum class Builtin : uint8_t {
#define ACUMEN_BUILTIN_ENUM(E, name, lo, hi, d2015) E,
  ACUMEN_BUILTIN_FUNCTIONS(ACUMEN_BUILTIN_ENUM)
#undef ACUMEN_BUILTIN_ENUM
};

std::optional<Builtin> findBuiltin(const std::string& name);
const char* builtinName(Builtin f);
// The number of arguments the function takes; for the variadic `print` and `format` the
// fast paths never see (builtinIsNumeric is false), the most it takes.
int builtinArity(Builtin f);
int builtinMinArity(Builtin f);
// True for the functions that map numbers to a number with no effect (the math functions,
// atan2, abs): the compiled fast paths and kernels may evaluate these on unboxed doubles.
bool builtinIsNumeric(Builtin f);

// Which operator rules apply: the 2013 dialect's (spec 6.6: no matrices, `*` of two vectors is
// an error) or those of HEAD's evalOp, which every semantics uses on a 2015 file
// (DIALECT-2015 2.7 item 5): matrices (vectors of equal-length vectors) with `+`, `-`, `*`
// (matrix product; a one-row result is a plain vector) and scalars, `u * v` of two plain
// vectors as their dot product, unary minus of a matrix. The compiled model says which
// (CompiledModel::rules, from the dialect of the main file).
enum class OpRules : uint8_t { Acumen2013, Acumen2015 };

// Binary operators except && and || (short-circuit) and +/- (removed by the resolver, 4.6).
Value binaryOp(BinOp op, const Value& a, const Value& b, OpRules rules = OpRules::Acumen2013);
// Unary minus: int to int (wrapping), dbl to dbl, vectors element-wise (FIX-9), matrices under
// the 2015 rules.
Value negate(const Value& a, OpRules rules = OpRules::Acumen2013);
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
// v(i, j, ...) as HEAD's evalIndexOp (DIALECT-2015 2.7 item 5): an integer index selects, a
// vector of indices selects each (`v(0:1)`), `m(rows, cols)` with a vector of rows slices a
// matrix (`m(0:1, 2)` keeps the column shape), further indices apply to the result.
Value indexPath(const Value& v, const Value* idx, size_t n);

// The text `print(v)` / `print("label", v)` writes (DIALECT-2015 5.3): the label, then the value
// with vectors in parentheses and doubles as Java's Double.toString. A label that is not a
// string is the EvalError of HEAD. `callBuiltin(Print)` returns the value and writes nothing:
// the interpreter writes this text to its print sink (EngineOptions::print).
std::string printText(const Value* args, size_t n,
                      const std::function<std::string(uint32_t)>& objectName = nullptr);
// `format("...", a, ...)`: Java's String.format with every number converted to a double
// (DIALECT-2015 5.3): flags - + space 0, width, precision, conversions f e E g G s S % n;
// Java's rounding (the shortest digits of the double, rounded half-up). `%d` and `%x` are the
// error "format %d needs an integer" (FIX-26).
std::string javaFormat(const std::string& fmt, const Value* args, size_t n);

// The constants of 6.8; nullopt for other names.
std::optional<Value> builtinConstant(const std::string& name);

// dbl(v) for numbers; EvalError "cannot convert V to a number" otherwise.
double toDouble(const Value& v);

}  // namespace acumen
