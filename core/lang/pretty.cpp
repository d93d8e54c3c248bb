// The canonical printer. Parentheses are decided by binding levels (prec::Level): an operand
// is wrapped when it binds looser than its position requires. A few spots need more care
// than levels give, each commented where it is handled.
#include "core/lang/pretty.h"

#include <charconv>
#include <climits>
#include <cmath>

#include "core/lang/parser.h"
#include "core/lang/resolve.h"

namespace acumen {

namespace {

using namespace prec;

bool isNumericLit(const Expr& e) {
  return e.kind == ExprKind::IntLit || e.kind == ExprKind::FloatLit;
}

bool isNegativeLit(const Expr& e) {
  return (e.kind == ExprKind::IntLit && e.ival < 0) ||
         (e.kind == ExprKind::FloatLit && std::signbit(e.dval));
}

// How tightly the printed form of `e` binds.
int levelOf(const Expr& e) {
  switch (e.kind) {
    case ExprKind::Let:
    case ExprKind::Sum:  // a sum extends as far right as it can, so it is as loose as `let`
      return kLet;
    case ExprKind::Binary:
      return binaryOpLevel(e.op);
    case ExprKind::Range:
      return kRange;
    case ExprKind::Neg:
      return kUnary;
    case ExprKind::Field:
      return kPostfix;
    case ExprKind::IntLit:
    case ExprKind::FloatLit:
      return isNegativeLit(e) ? kUnary : kPrimary;
    default:
      return kPrimary;
  }
}

std::string formatDouble(const Expr& e) {
  if (!e.text.empty()) return e.text;
  double v = e.dval;
  if (std::isnan(v)) return "(0.0 / 0.0)";
  if (std::isinf(v)) return v > 0 ? "1.0e999" : "-1.0e999";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  // QUIRK-1: an exponent is read only after a decimal point, and a float needs its point.
  size_t epos = s.find_first_of("eE");
  std::string mant = epos == std::string::npos ? s : s.substr(0, epos);
  std::string exp = epos == std::string::npos ? "" : s.substr(epos);
  if (mant.find('.') == std::string::npos) mant += ".0";
  if (!exp.empty() && exp.size() > 1 && exp[1] == '+') exp.erase(1, 1);
  return mant + exp;
}

class Printer {
 public:
  std::string out;

  // Prints `e` so that it parses back as one operand of binding level `minLevel`.
  void expr(const Expr& e, int minLevel) {
    bool paren = levelOf(e) < minLevel;
    if (paren) out += '(';
    bare(e);
    if (paren) out += ')';
  }

  void exprList(const std::vector<ExprPtr>& args, size_t from = 0, size_t to = SIZE_MAX) {
    to = std::min(to, args.size());
    for (size_t i = from; i < to; ++i) {
      if (i > from) out += ", ";
      expr(*args[i], kLet);
    }
  }

