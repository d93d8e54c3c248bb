// Parser: tokens -> AST (spec section 3, EXT statements of 14.3).
//
// Recursive descent that follows the EBNF of spec 3.1-3.4; the grammar production is written
// above each parse function, and binary operators are driven by one precedence table
// (parser.cpp, kBinaryOps). Errors are reported in panic mode: after a syntax error the parser
// skips to the next ';', 'end' or 'class' that can resume the enclosing construct, so one run
// reports every independent error. The nesting depth is bounded (ParseOptions::maxDepth), so
// no input can overflow the stack, here or in the recursive passes that walk the AST later.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/lang/ast.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

namespace acumen {

// Binding levels of spec 3.4, loosest first (level 1 is `let`). The table that maps operators
// to levels lives in parser.cpp; binaryOpLevel() exposes it to the pretty-printer.
namespace prec {
enum Level : int {
  kLet = 1,
  kOr,
  kAnd,
  kBitOr,
  kBitAnd,
  kEquality,
  kRelational,
  kShift,
  kRange,  // ':' does not associate, and its operands are multiplicative (QUIRK-5)
  kAdditive,
  kMultiplicative,
  kPower,      // left-associative (QUIRK-4)
  kPlusMinus,  // m +/- r
  kUnary,      // prefix '-', binds tighter than '^' (QUIRK-3)
  kPostfix,    // e.f
  kPrimary,
};
}  // namespace prec

// The level of a binary operator (prec::kOr .. prec::kPlusMinus).
int binaryOpLevel(BinOp op);

struct ParseOptions {
  bool ext = true;          // EXT (spec 14.3): implicit/lagrange statements, 4 reserved words
  bool strict2013 = false;  // turn FIX-1 and FIX-2 off: their warnings become errors
  // Bound on the nesting of the tree: nested parentheses, vectors, calls, statements and the
  // length of left-deep operator chains all count. Exceeding it is an error
  // ("expression nested too deeply"); the tree depth stays below about twice this value.
  unsigned maxDepth = 1000;
  // After this many syntax errors the parser stops ("too many errors; stopping here"), and so
  // does the lexer after this many lexical errors.
  unsigned maxErrors = 100;
  // Expressions read from outside any class (sweep measures, core/sim/sweep.h): field access
  // chains `a.b.c` and indexing after a field `a.p(0)` (a Field node with the indices after
  // args[0]). Never set for programs: 2013 rejects both (3.4).
  bool pathAccess = false;
  // #include (DIALECT-2015 1.4): follow the directives of the main file (and of included
  // files). A file is looked up in `stdlibDir` first (HEAD: the folder `stdlib` of the working
  // directory), then in the folder of the including file.
  bool followIncludes = true;
  std::string stdlibDir = "stdlib";
};

struct ParseResult {
  Program program;    // every class that could be parsed, possibly partial after errors
  size_t errors = 0;  // lexical + syntax errors reported by this parse
  size_t warnings = 0;
  bool ok() const { return errors == 0; }
};

// THE entry point for a source file of either dialect (DIALECT-2015 1.5): decides the dialect by
// the file's first definition, lexes and parses it with that dialect's grammar, desugars a 2015
// file to the same core AST (DIALECT-2015 2.2), and follows its #include directives (their
// models come first; FIX-17: a missing file or a cycle is an error at the #include). A 2015
// program also gets the empty `Parameters` model HEAD appends (1.4). Diagnostics are appended
// to `diags` (ranges are offsets into file.text(); the models of an included file carry the
// range of their #include line).
ParseResult parseProgram(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts = {});

// What the first tokens of a file say, without parsing it: its dialect and its directives
// (cheap; the CLI and the IDE use it to choose the semantics before compiling).
struct FileHeader {
  Dialect dialect = Dialect::Acumen2015;
  std::vector<Directive> directives;
};
FileHeader readFileHeader(const SourceFile& file);

// #semantics "S" (DIALECT-2015 1.4): our semantics id for S, taking the longest known name that
// is a prefix of S. Returns "" and sets *error ("Unrecognized semantics string: S" or "semantics
// ... not available") when there is none.
std::string semanticsIdForDirective(std::string_view s, std::string* error);

// FIX-19: the semantics a run of this file uses when no --semantics (or menu choice) is given:
// the #semantics directive, else the default of the dialect ("traditional" for 2013 files,
// "reference-2015" for 2015 files). `directive` is set when the directive chose it.
std::string defaultSemanticsId(const FileHeader& header, std::string* error = nullptr,
                               const Directive** directive = nullptr);

// Parses text that must be exactly one expression (Expr of spec 3.4). Returns nullptr when
// there was an error. Used by tests and tools (e.g. the symbolic stage's test fixtures).
ExprPtr parseExpression(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts = {});

}  // namespace acumen
