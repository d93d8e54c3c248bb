// The printers between the dialects (pretty.h, printProgramAs): the core AST written in the
// syntax of the 2015 dialect (DIALECT-2015 1.6-1.9, the construct map of 2.2 read backwards),
// and the check that a program parsed from a 2015 file has a 2013 spelling.
//
// Binding levels (loose -> tight) of the 2015 grammar, 1.8: let, ||, &&, == <>, relations,
// << >>, ranges, + - .+ .-, * / .* ./ % cross dot, ^ .^, +/-, unary minus, call/index, access.
#include <algorithm>
#include <cmath>
#include <set>

#include "core/lang/parser.h"
#include "core/lang/pretty.h"
#include "core/lang/resolve.h"

namespace acumen {
namespace {

enum Level : int {
  kLet = 1,
  kOr,
  kAnd,
  kEquality,
  kRelational,
  kShift,
  kRange,
  kAdditive,
  kMultiplicative,
  kPower,
  kPlusMinus,
  kUnary,
  kCall,
  kAtom,
};

// DIALECT-2015 1.2: reserved in the 2015 dialect, ordinary names in 2013.
const std::set<std::string>& reserved2015() {
  static const std::set<std::string> words{
      "model",   "initially",  "always",     "if",        "then", "elseif", "else",      "noelse",
      "match",   "with",       "foreach",    "in",        "do",   "create", "terminate", "move",
      "claim",   "hypothesis", "let",        "sum",       "for",  "typeOf", "true",      "false",
      "cross",   "dot",        "zeros",      "ones",      "end",  "init",   "case",      "none",
      "Initial", "Discrete",   "Continuous", "FixedPoint"};
  return words;
}

// Reserved in the 2013 dialect (L 2.3) and ordinary names in 2015.
const std::set<std::string>& reserved2013() {
  static const std::set<std::string> words{
      "class", "private", "switch", "type",      "case", "end",   "else", "if",    "for", "in",
      "let",   "sum",     "create", "terminate", "move", "claim", "true", "false", "none"};
  return words;
}

int level2015(BinOp op) {
  switch (op) {
    case BinOp::Or:
      return kOr;
    case BinOp::And:
      return kAnd;
    case BinOp::Eq:
    case BinOp::Neq:
      return kEquality;
    case BinOp::Lt:
    case BinOp::Gt:
    case BinOp::Le:
    case BinOp::Ge:
      return kRelational;
    case BinOp::Shl:
    case BinOp::Shr:
      return kShift;
    case BinOp::Add:
    case BinOp::Sub:
    case BinOp::EAdd:
    case BinOp::ESub:
      return kAdditive;
    case BinOp::Mul:
    case BinOp::Div:
    case BinOp::EMul:
    case BinOp::EDiv:
    case BinOp::Mod:
      return kMultiplicative;
    case BinOp::Pow:
    case BinOp::EPow:
      return kPower;
    case BinOp::PlusMinus:
      return kPlusMinus;
    case BinOp::BitOr:
    case BinOp::BitAnd:
      return kAnd;  // no spelling (QUIRK-14); reported before printing
  }
  return kOr;
}

bool isNegativeLit(const Expr& e) {
  return (e.kind == ExprKind::IntLit && e.ival < 0) ||
         (e.kind == ExprKind::FloatLit && std::signbit(e.dval));
}

// `(-1) * e`: how the 2015 parser desugars `-e` (Parser.smartMinus); printed back as `-e`.
bool isSmartMinus(const Expr& e) {
  return e.kind == ExprKind::Binary && e.op == BinOp::Mul && e.args[0]->kind == ExprKind::IntLit &&
         e.args[0]->ival == -1 && e.args[0]->text.empty();
}

bool isCrossOrDot(const Expr& e) {
  return e.kind == ExprKind::Call && (e.name.id == "cross" || e.name.id == "dot") &&
         e.args.size() == 2;
}

int levelOf(const Expr& e) {
  switch (e.kind) {
    case ExprKind::Let:
    case ExprKind::Sum:
      return kLet;
    case ExprKind::Binary:
      return isSmartMinus(e) ? kUnary : level2015(e.op);
    case ExprKind::Range:
      return kRange;
    case ExprKind::Neg:
      return kUnary;
    case ExprKind::Call:
      return isCrossOrDot(e) ? kMultiplicative : kCall;
    case ExprKind::Field:
    case ExprKind::HasField:
      return kCall;  // an access; it can be called or indexed but not accessed again
    case ExprKind::IntLit:
    case ExprKind::FloatLit:
      return isNegativeLit(e) ? kUnary : kAtom;
    default:
      return kAtom;
  }
}

bool isString(const Expr& e, std::initializer_list<const char*> any) {
  if (e.kind != ExprKind::StringLit) return false;
  for (const char* s : any)
    if (e.text == s) return true;
  return false;
}

bool isNumber(const Expr& e, double v) {
  return (e.kind == ExprKind::IntLit && e.ival == v) ||
         (e.kind == ExprKind::FloatLit && e.dval == v);
}

class Printer2015 {
 public:
  Printer2015(const SourceFile* file, Diagnostics& problems) : file_(file), problems_(problems) {}
  std::string out;

