// THE table of the built-in functions called by name (spec 6, DIALECT-2015 2.7 item 5 and 5.3):
// one line per function with its name and the numbers of arguments it accepts. The lexer
// (highlighting), the resolver (known names, static arity check) and the evaluator
// (core/eval/builtins.h: the `Builtin` enum and `callBuiltin`) are all generated from it, so a
// function added here is known everywhere at once. The symbolic operators `partial`, `ddt` and
// `dif` are not functions (core/sym removes them before resolution).
#pragma once

#include <cstdint>
#include <string_view>

// X(Enum, "name", minimum arguments, maximum arguments, 1 if only the 2015 dialect has it).
// The 2013 dialect had no matrices, `print` or `format` (spec 6.6); HEAD's evalOp (DIALECT-2015
// 2.7 item 5, 5.3) has them under every semantics.
#define ACUMEN_BUILTIN_FUNCTIONS(X)  \
  X(Not, "not", 1, 1, 0)             \
  X(Xor, "xor", 2, 2, 0)             \
  X(Atan2, "atan2", 2, 2, 0)         \
  X(Dot, "dot", 2, 2, 0)             \
  X(Cross, "cross", 2, 2, 0)         \
  X(Norm, "norm", 1, 1, 0)           \
  X(Length, "length", 1, 1, 0)       \
  X(Sin, "sin", 1, 1, 0)             \
  X(Cos, "cos", 1, 1, 0)             \
  X(Tan, "tan", 1, 1, 0)             \
  X(Asin, "asin", 1, 1, 0)           \
  X(Acos, "acos", 1, 1, 0)           \
  X(Atan, "atan", 1, 1, 0)           \
  X(Sinh, "sinh", 1, 1, 0)           \
  X(Cosh, "cosh", 1, 1, 0)           \
  X(Tanh, "tanh", 1, 1, 0)           \
  X(Exp, "exp", 1, 1, 0)             \
  X(Log, "log", 1, 1, 0)             \
  X(Log10, "log10", 1, 1, 0)         \
  X(Sqrt, "sqrt", 1, 1, 0)           \
  X(Cbrt, "cbrt", 1, 1, 0)           \
  X(Floor, "floor", 1, 1, 0)         \
  X(Ceil, "ceil", 1, 1, 0)           \
  X(Rint, "rint", 1, 1, 0)           \
  X(Round, "round", 1, 1, 0)         \
  X(Signum, "signum", 1, 1, 0)       \
  X(Abs, "abs", 1, 1, 0)             \
  X(ToRadians, "toRadians", 1, 1, 0) \
  X(ToDegrees, "toDegrees", 1, 1, 0) \
  X(Trans, "trans", 1, 1, 1)         \
  X(Det, "det", 1, 1, 1)             \
  X(Inv, "inv", 1, 1, 1)             \
  X(Print, "print", 1, 2, 1)         \
  X(Format, "format", 1, 255, 1)

namespace acumen {

struct FunctionInfo {
  std::string_view name;
  uint8_t minArgs, maxArgs;
  bool only2015;
};

inline constexpr FunctionInfo kFunctionTable[] = {
#define ACUMEN_FUNCTION_INFO(E, name, lo, hi, d2015) {name, lo, hi, d2015 != 0},
    ACUMEN_BUILTIN_FUNCTIONS(ACUMEN_FUNCTION_INFO)
#undef ACUMEN_FUNCTION_INFO
};

// The entry of a built-in function, or nullptr.
inline const FunctionInfo* findFunction(std::string_view name) {
  for (const FunctionInfo& f : kFunctionTable)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace acumen
