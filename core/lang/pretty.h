// Pretty-printer: AST -> canonical Acumen text. The output parses back to an equal AST
// (equalProgram). It uses as few parentheses as the precedence table of spec 3.4 allows,
// one statement per line with two-space indentation, ';' between statements, and never
// writes a space between a name and its primes.
#pragma once

#include <string>

#include "core/lang/ast.h"

namespace acumen {

std::string printProgram(const Program& program);
std::string printClass(const ClassDecl& decl);
// `indent` is the number of spaces before each line of the statement.
std::string printStmt(const Stmt& stmt, int indent = 0);
std::string printExpr(const Expr& expr);

// A fully parenthesised prefix form for tests and debugging, e.g. "(+ a (* b c))",
// "(neg x)", "(range 0 n)", "(call f a b)", "(field o x')".
std::string dumpExpr(const Expr& expr);

}  // namespace acumen