  void problem(SourceRange r, const std::string& what) {
    problems_.error(DiagKind::Other, r, what + " has no spelling in the 2015 dialect");
  }

  void name(const Name& n, SourceRange r) {
    if (reserved2015().count(n.id)) problem(r, "the name '" + n.id + "' (a reserved word there)");
    out += n.str();
  }

  void expr(const Expr& e, int minLevel) {
    bool paren = levelOf(e) < minLevel;
    if (paren) out += '(';
    bare(e);
    if (paren) out += ')';
  }

  void list(const std::vector<ExprPtr>& args, size_t from = 0) {
    for (size_t i = from; i < args.size(); ++i) {
      if (i > from) out += ", ";
      expr(*args[i], kOr);  // a `let` inside a list is wrapped: its bindings use commas
    }
  }

  // A value with parentheses for vectors (1.8): () and (a, b, ...); a column ((a), (b)).
  void vector(const Expr& e) {
    const auto& a = e.args;
    if (a.size() == 1) {
      problem(e.range, "a vector of one element");
      out += '(';
      expr(*a[0], kOr);
      out += ')';
      return;
    }
    bool column = a.size() >= 2 && std::all_of(a.begin(), a.end(), [](const ExprPtr& x) {
                    return x->kind == ExprKind::Vector && x->args.size() == 1;
                  });
    out += '(';
    for (size_t i = 0; i < a.size(); ++i) {
      if (i) out += ", ";
      if (column) {
        out += '(';
        expr(*a[i]->args[0], kOr);
        out += ')';
      } else {
        expr(*a[i], kOr);
      }
    }
    out += ')';
  }

  void bare(const Expr& e) {
    switch (e.kind) {
      case ExprKind::IntLit:
      case ExprKind::FloatLit:
      case ExprKind::StringLit:
      case ExprKind::BoolLit:
        out += literalSpelling(e);  // the same spellings in both dialects
        break;
      case ExprKind::Var:
        name(e.name, e.range);
        break;
      case ExprKind::Call:
        if (e.name.id == kIndexCall) {
          expr(*e.args[0], kCall);
          out += '(';
          list(e.args, 1);
          out += ')';
        } else if (e.text == kDerivativeNotation) {  // (e)' and (e)'[v] (6.1)
          out += '(';
          expr(*e.args[0], kLet);
          out += ")'";
          if (e.args.size() == 2) {
            out += '[';
            expr(*e.args[1], kLet);
            out += ']';
          }
        } else if (isCrossOrDot(e)) {  // infix keywords (1.2)
          expr(*e.args[0], kMultiplicative);
          out += ' ' + e.name.id + ' ';
          expr(*e.args[1], kPower);
        } else {
          name(e.name, e.range);
          out += '(';
          list(e.args);
          out += ')';
        }
        break;
      case ExprKind::Vector:
        vector(e);
        break;
      case ExprKind::Interval:
        out += '[';
        expr(*e.args[0], kUnary);
        out += " .. ";
        expr(*e.args[1], kUnary);
        out += ']';
        break;
      case ExprKind::TypeOf:
        out += "typeOf(" + e.name.id + ")";
        break;
      case ExprKind::Field:
      case ExprKind::HasField: {
        // Access = Atom ("." | "?") VarName: `a.b.c` is written `(a.b).c`.
        expr(*e.args[0], kAtom);
        out += e.kind == ExprKind::Field ? '.' : '?';
        name(e.name, e.range);
        break;
      }
      case ExprKind::Neg:
        unaryMinus(*e.args[0]);
        break;
      case ExprKind::Binary: {
        if (isSmartMinus(e)) {
          unaryMinus(*e.args[1]);
          break;
        }
        if (e.op == BinOp::BitOr || e.op == BinOp::BitAnd)
          problem(e.range, std::string("the operator '") + binOpSpelling(e.op) + "' (QUIRK-14)");
        int level = level2015(e.op);
        expr(*e.args[0], level);
        out += ' ';
        out += e.op == BinOp::Neq ? "<>" : binOpSpelling(e.op);
        out += ' ';
        expr(*e.args[1], level + 1);  // left-associative: the right operand binds tighter
        break;
      }
      case ExprKind::Range:
        expr(*e.args[0], kAdditive);
        for (size_t i = 1; i < e.args.size(); ++i) {
          out += ':';
          expr(*e.args[i], kMultiplicative);
        }
        break;
      case ExprKind::Sum:
        out += "sum ";
        expr(*e.args[0], kOr);
        out += " for ";
        name(e.name, e.range);
        out += " in ";
        expr(*e.args[1], kOr);
        if (e.args.size() > 2) {
          out += " if ";
          expr(*e.args[2], kOr);
        }
        break;
      case ExprKind::Let:
        out += "let ";
        for (size_t i = 0; i < e.names.size(); ++i) {
          if (i) out += ", ";
          name(e.names[i], e.range);
          out += " = ";
          expr(*e.args[i], kOr);
        }
        out += " in ";
        expr(*e.args.back(), kLet);
        break;
      case ExprKind::Create:
        create(e);
        break;
    }
  }