  void bare(const Expr& e) {
    switch (e.kind) {
      case ExprKind::IntLit:
      case ExprKind::FloatLit:
      case ExprKind::StringLit:
      case ExprKind::BoolLit:
        out += literalSpelling(e);
        break;
      case ExprKind::Var:
        out += e.name.str();
        break;
      case ExprKind::Call:
        if (e.name.id == kIndexCall) {  // indexing an expression (2015, and resolved bodies)
          const Expr& base = *e.args[0];
          bool paren = levelOf(base) < kPrimary || base.kind == ExprKind::Field;
          if (paren) out += '(';
          bare(base);
          out += paren ? ")(" : "(";
          exprList(e.args, 1);
          out += ')';
          break;
        }
        out += e.name.str() + "(";
        exprList(e.args);
        out += ')';
        break;
      case ExprKind::HasField: {
        const Expr& obj = *e.args[0];
        bool paren = levelOf(obj) < kPrimary || isNumericLit(obj);
        if (paren) out += '(';
        bare(obj);
        if (paren) out += ')';
        out += '?' + e.name.str();
        break;
      }
      case ExprKind::Vector:
        out += '[';
        exprList(e.args);
        out += ']';
        break;
      case ExprKind::Interval:
        out += '[';
        expr(*e.args[0], kUnary);
        out += " .. ";
        expr(*e.args[1], kUnary);
        out += ']';
        break;
      case ExprKind::TypeOf:
        out += "type(" + e.name.id + ")";
        break;
      case ExprKind::Field: {
        // Postfix = Primary "." VarName. A number needs parentheses: "3.x" would lex as "3." x.
        const Expr& obj = *e.args[0];
        bool paren = levelOf(obj) < kPrimary || isNumericLit(obj);
        if (paren) out += '(';
        bare(obj);
        if (paren) out += ')';
        out += '.' + e.name.str();
        break;
      }
      case ExprKind::Neg: {
        // Unary = "-" Postfix. "-(3)" must keep its parentheses: "-3" is a literal.
        const Expr& a = *e.args[0];
        out += '-';
        bool paren = levelOf(a) < kPostfix || isNumericLit(a);
        if (paren) out += '(';
        bare(a);
        if (paren) out += ')';
        break;
      }
      case ExprKind::Binary: {
        int level = binaryOpLevel(e.op);
        expr(*e.args[0], level);  // left-associative: the left operand may be at this level
        out += ' ';
        out += binOpSpelling(e.op);
        out += ' ';
        expr(*e.args[1], level + 1);
        break;
      }
      case ExprKind::Range:
        // RangeExpr = AddExpr ":" MulExpr [ ":" MulExpr ]
        expr(*e.args[0], kAdditive);
        for (size_t i = 1; i < e.args.size(); ++i) {
          out += ':';
          expr(*e.args[i], kMultiplicative);
        }
        break;
      case ExprKind::Sum:
        // The body ends at 'for' and the collection at 'if'; a nested sum or let there is
        // wrapped so that it cannot take the outer sum's 'if' as its own.
        out += "sum ";
        expr(*e.args[0], kOr);
        out += " for " + e.name.str() + " in ";
        expr(*e.args[1], kOr);
        if (e.args.size() > 2) {
          out += " if ";
          expr(*e.args[2], kOr);
        }
        break;
      case ExprKind::Let:
        out += "let ";
        for (size_t i = 0; i < e.names.size(); ++i) {
          if (i) out += "; ";
          out += e.names[i].str() + " = ";
          expr(*e.args[i], kLet);
        }
        out += " in ";
        expr(*e.args.back(), kLet);
        out += " end";
        break;
      case ExprKind::Create:
        out += "create " + e.name.id + "(";
        exprList(e.args, e.text == kDynamicCreate && !e.args.empty() ? 1 : 0);
        out += ')';
        break;
    }
  }

  void indent(int n) { out.append(static_cast<size_t>(n), ' '); }

  // Would this statement, printed right after an expression (an if condition, a for
  // collection, a claim), be read as the continuation of that expression? That happens when
  // it starts with '-', '(' or '['.
  static bool startsAmbiguously(const Stmt& s) {
    if (s.kind != StmtKind::Assign) return false;
    Printer p;
    p.expr(*s.exprs[0], kLet);
    char c = p.out.empty() ? ' ' : p.out[0];
    return c == '-' || c == '(' || c == '[';
  }

  // An expression that is followed by a statement or by another expression (`move a b`).
  // When what follows could continue it, both get parentheses: "(c) (-x) = 1".
  void headExpr(const Expr& e, bool protect) {
    if (protect) {
      out += '(';
      bare(e);
      out += ')';
    } else {
      expr(e, kOr);
    }
  }

  void body(const std::vector<StmtPtr>& stmts, int ind) {
    for (size_t i = 0; i < stmts.size(); ++i) {
      stmt(*stmts[i], ind, i == 0 ? guardFirst_ : false);
      out += i + 1 < stmts.size() ? ";\n" : "\n";
    }
    guardFirst_ = false;
  }

  bool firstIsAmbiguous(const std::vector<StmtPtr>& stmts) {
    return !stmts.empty() && startsAmbiguously(*stmts[0]);
  }

