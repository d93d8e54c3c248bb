// The abstract syntax tree: the parser's output product (spec section 3, EXT 14.3).
//
// Nodes are "fat": one struct per category (Expr, Stmt) with a kind tag, a source range and
// a list of children, so that generic passes (pretty-printer, structural equality, cloning,
// resolution) walk them without a visitor per kind. The parser bounds the nesting depth, so
// recursive passes and the recursive destructor cannot overflow the stack.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/support/source.h"

namespace acumen {

// A variable name: an identifier and its number of primes (x'' is {"x", 2}).
struct Name {
  std::string id;
  int primes = 0;

  std::string str() const { return id + std::string(static_cast<size_t>(primes), '\''); }
  friend bool operator==(const Name&, const Name&) = default;
  friend auto operator<=>(const Name&, const Name&) = default;
};

enum class BinOp : uint8_t {
  Or,
  And,
  BitOr,
  BitAnd,
  Eq,
  Neq,
  Lt,
  Gt,
  Le,
  Ge,
  Shl,
  Shr,
  Add,
  Sub,
  EAdd,
  ESub,  // + - .+ .-
  Mul,
  Div,
  EMul,
  EDiv,
  Mod,  // * / .* ./ %
  Pow,
  EPow,       // ^ .^
  PlusMinus,  // +/-
};
const char* binOpSpelling(BinOp op);

enum class ExprKind : uint8_t {
  IntLit,     // ival
  FloatLit,   // dval (text keeps the spelling for the pretty-printer)
  StringLit,  // text
  BoolLit,    // bval
  Var,        // name
  Call,       // name(args...): call of a built-in, or indexing when name is a field (4.2)
  Vector,     // [args...]
  Interval,   // [args[0] .. args[1]]
  TypeOf,     // type(name.id)
  Field,      // args[0] . name (ParseOptions::pathAccess: then indexed by args[1..])
  Neg,        // - args[0]
  Binary,     // args[0] op args[1]
  Range,      // args[0] : args[1]  or  args[0] : args[1] : args[2]
  Sum,        // sum args[0] for name in args[1] [if args[2]]
  Let,        // let bindings (names[i] = args[i]) in args.back() end
  Create,     // create name.id(args...); text == "dynamic": args[0] is the class expression
  // New in the 2015 dialect (DIALECT-2015 2.2), never produced from a 2013 file:
  HasField,  // args[0] ? name   (Reference 2015 only, 5.4)
};

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

// The small members first, so that no padding is left between them: 144 bytes (a 10^5-entry
// `_3D` literal is 1.5 million of these; issue 17).
struct Expr {
  ExprKind kind;
  BinOp op = BinOp::Add;
  bool bval = false;
  int32_t ival = 0;
  SourceRange range;
  double dval = 0.0;
  Name name;  // Var, Call, TypeOf, Field (the field), Sum (index), Create (class)
  std::vector<ExprPtr> args;
  std::vector<Name> names;  // Let: bound names
  std::string text;         // StringLit contents; FloatLit spelling

  Expr(ExprKind k, SourceRange r) : kind(k), range(r) {}
  ExprPtr clone() const;
};

enum class AssignKind : uint8_t {
  Discrete,    // :=
  Continuous,  // =
  EqT,         // =[t]  (internal: plain continuous write)
  EqI,         // =[i]  (internal: Euler increment)
};

enum class StmtKind : uint8_t {
  Assign,     // exprs[0] (target) kind exprs[1]
  If,         // if exprs[0] body [else elseBody] end
  Switch,     // switch exprs[0] cases end
  For,        // for name = exprs[0] body end
  Create,     // exprs[0] is a Create expression
  Terminate,  // terminate exprs[0]
  Move,       // move exprs[0] exprs[1]
  Implicit,   // EXT: implicit names... equations (exprs pairs: lhs, rhs) end
  Lagrange,   // EXT: lagrange exprs[0] over names... [forces exprs[1..]] [dissipation]
              //      [subject to constraints...]
  // Produced by the symbolic pass (core/sym) from Implicit/Lagrange, never by the parser:
  // solve A u = -b for the unknowns `names` (n of them) in the continuous phase, where
  // exprs[0 .. n*n) are A row-major and exprs[n*n .. n*n+n) are b (spec 14.3).
  SolveLinear,
  // New in the 2015 dialect (DIALECT-2015 2.2); `traditional` ignores both.
  Claim,       // claim exprs[0]  (a statement; ignored by every semantics)
  Hypothesis,  // hypothesis [text] exprs[0]  (hasElse: a name was written; 5.1)
};

struct Stmt;
using StmtPtr = std::unique_ptr<Stmt>;

struct SwitchCase {
  SourceRange range;
  ExprPtr label;  // a literal (IntLit, FloatLit, StringLit, BoolLit); 2015: a Vector of labels
  ExprPtr claim;  // may be null
  std::vector<StmtPtr> body;
};

struct Stmt {
  StmtKind kind;
  SourceRange range;
  AssignKind assign = AssignKind::Continuous;
  Name name;                // For: loop variable
  std::vector<Name> names;  // Implicit: unknowns; Lagrange: coordinates
  std::vector<SourceRange> nameRanges;
  std::vector<ExprPtr> exprs;
  std::vector<StmtPtr> body;      // If: then branch; For: body
  std::vector<StmtPtr> elseBody;  // If
  bool hasElse = false;
  std::vector<SwitchCase> cases;     // Switch
  std::string text;                  // Hypothesis: its name
  ExprPtr dissipation;               // Lagrange: Rayleigh function R (may be null)
  std::vector<ExprPtr> constraints;  // Lagrange: holonomic constraints c_k(q) = 0

  Stmt(StmtKind k, SourceRange r) : kind(k), range(r) {}
  StmtPtr clone() const;
};

struct Param {
  Name name;
  SourceRange range;
};

struct PrivateInit {
  Name name;
  SourceRange range;  // of the whole "name := value"
  SourceRange nameRange;
  ExprPtr value;  // may be a Create expression
};

struct ClassDecl {
  std::string name;
  SourceRange range;      // whole declaration
  SourceRange nameRange;  // the class name
  std::vector<Param> params;
  bool hasPrivate = false;
  std::vector<PrivateInit> privates;
  std::vector<StmtPtr> body;
  // Not written by the user: the `Parameters` model HEAD appends to every 2015 file (1.4), or a
  // model of an #include'd file. The pretty-printer leaves these out.
  bool synthesized = false;
};

// The two dialects (DIALECT-2015 1.5). Both parse to this one AST.
enum class Dialect : uint8_t { Acumen2013, Acumen2015 };

// `#semantics "S"` and `#include "F"` (DIALECT-2015 1.4), in source order.
struct Directive {
  enum Kind : uint8_t { Semantics, Include } kind = Include;
  std::string text;   // the string, without quotes
  SourceRange range;  // the whole directive
};

struct Program {
  std::vector<ClassDecl> classes;
  Dialect dialect = Dialect::Acumen2013;  // of the main file
  std::vector<Directive> directives;      // of the main file
};

// Structural equality, ignoring source ranges and float spellings (used by the
// pretty-printer round-trip tests).
bool equalExpr(const Expr& a, const Expr& b);
bool equalStmt(const Stmt& a, const Stmt& b);
bool equalProgram(const Program& a, const Program& b);

}  // namespace acumen