  // Unary = "-" Call: the operand is a call or tighter; `-3` would be a literal, so `-(3)`.
  void unaryMinus(const Expr& a) {
    out += '-';
    bool paren = levelOf(a) < kCall || a.kind == ExprKind::IntLit || a.kind == ExprKind::FloatLit;
    if (paren) out += '(';
    bare(a);
    if (paren) out += ')';
  }

  void create(const Expr& e) {
    out += "create ";
    size_t from = 0;
    if (e.text == kDynamicCreate && !e.args.empty()) {  // create f.g(args)
      expr(*e.args[0], kCall);
      from = 1;
    } else {
      out += e.name.id;
    }
    out += '(';
    list(e.args, from);
    out += ')';
  }

  // --- _3D and _plot right-hand sides (1.9, 2.5) -------------------------------------------

  // One `_3D` entry (a literal vector whose first element names the kind) as a shape with
  // named attributes; false when the value is not of that form.
  bool shape(const Expr& e) {
    if (e.kind != ExprKind::Vector || e.args.empty() || e.args[0]->kind != ExprKind::StringLit)
      return false;
    const auto& a = e.args;
    const std::string& kind = a[0]->text;
    bool textLike = kind == "Text" || kind == "OBJ";
    bool triangle = kind == "Triangle";
    size_t base = textLike ? 6 : 5;  // the 2013 entry (L 10.3); 2015 adds coordinates and
                                     // transparency (and a Triangle its height)
    // L 10.6: a sixth element "transparent" is the 2015 transparency 0.9 (DIALECT-2015 2.5).
    bool transparent = !textLike && !triangle && a.size() == 6 && isString(*a[5], {"transparent"});
    if (transparent) base = 6;
    if (triangle ? a.size() != 8
                 : (a.size() != base && a.size() != base + 2) ||
                       !(kind == "Box" || kind == "Cylinder" || kind == "Cone" ||
                         kind == "Sphere" || textLike))
      return false;
    out += kind == "OBJ" ? "Obj" : kind;
    auto attr = [&](const char* n, const Expr& v) {
      out += std::string(" ") + n + " = ";
      expr(v, kOr);
    };
    attr("center", *a[1]);
    if (triangle) {
      attr("points", *a[2]);
    } else if ((kind == "Cylinder" || kind == "Cone") && a[2]->kind == ExprKind::Vector &&
               a[2]->args.size() == 2) {
      // The stored order is (radius, length); a literal `size` would be reversed (QUIRK-19).
      attr("radius", *a[2]->args[0]);
      attr("length", *a[2]->args[1]);
    } else {
      attr("size", *a[2]);
    }
    attr("color", *a[3]);
    attr("rotation", *a[4]);
    if (textLike) attr("content", *a[5]);
    if (transparent) out += " transparency = 0.9";
    size_t extra = triangle ? 5 : base;
    if (a.size() >= extra + 2) {
      if (!isString(*a[extra], {"Global", "global"})) attr("coordinates", *a[extra]);
      if (!isNumber(*a[extra + 1], -1.0)) attr("transparency", *a[extra + 1]);
    }
    if (triangle) attr("height", *a[7]);
    return true;
  }