  void stmt(const Stmt& s, int ind, bool guardTarget = false) {
    indent(ind);
    switch (s.kind) {
      case StmtKind::Assign: {
        static const char* ops[] = {":=", "=", "=[t]", "=[i]"};
        if (guardTarget) {
          out += '(';
          bare(*s.exprs[0]);
          out += ')';
        } else {
          expr(*s.exprs[0], kLet);
        }
        out += ' ';
        out += ops[static_cast<int>(s.assign)];
        out += ' ';
        expr(*s.exprs[1], kLet);
        break;
      }
      case StmtKind::If: {
        bool amb = firstIsAmbiguous(s.body);
        out += "if ";
        headExpr(*s.exprs[0], amb);
        out += '\n';
        guardFirst_ = amb;
        body(s.body, ind + 2);
        if (s.hasElse) {
          indent(ind);
          out += "else\n";
          body(s.elseBody, ind + 2);
        }
        indent(ind);
        out += "end";
        break;
      }
      case StmtKind::Switch:
        out += "switch ";
        expr(*s.exprs[0], kOr);
        out += '\n';
        for (const SwitchCase& c : s.cases) {
          indent(ind + 2);
          out += "case ";
          expr(*c.label, kUnary);
          bool amb = false;
          if (c.claim) {
            amb = firstIsAmbiguous(c.body);
            out += " claim ";
            headExpr(*c.claim, amb);
          }
          out += '\n';
          // A literal label cannot continue into the statement, so only a claim needs care.
          guardFirst_ = amb;
          body(c.body, ind + 4);
        }
        indent(ind);
        out += "end";
        break;
      case StmtKind::For: {
        bool amb = firstIsAmbiguous(s.body);
        out += "for " + s.name.str() + " = ";
        headExpr(*s.exprs[0], amb);
        out += '\n';
        guardFirst_ = amb;
        body(s.body, ind + 2);
        indent(ind);
        out += "end";
        break;
      }
      case StmtKind::Create:
        bare(*s.exprs[0]);
        break;
      case StmtKind::Terminate:
        out += "terminate ";
        expr(*s.exprs[0], kOr);
        break;
      case StmtKind::Move: {
        Printer second;
        second.expr(*s.exprs[1], kOr);
        char c = second.out.empty() ? ' ' : second.out[0];
        bool amb = c == '-' || c == '(' || c == '[';
        out += "move ";
        headExpr(*s.exprs[0], amb);
        out += ' ';
        headExpr(*s.exprs[1], amb);
        break;
      }
      case StmtKind::Implicit:
        out += "implicit ";
        names(s.names);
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
      case StmtKind::Lagrange:
        out += "lagrange ";
        expr(*s.exprs[0], kOr);
        out += " over ";
        names(s.names);
        if (s.exprs.size() > 1) {
          out += " forces ";
          for (size_t i = 1; i < s.exprs.size(); ++i) {
            if (i > 1) out += ", ";
            expr(*s.exprs[i], kOr);
          }
        }
        if (s.dissipation) {
          out += " dissipation ";
          expr(*s.dissipation, kOr);
        }
        for (size_t i = 0; i < s.constraints.size(); ++i) {
          out += i ? ", " : " subject to ";
          expr(*s.constraints[i], kOr);
        }
        break;
      case StmtKind::SolveLinear:
        solveLinear(s, ind);
        break;
      case StmtKind::Claim:
        out += "claim ";
        expr(*s.exprs[0], kLet);
        break;
      case StmtKind::Hypothesis:
        out += "hypothesis ";
        if (s.hasElse) out += "\"" + s.text + "\" ";
        expr(*s.exprs[0], kLet);
        break;
    }
  }

  // The symbolic pass's "A u = -b" is shown as the equivalent implicit block
  // "a_i1*u1 + ... + a_in*un + b_i = 0", which parses (EXT) and means the same.
  void solveLinear(const Stmt& s, int ind) {
    size_t n = s.names.size();
    out += "implicit ";
    names(s.names);
    out += '\n';
    for (size_t i = 0; i < n; ++i) {
      indent(ind + 2);
      for (size_t j = 0; j < n; ++j) {
        expr(*s.exprs[i * n + j], kMultiplicative);
        out += " * " + s.names[j].str() + " + ";
      }
      expr(*s.exprs[n * n + i], kMultiplicative + 1);
      out += i + 1 < n ? " = 0;\n" : " = 0\n";
    }
    indent(ind);
    out += "end";
  }

  void names(const std::vector<Name>& ns) {
    for (size_t i = 0; i < ns.size(); ++i) {
      if (i) out += ", ";
      out += ns[i].str();
    }
  }

