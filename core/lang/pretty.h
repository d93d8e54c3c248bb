// Pretty-printer: AST -> canonical Acumen text. The output parses back to an equal AST
// (equalProgram). It uses as few parentheses as the precedence table of spec 3.4 allows,
// one statement per line with two-space indentation, ';' between statements, and never
// writes a space between a name and its primes.
#pragma once

#include <string>

#include "core/lang/ast.h"
#include "core/support/diagnostics.h"

namespace acumen {

std::string printProgram(const Program& program);
std::string printClass(const ClassDecl& decl);
// `indent` is the number of spaces before each line of the statement.
std::string printStmt(const Stmt& stmt, int indent = 0);
std::string printExpr(const Expr& expr);

// The program in the syntax of `dialect` (DIALECT-2015 2.2 read both ways; acumen-cli pretty
// --dialect). 2013 -> 2015 adds `#semantics "reference2013"` so the model keeps its meaning, and
// writes `_3D` vectors as shapes with named attributes; 2015 -> 2013 writes the desugared core.
// Every construct the target dialect cannot write is an error in `problems` at its position
// (the text is still returned, with a stand-in there).
std::string printProgramAs(const Program& program, Dialect dialect, Diagnostics& problems);

// A literal (IntLit, FloatLit, StringLit, BoolLit) as both dialects' printers write it: a float
// in its source spelling, else the shortest round-trip form with a decimal point (QUIRK-1).
std::string literalSpelling(const Expr& e);

// A fully parenthesised prefix form for tests and debugging, e.g. "(+ a (* b c))",
// "(neg x)", "(range 0 n)", "(call f a b)", "(field o x')".
std::string dumpExpr(const Expr& expr);

}  // namespace acumen