  void threeD(const Expr& v) {
    Printer2015 tmp(file_, problems_);
    bool ok = v.kind == ExprKind::Vector;
    if (ok && !v.args.empty()) {
      if (v.args[0]->kind == ExprKind::StringLit) {
        ok = tmp.shape(v);
      } else {
        for (size_t i = 0; ok && i < v.args.size(); ++i) {
          if (i) tmp.out += ",\n        ";
          ok = tmp.shape(*v.args[i]);
        }
      }
    }
    if (!ok) {
      problem(v.range, "a _3D value that is not a literal list of shapes");
      bare(v);
      return;
    }
    out += '(' + tmp.out + ')';
  }

  void plotList(const Expr& v) {
    bool ok = v.kind == ExprKind::Vector &&
              std::all_of(v.args.begin(), v.args.end(),
                          [](const ExprPtr& x) { return x->kind == ExprKind::StringLit; });
    if (!ok) {
      problem(v.range, "a _plot value that is not a literal list of names");
      bare(v);
      return;
    }
    out += '(';
    for (size_t i = 0; i < v.args.size(); ++i) out += (i ? ", " : "") + v.args[i]->text;
    out += ')';
  }

  // The right side of `target = value` / `target+ = value`.
  void value(const Expr& target, const Expr& v) {
    if (target.kind == ExprKind::Var && target.name.id == "_3D" && target.name.primes == 0)
      threeD(v);
    else if (target.kind == ExprKind::Var && target.name.id == "_plot" && target.name.primes == 0)
      plotList(v);
    else
      expr(v, kLet);
  }

  // --- statements (1.7) ----------------------------------------------------------------------

  void indent(int n) { out.append(static_cast<size_t>(n), ' '); }

  // Actions separated by commas, one per line.
  void actions(const std::vector<StmtPtr>& body, int ind) {
    for (size_t i = 0; i < body.size(); ++i) {
      stmt(*body[i], ind);
      if (i + 1 < body.size()) out += ',';
      out += '\n';
    }
  }

  // An `else` branch or a `foreach` body: one action, or "(" Actions ")" (QUIRK-15).
  void oneOrGroup(const std::vector<StmtPtr>& body, int ind) {
    bool single = body.size() == 1 && !startsWithParen(*body[0]);
    if (single) {
      out += '\n';
      stmt(*body[0], ind + 2);
      return;
    }
    out += " (\n";
    actions(body, ind + 2);
    indent(ind);
    out += ')';
  }

  bool startsWithParen(const Stmt& s) {
    if (s.kind != StmtKind::Assign) return false;
    Diagnostics ignored;
    Printer2015 q(file_, ignored);
    q.expr(*s.exprs[0], kLet);
    return !q.out.empty() && q.out[0] == '(';
  }