  void classDecl(const ClassDecl& c) {
    out += "class " + c.name + "(";
    for (size_t i = 0; i < c.params.size(); ++i) {
      if (i) out += ", ";
      out += c.params[i].name.str();
    }
    out += ")\n";
    if (c.hasPrivate) {
      if (c.privates.empty()) {
        out += "  private end\n";
      } else {
        out += "  private\n";
        for (size_t i = 0; i < c.privates.size(); ++i) {
          indent(4);
          out += c.privates[i].name.str() + " := ";
          expr(*c.privates[i].value, kLet);
          out += i + 1 < c.privates.size() ? ";\n" : "\n";
        }
        out += "  end\n";
      }
    }
    body(c.body, 2);
    out += "end\n";
  }

 private:
  bool guardFirst_ = false;
};

}  // namespace

std::string printProgram(const Program& program) {
  Printer p;
  bool first = true;
  for (const ClassDecl& c : program.classes) {
    if (c.synthesized) continue;  // the Parameters model, models of #include'd files
    if (!first) p.out += '\n';
    first = false;
    p.classDecl(c);
  }
  return p.out;
}

std::string printClass(const ClassDecl& decl) {
  Printer p;
  p.classDecl(decl);
  return p.out;
}

std::string printStmt(const Stmt& stmt, int indent) {
  Printer p;
  p.stmt(stmt, indent);
  return p.out;
}

std::string printExpr(const Expr& expr) {
  Printer p;
  p.expr(expr, kLet);
  return p.out;
}

namespace {

void dump(const Expr& e, std::string& out) {
  auto list = [&](const char* head, size_t from = 0) {
    out += '(';
    out += head;
    for (size_t i = from; i < e.args.size(); ++i) {
      out += ' ';
      dump(*e.args[i], out);
    }
    out += ')';
  };
  switch (e.kind) {
    case ExprKind::IntLit:
      out += std::to_string(e.ival);
      break;
    case ExprKind::FloatLit: {
      Expr copy(ExprKind::FloatLit, e.range);
      copy.dval = e.dval;  // canonical spelling, not the source's
      out += formatDouble(copy);
      break;
    }
    case ExprKind::StringLit:
      out += '"' + e.text + '"';
      break;
    case ExprKind::BoolLit:
      out += e.bval ? "true" : "false";
      break;
    case ExprKind::Var:
      out += e.name.str();
      break;
    case ExprKind::Call:
      list(("call " + e.name.str()).c_str());
      break;
    case ExprKind::Vector:
      list("vec");
      break;
    case ExprKind::Interval:
      list("interval");
      break;
    case ExprKind::TypeOf:
      out += "(type " + e.name.id + ")";
      break;
    case ExprKind::Field:
      out += "(field ";
      dump(*e.args[0], out);
      out += ' ' + e.name.str() + ')';
      break;
    case ExprKind::Neg:
      list("neg");
      break;
    case ExprKind::Binary:
      list(binOpSpelling(e.op));
      break;
    case ExprKind::Range:
      list("range");
      break;
    case ExprKind::Sum:
      out += "(sum " + e.name.str();
      for (const ExprPtr& a : e.args) {
        out += ' ';
        dump(*a, out);
      }
      out += ')';
      break;
    case ExprKind::Let:
      out += "(let";
      for (size_t i = 0; i < e.names.size(); ++i) {
        out += " (" + e.names[i].str() + ' ';
        dump(*e.args[i], out);
        out += ')';
      }
      out += ' ';
      dump(*e.args.back(), out);
      out += ')';
      break;
    case ExprKind::Create:
      list(("create " + e.name.id).c_str());
      break;
    case ExprKind::HasField:
      list(("? " + e.name.str()).c_str());
      break;
  }
}

}  // namespace

std::string literalSpelling(const Expr& e) {
  switch (e.kind) {
    case ExprKind::IntLit:  // INT_MIN is not writable as one literal (spec 2.4)
      return e.ival == INT_MIN ? "(-2147483647 - 1)" : std::to_string(e.ival);
    case ExprKind::FloatLit:
      return formatDouble(e);
    case ExprKind::StringLit:
      return '"' + e.text + '"';
    case ExprKind::BoolLit:
      return e.bval ? "true" : "false";
    default:
      return "";
  }
}

std::string dumpExpr(const Expr& expr) {
  std::string out;
  dump(expr, out);
  return out;
}

}  // namespace acumen