  void stmt(const Stmt& s, int ind) {
    indent(ind);
    switch (s.kind) {
      case StmtKind::Assign: {
        expr(*s.exprs[0], kLet);
        static const char* ops[] = {"+ = ", " = ", " =[t] ", " =[i] "};
        out += ops[static_cast<int>(s.assign)];
        value(*s.exprs[0], *s.exprs[1]);
        break;
      }
      case StmtKind::If:
        ifChain(s, ind);
        break;
      case StmtKind::Switch:
        out += "match ";
        expr(*s.exprs[0], kOr);
        out += " with [\n";
        for (size_t i = 0; i < s.cases.size(); ++i) {
          const SwitchCase& c = s.cases[i];
          indent(ind);
          out += i ? "| " : "  ";
          label(*c.label);
          if (c.claim) {
            out += " claim ";
            expr(*c.claim, kOr);
          }
          out += " ->\n";
          actions(c.body, ind + 4);
        }
        indent(ind);
        out += ']';
        break;
      case StmtKind::For:
        out += "foreach ";
        name(s.name, s.range);
        out += " in ";
        expr(*s.exprs[0], kOr);
        out += " do";
        oneOrGroup(s.body, ind);
        break;
      case StmtKind::Create:
        create(*s.exprs[0]);
        break;
      case StmtKind::Terminate:
        out += "terminate ";
        expr(*s.exprs[0], kOr);
        break;
      case StmtKind::Move:
        out += "move ";
        expr(*s.exprs[0], kCall);
        out += ' ';
        expr(*s.exprs[1], kOr);
        break;
      case StmtKind::Claim:
        out += "claim ";
        expr(*s.exprs[0], kOr);
        break;
      case StmtKind::Hypothesis:
        out += "hypothesis ";
        if (s.hasElse) out += '"' + s.text + "\" ";
        expr(*s.exprs[0], kOr);
        break;
      case StmtKind::Implicit:  // EXT (L 14.3), the same words in both dialects
        out += "implicit ";
        for (size_t i = 0; i < s.names.size(); ++i) {
          if (i) out += ", ";
          name(s.names[i], s.range);
        }
        out += '\n';
        for (size_t i = 0; i + 1 < s.exprs.size(); i += 2) {
          indent(ind + 2);
          expr(*s.exprs[i], kLet);
          out += " = ";
          expr(*s.exprs[i + 1], kLet);
          out += i + 3 < s.exprs.size() ? ";\n" : "\n";
        }
        indent(ind);
        out += "end";
        break;
      case StmtKind::Lagrange: {
        // Several coordinates or forces in parentheses: ',' separates actions (parser_impl.h).
        out += "lagrange ";
        expr(*s.exprs[0], kOr);
        out += " over ";
        if (s.names.size() > 1) out += '(';
        for (size_t i = 0; i < s.names.size(); ++i) {
          if (i) out += ", ";
          name(s.names[i], s.range);
        }
        if (s.names.size() > 1) out += ')';
        if (s.exprs.size() > 1) {
          // Always in parentheses: a single force written `(a + b) / c` would otherwise read
          // as a list of one followed by '/'.
          out += " forces (";
          for (size_t i = 1; i < s.exprs.size(); ++i) {
            if (i > 1) out += ", ";
            expr(*s.exprs[i], kOr);
          }
          out += ')';
        }
        if (s.dissipation) {
          out += " dissipation ";
          expr(*s.dissipation, kOr);
        }
        if (!s.constraints.empty()) {
          out += " subject to (";  // always in parentheses, as the forces
          for (size_t i = 0; i < s.constraints.size(); ++i) {
            if (i) out += ", ";
            expr(*s.constraints[i], kOr);
          }
          out += ')';
        }
        break;
      }
      case StmtKind::SolveLinear:  // made by the symbolic pass, never parsed
        problem(s.range, "a solved linear system");
        out += "claim true";
        break;
    }
  }

  // if c then A elseif d then B else E / noelse: an else branch holding one `if` continues the
  // chain.
  void ifChain(const Stmt& s, int ind) {
    out += "if ";
    expr(*s.exprs[0], kOr);
    out += " then\n";
    actions(s.body, ind + 2);
    indent(ind);
    if (!s.hasElse || s.elseBody.empty()) {
      out += "noelse";
    } else if (s.elseBody.size() == 1 && s.elseBody[0]->kind == StmtKind::If) {
      out += "else";
      ifChain(*s.elseBody[0], ind);
      // "elseif": the nested if printed right after "else" reads as "elseif"
    } else {
      out += "else";
      oneOrGroup(s.elseBody, ind);
    }
  }

  void label(const Expr& l) {
    if (l.kind == ExprKind::Vector) {  // a tuple label (2015)
      out += '(';
      for (size_t i = 0; i < l.args.size(); ++i) {
        if (i) out += ", ";
        label(*l.args[i]);
      }
      out += ')';
      return;
    }
    if (l.kind != ExprKind::IntLit && l.kind != ExprKind::FloatLit &&
        l.kind != ExprKind::StringLit && l.kind != ExprKind::BoolLit)
      problem(l.range, "a case label that is not a literal");
    bare(l);
  }

  void model(const ClassDecl& c) {
    out += "model " + c.name + "(";
    for (size_t i = 0; i < c.params.size(); ++i) {
      if (i) out += ", ";
      name(c.params[i].name, c.params[i].range);
    }
    out += ") =\n";
    if (!c.privates.empty()) {
      out += "initially\n";
      for (size_t i = 0; i < c.privates.size(); ++i) {
        const PrivateInit& p = c.privates[i];
        indent(2);
        name(p.name, p.nameRange);
        out += " = ";
        Expr target(ExprKind::Var, p.nameRange);
        target.name = p.name;
        value(target, *p.value);
        out += i + 1 < c.privates.size() ? ",\n" : "\n";
      }
    }
    if (!c.body.empty()) {
      out += "always\n";
      actions(c.body, 2);
    }
  }

 private:
  const SourceFile* file_;
  Diagnostics& problems_;
};

// --- 2015 -> 2013: the constructs the 2013 dialect cannot write ---------------------------

void noSpelling2013(SourceRange r, const std::string& what, Diagnostics& problems) {
  problems.error(DiagKind::Other, r, what + " has no spelling in the 2013 dialect");
}

void check2013(const Expr& e, Diagnostics& p) {
  if (e.kind == ExprKind::HasField) noSpelling2013(e.range, "the field test '?'", p);
  if (e.kind == ExprKind::Create && e.text == kDynamicCreate)
    noSpelling2013(e.range, "'create' of a class read from a field", p);
  if ((e.kind == ExprKind::Var || e.kind == ExprKind::Field) && reserved2013().count(e.name.id))
    noSpelling2013(e.range, "the name '" + e.name.id + "' (a reserved word there)", p);
  if (e.kind == ExprKind::Call && e.name.id == kIndexCall && e.args[0]->kind != ExprKind::Var)
    noSpelling2013(e.range, "indexing the result of an expression", p);
  for (const ExprPtr& a : e.args) check2013(*a, p);
}

void check2013(const std::vector<StmtPtr>& body, Diagnostics& p);

void check2013(const Stmt& s, Diagnostics& p) {
  switch (s.kind) {
    case StmtKind::Claim:
      noSpelling2013(s.range, "the statement 'claim'", p);
      break;
    case StmtKind::Hypothesis:
      noSpelling2013(s.range, "'hypothesis'", p);
      break;
    case StmtKind::Assign: {
      ExprKind k = s.exprs[0]->kind;
      if (k == ExprKind::Call)
        noSpelling2013(s.range, "an assignment to one element of a vector", p);
      else if (k != ExprKind::Var && k != ExprKind::Field)  // DIALECT-2015 6.2 step 5
        p.error(DiagKind::Other, s.exprs[0]->range,
                std::string("an ") +
                    (s.assign == AssignKind::Discrete ? "assignment" : "equation") +
                    " whose left side is not a variable has no spelling in the 2013 dialect "
                    "(its assignments need a variable on the left): write it solved for its "
                    "unknown, or in a block 'implicit u1, ..., un  lhs = rhs; ...  end' that "
                    "names the unknowns (acumen-cli derive shows what the 2015 rule solves for)");
      break;
    }
    default:
      break;
  }
  for (const ExprPtr& e : s.exprs) check2013(*e, p);
  check2013(s.body, p);
  check2013(s.elseBody, p);
  for (const SwitchCase& c : s.cases) {
    if (c.label->kind == ExprKind::Vector) noSpelling2013(c.label->range, "a tuple label", p);
    if (c.claim) check2013(*c.claim, p);
    check2013(c.body, p);
  }
}

void check2013(const std::vector<StmtPtr>& body, Diagnostics& p) {
  for (const StmtPtr& s : body) check2013(*s, p);
}

}  // namespace

std::string printProgramAs(const Program& program, Dialect dialect, Diagnostics& problems) {
  if (dialect == Dialect::Acumen2013) {
    for (const Directive& d : program.directives)
      if (d.kind == Directive::Include)
        problems.error(DiagKind::Other, d.range,
                       "'#include' has no spelling in the 2013 dialect (write the included "
                       "models into the file)");
    for (const ClassDecl& c : program.classes) {
      if (c.synthesized) continue;
      for (const PrivateInit& p : c.privates) check2013(*p.value, problems);
      check2013(c.body, problems);
    }
    return printProgram(program);
  }
  std::string out;
  bool from2013 = program.dialect == Dialect::Acumen2013;
  for (const Directive& d : program.directives)
    out += std::string(d.kind == Directive::Semantics ? "#semantics" : "#include") + " \"" +
           d.text + "\"\n";
  // A 2013 model keeps its meaning: Reference 2013 is `traditional` (DIALECT-2015 1.4).
  if (from2013) out += "#semantics \"reference2013\"\n";
  if (!out.empty()) out += '\n';
  bool first = true;
  for (const ClassDecl& c : program.classes) {
    if (c.synthesized) continue;
    Printer2015 p(nullptr, problems);
    p.model(c);
    out += (first ? "" : "\n") + p.out;
    first = false;
  }
  return out;
}

}  // namespace acumen
