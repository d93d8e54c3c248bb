// The 2015 dialect's grammar (DIALECT-2015 1.4-1.9), desugared while parsing into the 2013 core
// AST of ast.h (DIALECT-2015 2.2), so that every later stage runs it unchanged:
//   model C(p) = initially I, ... always A, ...   ->  class C(p) private I; ... end A; ... end
//   x+ = e -> x := e;  if/elseif/noelse -> nested If;  match -> Switch;  foreach -> For;
//   (a, b) -> [a, b];  a <> b -> a ~= b;  a:b -> a:1:b;  u cross v -> cross(u, v);
//   -e -> (-1) * e (e not a literal);  typeOf(C) -> type(C);  e(i) after any access -> indexing;
//   _3D shapes -> the 7/8-element vectors of 2.5;  _plot = (e, ...) -> ("e", ...).
// New nodes only where 2.2 says "new": StmtKind::Claim, StmtKind::Hypothesis, ExprKind::HasField,
// tuple match labels (a Vector label), `create f.g(...)` (a dynamic Create).
//
// Error recovery: an action that fails is skipped up to the next ',' at its bracket depth (or a
// token that ends the enclosing action list), so one run reports every independent error.
#include <array>
#include <cmath>
#include <functional>
#include <map>

#include "core/lang/parser_impl.h"
#include "core/lang/resolve.h"

namespace acumen::parse_detail {

namespace {

// The 2015 precedence table (DIALECT-2015 1.8): no '|' and '&' levels, '<>' for not-equal,
// infix cross and dot at the multiplicative level.
constexpr BinaryOpInfo kBinaryOps2015[] = {
    {Tok::OrOr, BinOp::Or, kOr},
    {Tok::AndAnd, BinOp::And, kAnd},
    {Tok::EqEq, BinOp::Eq, kEquality},
    {Tok::LtGt, BinOp::Neq, kEquality},
    {Tok::Lt, BinOp::Lt, kRelational},
    {Tok::Gt, BinOp::Gt, kRelational},
    {Tok::Le, BinOp::Le, kRelational},
    {Tok::Ge, BinOp::Ge, kRelational},
    {Tok::Shl, BinOp::Shl, kShift},
    {Tok::Shr, BinOp::Shr, kShift},
    {Tok::Colon, BinOp::Add, kRange},
    {Tok::Plus, BinOp::Add, kAdditive},
    {Tok::Minus, BinOp::Sub, kAdditive},
    {Tok::DotPlus, BinOp::EAdd, kAdditive},
    {Tok::DotMinus, BinOp::ESub, kAdditive},
    {Tok::Star, BinOp::Mul, kMultiplicative},
    {Tok::Slash, BinOp::Div, kMultiplicative},
    {Tok::DotStar, BinOp::EMul, kMultiplicative},
    {Tok::DotSlash, BinOp::EDiv, kMultiplicative},
    {Tok::Percent, BinOp::Mod, kMultiplicative},
    {Tok::KwCross, BinOp::Mul, kMultiplicative, "cross"},
    {Tok::KwDot, BinOp::Mul, kMultiplicative, "dot"},
    {Tok::Caret, BinOp::Pow, kPower},
    {Tok::DotCaret, BinOp::EPow, kPower},
    {Tok::PlusMinus, BinOp::PlusMinus, kPlusMinus},
};

ExprPtr intLit(int32_t v, SourceRange r) {
  auto e = std::make_unique<Expr>(ExprKind::IntLit, r);
  e->ival = v;
  return e;
}

ExprPtr floatLit(double v, const char* text, SourceRange r) {
  auto e = std::make_unique<Expr>(ExprKind::FloatLit, r);
  e->dval = v;
  e->text = text;
  return e;
}

ExprPtr stringLit(std::string s, SourceRange r) {
  auto e = std::make_unique<Expr>(ExprKind::StringLit, r);
  e->text = std::move(s);
  return e;
}

ExprPtr vec(std::vector<ExprPtr> items, SourceRange r) {
  auto e = std::make_unique<Expr>(ExprKind::Vector, r);
  e->args = std::move(items);
  return e;
}

ExprPtr ints3(int a, int b, int c, SourceRange r) {
  std::vector<ExprPtr> v;
  v.push_back(intLit(a, r));
  v.push_back(intLit(b, r));
  v.push_back(intLit(c, r));
  return vec(std::move(v), r);
}

bool isLiteral(const Expr& e) {
  return e.kind == ExprKind::IntLit || e.kind == ExprKind::FloatLit ||
         e.kind == ExprKind::StringLit || e.kind == ExprKind::BoolLit;
}

bool isNumberLit(const Expr& e) {
  return e.kind == ExprKind::IntLit || e.kind == ExprKind::FloatLit;
}

// The 2015 pretty form of a `_plot` element (5.2): names as written, anything else compact.
std::string plotText(const Expr& e, const SourceFile& f) {
  if (e.kind == ExprKind::Var) return e.name.str();
  if (e.kind == ExprKind::Field && e.args[0]->kind == ExprKind::Var)
    return e.args[0]->name.str() + "." + e.name.str();
  return std::string(f.slice(e.range));
}

}  // namespace

const BinaryOpInfo* Parser::opFor(Tok k) const {
  if (!d15_) return binaryOpFor(k);
  for (const BinaryOpInfo& i : kBinaryOps2015) {
    if (i.tok == k) return &i;
  }
  return nullptr;
}

// ---- directives and models -------------------------------------------------------------------

// File = [ "#semantics" String ] { "#include" String } { Model } ;
void Parser::parseDirectives(Program& prog) {
  auto one = [&](Directive::Kind kind) {
    Token kw = take();
    try {
      if (!at(Tok::StringLit)) fail("string");
      Token s = take();
      std::string_view text = file_.slice(s.range);
      text.remove_prefix(1);
      if (!(s.flags & TokUnterminated) && !text.empty()) text.remove_suffix(1);
      prog.directives.push_back({kind, std::string(text), {kw.range.begin, prevEnd_}});
    } catch (ParseAbort&) {
    }
  };
  if (at(Tok::HashSemantics)) one(Directive::Semantics);
  while (at(Tok::HashInclude)) one(Directive::Include);
}

void Parser::mixedDialect(const Program&) {
  uint32_t line = firstDef_ ? file_.lineCol(firstDef_->begin).line : 1;
  Diagnostic d;
  d.kind = DiagKind::MixedDialects;
  d.range = tok().range;
  d.message = std::string("this file uses the ") + (d15_ ? "2015" : "2013") + " dialect (line " +
              std::to_string(line) + "); a " + (d15_ ? "2013" : "2015") +
              " definition starts here (a file keeps one dialect; put the other in an "
              "#include)";
  if (firstDef_) d.notes.push_back({*firstDef_, "the dialect was fixed here"});
  report(std::move(d));
  throw ParseAbort{};
}

void Parser::skipToModel() {
  while (!at(Tok::EndOfFile) && !at(Tok::KwModel)) take();
}

void Parser::parseProgram2015(Program& prog) {
  try {
    parseDirectives(prog);
    while (!at(Tok::EndOfFile)) {
      if (!at(Tok::KwModel)) {
        try {
          if (at(Tok::Ident) && file_.slice(tok().range) == "class") mixedDialect(prog);
          fail(prog.classes.empty() && !firstDef_ ? "'model' or 'class'" : "'model'");
        } catch (ParseAbort&) {
        }
        take();
        skipToModel();
        continue;
      }
      if (!firstDef_) firstDef_ = tok().range;
      ClassDecl c;
      try {
        parseModel(c);
      } catch (ParseAbort&) {
        skipToModel();
      }
      prog.classes.push_back(std::move(c));
    }
  } catch (ParseStop&) {
  }
}

// Model = "model" Ident "(" [ VarName { "," VarName } ] ")" "="
//           [ "initially" [ Init { "," Init } ] ] [ "always" Actions ] ;
void Parser::parseModel(ClassDecl& c) {
  Token kw = take();
  c.range = kw.range;
  plotChecks_.clear();
  if (!at(Tok::Ident)) fail("model name");
  Token name = take();
  c.name = std::string(file_.slice(name.range));
  c.nameRange = name.range;
  expect(Tok::LParen);
  if (!at(Tok::RParen)) {
    do {
      Param p;
      p.name = parseVarName(&p.range);
      c.params.push_back(std::move(p));
    } while (accept(Tok::Comma));
  }
  if (!at(Tok::RParen)) fail("',' or ')'");
  take();
  expect(Tok::Equals);
  c.range.end = prevEnd_;
  if (accept(Tok::KwInitially)) {
    c.hasPrivate = true;
    if (!at(Tok::KwAlways) && !at(Tok::KwModel) && !at(Tok::EndOfFile)) {
      do {
        try {
          c.privates.push_back(parseInit2015(c));
        } catch (ParseAbort&) {
          recoverAction();
        }
      } while (accept(Tok::Comma));
    }
  }
  if (accept(Tok::KwAlways)) parseActions(c.body);
  // Something the action list could not take: report it, skip it, and read on, so that the
  // actions after it are still checked.
  while (!at(Tok::KwModel) && !at(Tok::EndOfFile)) {
    try {
      if (at(Tok::Ident) && file_.slice(tok().range) == "class") mixedDialect(Program{});
      fail(c.body.empty() && !c.hasPrivate ? "'initially', 'always' or 'model'" : "',' or 'model'");
    } catch (ParseAbort&) {
      if (at(Tok::Ident) && file_.slice(tok().range) == "class") {
        skipToModel();
        break;
      }
    }
    take();
    recoverAction();
    if (accept(Tok::Comma) || !atActionsEnd()) parseActions(c.body);
  }
  c.range.end = prevEnd_;
  checkPlotNames(c);
}

// Init    = VarName "=" InitRhs | "_3D" "=" ThreeD | "_plot" "=" PlotList ;
// InitRhs = Create | Expr ;
PrivateInit Parser::parseInit2015(ClassDecl&) {
  PrivateInit init;
  if (at(Tok::Kw3D) || at(Tok::KwPlot)) {
    Token kw = take();
    init.name = {kw.kind == Tok::Kw3D ? "_3D" : "_plot", 0};
    init.nameRange = kw.range;
    expect(Tok::Equals);
    init.value = kw.kind == Tok::Kw3D ? parseThreeD() : parsePlotList();
  } else {
    init.name = parseVarName(&init.nameRange);
    expect(Tok::Equals);
    init.value = at(Tok::KwCreate) ? parseCreate2015() : parseExpr();
  }
  init.range = {init.nameRange.begin, prevEnd_};
  return init;
}

// ---- actions -----------------------------------------------------------------------------------

// The tokens that end an action list: those of the enclosing construct (QUIRK-15).
bool Parser::atActionsEnd() const {
  switch (tok().kind) {
    case Tok::KwElseif:
    case Tok::KwElse:
    case Tok::KwNoelse:
    case Tok::Pipe:
    case Tok::RBracket:
    case Tok::RParen:
    case Tok::KwModel:
    case Tok::EndOfFile:
      return true;
    default:
      return false;
  }
}

// After an error inside an action: skip to the ',' that ends it at its bracket depth, or to a
// token that ends the action list around it.
void Parser::recoverAction() {
  int depth = 0;
  while (!at(Tok::EndOfFile) && !at(Tok::KwModel)) {
    Tok k = tok().kind;
    if (k == Tok::LParen || k == Tok::LBracket) {
      ++depth;
    } else if (k == Tok::RParen || k == Tok::RBracket) {
      // A closer that no enclosing action list waits for is skipped with the rest.
      if (depth == 0 && actionParens_ > 0) return;
      if (depth > 0) --depth;
    } else if (depth == 0 && (k == Tok::Comma || k == Tok::KwElseif || k == Tok::KwElse ||
                              k == Tok::KwNoelse || k == Tok::Pipe)) {
      return;
    } else if (depth == 0 && k == Tok::Ident && file_.slice(tok().range) == "class") {
      return;
    }
    take();
  }
}

// Actions = [ Action { "," Action } ] ;
void Parser::parseActions(std::vector<StmtPtr>& out) {
  if (atActionsEnd()) return;
  for (;;) {
    size_t start = pos_;
    try {
      out.push_back(parseAction());
    } catch (ParseAbort&) {
      recoverAction();
      if (pos_ == start && !at(Tok::Comma) && !atActionsEnd()) take();
    }
    if (!accept(Tok::Comma)) break;
    if (atActionsEnd() && !at(Tok::RParen) && !at(Tok::EndOfFile) && !at(Tok::KwModel)) {
      // fall through: the action parser reports "statement expected but 'else' found"
    } else if (at(Tok::EndOfFile) || at(Tok::KwModel)) {
      try {
        fail("statement (a trailing ',' is not allowed)");
      } catch (ParseAbort&) {
      }
      break;
    }
  }
}

// Action = Match | If | Foreach | Create | "terminate" Expr | "move" Access Expr
//        | Expr "=" Expr | Expr "+" "=" ( Expr | Create ) | Expr "=[i]" Expr | Expr "=[t]" Expr
//        | "_3D" ( "=" | "+" "=" ) ThreeD | "_plot" ( "=" | "+" "=" ) PlotList
//        | "claim" Expr | "hypothesis" [ String ] Expr
//        | ImplicitStmt | LagrangeStmt                                         (EXT, L 14.3)
StmtPtr Parser::parseAction() {
  DepthGuard depth(*this);
  depth.add();
  switch (tok().kind) {
    case Tok::KwIf:
      return parseIf2015();
    case Tok::KwMatch:
      return parseMatch();
    case Tok::KwForeach:
      return parseForeach();
    case Tok::KwCreate: {
      ExprPtr e = parseCreate2015();
      auto s = std::make_unique<Stmt>(StmtKind::Create, e->range);
      s->exprs.push_back(std::move(e));
      return s;
    }
    case Tok::KwTerminate: {
      Token kw = take();
      auto s = std::make_unique<Stmt>(StmtKind::Terminate, kw.range);
      s->exprs.push_back(parseExpr());
      s->range.end = prevEnd_;
      return s;
    }
    case Tok::KwMove: {
      Token kw = take();
      auto s = std::make_unique<Stmt>(StmtKind::Move, kw.range);
      s->exprs.push_back(parseAccess2015());
      s->exprs.push_back(parseExpr());
      s->range.end = prevEnd_;
      return s;
    }
    case Tok::KwClaim: {
      Token kw = take();
      auto s = std::make_unique<Stmt>(StmtKind::Claim, kw.range);
      s->exprs.push_back(parseExpr());
      s->range.end = prevEnd_;
      return s;
    }
    case Tok::KwHypothesis: {
      Token kw = take();
      auto s = std::make_unique<Stmt>(StmtKind::Hypothesis, kw.range);
      if (at(Tok::StringLit) && canStartExpr(peek(1).kind)) {
        ExprPtr name = parseLiteral();
        s->text = name->text;
        s->hasElse = true;
      }
      s->exprs.push_back(parseExpr());
      s->range.end = prevEnd_;
      return s;
    }
    case Tok::Kw3D:
    case Tok::KwPlot: {
      Token kw = take();
      auto target = std::make_unique<Expr>(ExprKind::Var, kw.range);
      target->name = {kw.kind == Tok::Kw3D ? "_3D" : "_plot", 0};
      auto s = std::make_unique<Stmt>(StmtKind::Assign, kw.range);
      s->assign = accept(Tok::Plus) ? AssignKind::Discrete : AssignKind::Continuous;
      expect(Tok::Equals);
      s->exprs.push_back(std::move(target));
      s->exprs.push_back(kw.kind == Tok::Kw3D ? parseThreeD() : parsePlotList());
      s->range.end = prevEnd_;
      return s;
    }
    case Tok::KwImplicit:
      return parseImplicit();
    case Tok::KwLagrange:
      return parseLagrange();
    default:
      break;
  }
  if (at(Tok::Ident) && file_.slice(tok().range) == "class") mixedDialect(Program{});
  if (!canStartExpr(tok().kind)) fail("statement");
  return parseAssign2015(parseExpr());
}

// Expr ( "=" Expr | "+" "=" ( Expr | Create ) | "=[i]" Expr | "=[t]" Expr )
StmtPtr Parser::parseAssign2015(ExprPtr target) {
  AssignKind kind;
  switch (tok().kind) {
    case Tok::Equals:
      kind = AssignKind::Continuous;
      break;
    case Tok::Plus:
      take();
      if (!at(Tok::Equals)) fail("'='");
      kind = AssignKind::Discrete;
      break;
    case Tok::EqT:
      kind = AssignKind::EqT;
      break;
    case Tok::EqI:
      kind = AssignKind::EqI;
      break;
    case Tok::ColonEq: {
      Diagnostic d = expectedDiag("'=' or '+ ='");
      d.message += " (':=' is the 2013 dialect; write x+ = e for a discrete assignment)";
      report(std::move(d));
      throw ParseAbort{};
    }
    default:
      fail("'=' or '+ ='");
  }
  take();
  ExprPtr value =
      kind == AssignKind::Discrete && at(Tok::KwCreate) ? parseCreate2015() : parseExpr();
  auto s = std::make_unique<Stmt>(StmtKind::Assign, SourceRange{target->range.begin, prevEnd_});
  s->assign = kind;
  s->exprs.push_back(std::move(target));
  s->exprs.push_back(std::move(value));
  return s;
}

size_t Parser::matchingParen(size_t open) const {
  int depth = 0;
  for (size_t i = open; i < toks_.size(); ++i) {
    Tok k = toks_[i].kind;
    if (k == Tok::LParen || k == Tok::LBracket) ++depth;
    if (k == Tok::RParen || k == Tok::RBracket) {
      if (--depth == 0) return i;
    }
    if (k == Tok::EndOfFile) return i;
  }
  return toks_.size() - 1;
}

// After 'else' or 'do': is "(" the start of parenthesised actions, or of an action whose left
// side is written in parentheses ("(a, b) = e")? Scala tries the action first and backtracks;
// the token after the matching ')' tells the same thing.
bool Parser::parenthesisedActionsAhead() const {
  if (!at(Tok::LParen)) return false;
  size_t close = matchingParen(pos_);
  Tok next = toks_[std::min(close + 1, toks_.size() - 1)].kind;
  if (next == Tok::Equals || next == Tok::EqI || next == Tok::EqT || next == Tok::Dot ||
      next == Tok::Question || next == Tok::LParen || next == Tok::Prime)
    return false;
  return opFor(next) == nullptr;
}

// Else / do body: Action | "(" Actions ")"   (one action unless parenthesised: QUIRK-15)
void Parser::parseBranch(std::vector<StmtPtr>& out) {
  if (parenthesisedActionsAhead()) {
    take();
    ++actionParens_;
    parseActions(out);
    --actionParens_;
    expect(Tok::RParen);
    return;
  }
  out.push_back(parseAction());
}

// If   = "if" Expr "then" Actions { "elseif" Expr "then" Actions } Else ;
// Else = "else" Action | "else" "(" Actions ")" | "noelse" ;
StmtPtr Parser::parseIf2015() {
  Token kw = take();
  auto s = std::make_unique<Stmt>(StmtKind::If, kw.range);
  s->exprs.push_back(parseExpr());
  expect(Tok::KwThen);
  if (parenthesisedActionsAhead()) {
    // QUIRK-15: HEAD reads "then (a, b)" as a vector and fails. Say why, then read on as if the
    // parentheses were not there.
    error(DiagKind::Expected, tok().range,
          "'then (' is not allowed: a then branch takes its actions without parentheses, up to "
          "'elseif', 'else' or 'noelse'");
    take();
    ++actionParens_;
    parseActions(s->body);
    --actionParens_;
    expect(Tok::RParen);
  } else {
    parseActions(s->body);
  }
  if (at(Tok::KwElseif)) {
    // elseif chains nest to the right: the rest is the else branch.
    s->hasElse = true;
    s->elseBody.push_back(parseIf2015());
  } else if (accept(Tok::KwElse)) {
    s->hasElse = true;
    parseBranch(s->elseBody);
  } else if (!accept(Tok::KwNoelse)) {
    Diagnostic d = expectedDiag("'elseif', 'else' or 'noelse'");
    d.notes.push_back({kw.range, "every 'if' of the 2015 dialect needs 'else' or 'noelse'"});
    report(std::move(d));
    throw ParseAbort{};
  }
  s->range.end = prevEnd_;
  return s;
}

// Foreach = "foreach" VarName "in" Expr "do" ( Action | "(" Actions ")" ) ;
StmtPtr Parser::parseForeach() {
  Token kw = take();
  auto s = std::make_unique<Stmt>(StmtKind::For, kw.range);
  SourceRange nr;
  s->name = parseVarName(&nr);
  s->nameRanges.push_back(nr);
  expect(Tok::KwIn);
  s->exprs.push_back(parseExpr());
  expect(Tok::KwDo);
  parseBranch(s->body);
  s->range.end = prevEnd_;
  return s;
}

// Match  = "match" Expr "with" "[" [ Clause { "|" Clause } ] "]" ;
// Clause = Label [ "claim" Expr ] "->" Actions ;
StmtPtr Parser::parseMatch() {
  Token kw = take();
  auto s = std::make_unique<Stmt>(StmtKind::Switch, kw.range);
  s->exprs.push_back(parseExpr());
  expect(Tok::KwWith);
  expect(Tok::LBracket);
  ++actionParens_;
  struct Closer {
    unsigned& n;
    ~Closer() { --n; }
  } closer{actionParens_};
  if (!at(Tok::RBracket)) {
    do {
      SwitchCase c;
      c.range = tok().range;
      c.label = parseLabel();
      if (accept(Tok::KwClaim)) c.claim = parseExpr();
      expect(Tok::Arrow);
      parseActions(c.body);
      c.range.end = prevEnd_;
      s->cases.push_back(std::move(c));
    } while (accept(Tok::Pipe));
  }
  if (!at(Tok::RBracket)) fail("'|' or ']'");
  take();
  s->range.end = prevEnd_;
  return s;
}

// Label = Ground | "(" Label "," Label { "," Label } ")" ;
ExprPtr Parser::parseLabel() {
  if (!at(Tok::LParen)) return parseGround();
  DepthGuard depth(*this);
  depth.add();
  Token open = take();
  std::vector<ExprPtr> items;
  items.push_back(parseLabel());
  expect(Tok::Comma);
  do {
    items.push_back(parseLabel());
  } while (accept(Tok::Comma));
  expect(Tok::RParen);
  return vec(std::move(items), {open.range.begin, prevEnd_});
}

// Create = "create" Ident Args | "create" VarName "." VarName Args ;
ExprPtr Parser::parseCreate2015() {
  Token kw = take();
  auto e = std::make_unique<Expr>(ExprKind::Create, kw.range);
  if (!at(Tok::Ident)) fail("model name");
  Token first = take();
  e->name.id = std::string(file_.slice(first.range));
  if (at(Tok::Prime) || at(Tok::Dot)) {
    // create f.g(...): the model is the value of a field (new, 2.2).
    pos_ -= 1;
    SourceRange r;
    auto base = std::make_unique<Expr>(ExprKind::Var, first.range);
    base->name = parseVarName(&r);
    expect(Tok::Dot);
    auto field = std::make_unique<Expr>(ExprKind::Field, first.range);
    field->name = parseVarName();
    field->range.end = prevEnd_;
    field->args.push_back(std::move(base));
    e->name.id = std::string(file_.slice(field->range));
    e->text = kDynamicCreate;
    e->args.push_back(std::move(field));
  }
  expect(Tok::LParen);
  parseArgs(e->args, Tok::RParen);
  e->range.end = prevEnd_;
  return e;
}

// ---- expressions ---------------------------------------------------------------------------

// Expr = Let | Or ;
ExprPtr Parser::parseExpr2015() {
  if (at(Tok::KwLet)) return parseLet2015();
  return parseBinary(kOr);
}

// Let = "let" Binding { "," Binding } [ "," ] "in" Expr ;     (no "end")
ExprPtr Parser::parseLet2015() {
  Token kw = take();
  auto e = std::make_unique<Expr>(ExprKind::Let, kw.range);
  do {
    e->names.push_back(parseVarName());
    expect(Tok::Equals);
    e->args.push_back(parseExpr());
  } while (accept(Tok::Comma) && !at(Tok::KwIn));
  if (!at(Tok::KwIn)) fail("',' or 'in'");
  take();
  e->args.push_back(parseExpr());
  e->range.end = prevEnd_;
  return e;
}

// Unary = "-" Call | Call ;   a literal operand folds into a negative literal, anything else
// becomes (-1) * e (Parser.smartMinus; bit-identical to negation for numbers).
ExprPtr Parser::parseUnary2015() {
  if (!at(Tok::Minus)) return parseCall2015();
  Token m = take();
  if (at(Tok::Minus)) fail("expression");  // "--x", as in 2013
  ExprPtr operand = parseCall2015();
  SourceRange r{m.range.begin, prevEnd_};
  if (operand->kind == ExprKind::IntLit) {
    operand->ival = static_cast<int32_t>(0u - static_cast<uint32_t>(operand->ival));
    operand->range = r;
    return operand;
  }
  if (operand->kind == ExprKind::FloatLit) {
    operand->dval = -operand->dval;
    operand->text =
        operand->text.rfind('-', 0) == 0 ? operand->text.substr(1) : "-" + operand->text;
    operand->range = r;
    return operand;
  }
  auto e = std::make_unique<Expr>(ExprKind::Binary, r);
  e->op = BinOp::Mul;
  e->args.push_back(intLit(-1, m.range));
  e->args.push_back(std::move(operand));
  return e;
}

// Indexing an expression that is not a plain name: the resolver's index form (resolve.h).
ExprPtr Parser::indexExpr(ExprPtr base, SourceRange r) {
  auto e = std::make_unique<Expr>(ExprKind::Call, r);
  e->name = {kIndexCall, 0};
  e->args.push_back(std::move(base));
  return e;
}

// Call = Access [ Args ] ;
ExprPtr Parser::parseCall2015() {
  ExprPtr e = parseAccess2015();
  while (at(Tok::LParen)) {
    DepthGuard depth(*this);
    depth.add();
    take();
    ExprPtr idx = indexExpr(std::move(e), {0, 0});
    idx->range.begin = idx->args[0]->range.begin;
    parseArgs(idx->args, Tok::RParen);
    idx->range.end = prevEnd_;
    e = std::move(idx);
  }
  return e;
}

// Access = Atom [ "." VarName | "?" VarName ] ;
ExprPtr Parser::parseAccess2015() {
  ExprPtr e = parseAtom2015();
  if (at(Tok::Dot) || at(Tok::Question)) {
    bool test = take().kind == Tok::Question;
    auto f = std::make_unique<Expr>(test ? ExprKind::HasField : ExprKind::Field, e->range);
    f->name = parseVarName();
    f->range.end = prevEnd_;
    f->args.push_back(std::move(e));
    if (at(Tok::Dot) || at(Tok::Question)) {
      Diagnostic d = expectedDiag("operator");
      d.message += " (only one '.field' may follow an expression: write (a.b).c)";
      report(std::move(d));
      throw ParseAbort{};
    }
    return f;
  }
  return e;
}

// Atom = "sum" Expr "for" VarName "in" Expr [ "if" Expr ]
//      | "(" ... ")"                        (parseParenAtom: (), (e), tuples, column vectors)
//      | Ident { "'" } [ "[" Expr { "," Expr } "]" { "'" } ]   (parseIdentAtom)
//      | "[" NumLit ".." NumLit "]"
//      | "typeOf" "(" Ident ")"
//      | ( "zeros" | "ones" ) "(" IntLit { "," IntLit } ")"
//      | Ground ;
ExprPtr Parser::parseAtom2015() {
  switch (tok().kind) {
    case Tok::KwSum:
      return parseSum();
    case Tok::LParen:
      return parseParenAtom();
    case Tok::Ident:
      return parseIdentAtom();
    case Tok::LBracket:
      if (isIntervalAhead()) return parseInterval();
      if (isNumber(peek(1).kind) && peek(2).kind == Tok::Dot) {
        Diagnostic d = expectedDiag("expression");
        d.message += " (QUIRK-13: '3..5' lexes as '3.' '.' '5'; write [3 .. 5] or [3.0..5.0])";
        report(std::move(d));
        throw ParseAbort{};
      }
      {
        Diagnostic d = expectedDiag("expression");
        d.message += " (vectors are written with parentheses in the 2015 dialect: (1, 2))";
        report(std::move(d));
        throw ParseAbort{};
      }
    case Tok::KwTypeOf: {
      Token kw = take();
      expect(Tok::LParen);
      if (!at(Tok::Ident)) fail("model name");
      auto e = std::make_unique<Expr>(ExprKind::TypeOf, kw.range);
      e->name.id = std::string(file_.slice(take().range));
      expect(Tok::RParen);
      e->range.end = prevEnd_;
      return e;
    }
    case Tok::KwZeros:
    case Tok::KwOnes:
      return parseZerosOnes();
    case Tok::Minus:
      if (!isNumber(peek(1).kind)) fail("expression");
      return parseLiteral();
    case Tok::IntLit:
    case Tok::FloatLit:
    case Tok::StringLit:
    case Tok::KwTrue:
    case Tok::KwFalse:
      return parseLiteral();
    case Tok::KwCross:
    case Tok::KwDot: {
      Diagnostic d = expectedDiag("expression");
      d.message += " ('cross' and 'dot' are infix operators in the 2015 dialect: u cross v)";
      report(std::move(d));
      throw ParseAbort{};
    }
    default:
      fail("expression");
  }
}

//   "(" ")"                                                  the empty vector
// | "(" Expr ")"                                             just Expr
// | "(" "(" Expr ")" "," "(" Expr ")" { "," "(" Expr ")" } ")"   a column (QUIRK-16)
// | "(" Expr "," Expr { "," Expr } ")"                         a vector
// | "(" Expr ")" "'" { "'" } [ "[" Expr { "," Expr } "]" ]     (e)' and (e)'[x] (section 6)
ExprPtr Parser::parseParenAtom() {
  DepthGuard depth(*this);
  depth.add();
  Token open = take();
  if (accept(Tok::RParen)) return vec({}, {open.range.begin, prevEnd_});
  std::vector<ExprPtr> items;
  bool allWrapped = true;  // every element written as "(" Expr ")" with one expression
  do {
    size_t start = pos_;
    ExprPtr e = parseExpr();
    bool wrapped = toks_[start].kind == Tok::LParen && pos_ > 0 &&
                   toks_[pos_ - 1].kind == Tok::RParen && matchingParen(start) == pos_ - 1 &&
                   e->range.begin != toks_[start].range.begin;
    allWrapped = allWrapped && wrapped;
    items.push_back(std::move(e));
  } while (accept(Tok::Comma));
  if (!at(Tok::RParen)) fail("',' or ')'");
  take();
  SourceRange r{open.range.begin, prevEnd_};
  if (items.size() == 1) {
    if (!at(Tok::Prime)) return std::move(items[0]);
    // (e)' ... : Parser.difExpr. Every prime is one derivative: of time, or, when a bracket
    // follows, partial with respect to each bracketed expression.
    ExprPtr e = std::move(items[0]);
    int primes = 0;
    while (accept(Tok::Prime)) ++primes;
    if (!at(Tok::LBracket)) return derivatives2016(std::move(e), primes, nullptr, r);
    take();
    std::vector<ExprPtr> wrt;
    if (at(Tok::RBracket)) fail("expression");
    parseArgs(wrt, Tok::RBracket);
    return derivatives2016(std::move(e), primes, &wrt, r);
  }
  if (allWrapped) {
    for (ExprPtr& e : items) {
      SourceRange er = e->range;
      std::vector<ExprPtr> one;
      one.push_back(std::move(e));
      e = vec(std::move(one), er);
    }
  }
  return vec(std::move(items), r);
}

// Ident { "'" } "[" Expr { "," Expr } "]" { "'" }    a partial derivative (QUIRK-17; section 6)
// | VarName [ Args ]                                 a name, a call, or indexing
ExprPtr Parser::parseIdentAtom() {
  uint32_t begin = tok().range.begin;
  Name n = parseVarName();
  if (at(Tok::LBracket)) {
    // Parser.difVar and Parser.lagrange: L'[q] is dif(L, q) with L unprimed, L''[q] twice,
    // L'[q, r] the vector of both, and primes after the bracket are time derivatives.
    Token lb = take();
    std::vector<ExprPtr> wrt;
    if (at(Tok::RBracket)) fail("expression");
    parseArgs(wrt, Tok::RBracket);
    SourceRange r{begin, prevEnd_};
    auto base = std::make_unique<Expr>(ExprKind::Var, SourceRange{begin, lb.range.begin});
    base->name = Name{n.id, 0};
    if (n.primes == 0) {
      // QUIRK-17: v[1] is just v (a derivative of order 0). Warn, it is never what was meant.
      warning(DiagKind::Other, {lb.range.begin, prevEnd_},
              "'" + n.str() + "[...]' is a derivative of order 0, i.e. just " + n.str() +
                  " (QUIRK-17); index with parentheses: " + n.str() + "(i)");
    }
    ExprPtr e = derivatives2016(std::move(base), n.primes, &wrt, r);
    int more = 0;
    while (accept(Tok::Prime)) ++more;
    return derivatives2016(std::move(e), more, nullptr, {begin, prevEnd_});
  }
  if (at(Tok::LParen)) {
    DepthGuard depth(*this);
    depth.add();
    take();
    auto e = std::make_unique<Expr>(ExprKind::Call, SourceRange{begin, begin});
    e->name = std::move(n);
    parseArgs(e->args, Tok::RParen);
    e->range.end = prevEnd_;
    return e;
  }
  auto e = std::make_unique<Expr>(ExprKind::Var, SourceRange{begin, prevEnd_});
  e->name = std::move(n);
  return e;
}

// The 2016 derivative notation (6.1) as the symbolic operators of L 14.3, marked so that no
// field can turn them into indexing: `primes` time derivatives ddt(ddt(e)) when `wrt` is null,
// else `primes` partials with respect to each element of `wrt` (a vector when there are several).
ExprPtr Parser::derivatives2016(ExprPtr e, int primes, std::vector<ExprPtr>* wrt, SourceRange r) {
  auto repeated = [&](ExprPtr x, const Expr* v) {
    for (int k = 0; k < primes; ++k) {
      auto d = std::make_unique<Expr>(ExprKind::Call, r);
      d->name = Name{v ? "partial" : "ddt", 0};
      d->text = kDerivativeNotation;
      d->args.push_back(std::move(x));
      if (v) d->args.push_back(v->clone());
      x = std::move(d);
    }
    return x;
  };
  if (!wrt) return repeated(std::move(e), nullptr);
  if (wrt->size() == 1) return repeated(std::move(e), wrt->front().get());
  std::vector<ExprPtr> elems;
  for (const ExprPtr& v : *wrt) elems.push_back(repeated(e->clone(), v.get()));
  return vec(std::move(elems), r);
}

// ( "zeros" | "ones" ) "(" IntLit { "," IntLit } ")"  -> nested vectors of the integers 0 / 1
ExprPtr Parser::parseZerosOnes() {
  Token kw = take();
  int value = kw.kind == Tok::KwOnes ? 1 : 0;
  expect(Tok::LParen);
  std::vector<int32_t> dims;
  do {
    if (!at(Tok::IntLit)) fail("integer literal");
    dims.push_back(take().ival);
  } while (accept(Tok::Comma));
  expect(Tok::RParen);
  SourceRange r{kw.range.begin, prevEnd_};
  double total = 1;
  for (int32_t d : dims) total *= d;
  if (total > 1e6 || dims.size() > 8) {
    error(DiagKind::Other, r, "zeros/ones: at most 1000000 elements");
    throw ParseAbort{};
  }
  std::function<ExprPtr(size_t)> build = [&](size_t k) -> ExprPtr {
    if (k == dims.size()) return intLit(value, r);
    std::vector<ExprPtr> v;
    for (int32_t i = 0; i < dims[k]; ++i) v.push_back(build(k + 1));
    return vec(std::move(v), r);
  };
  if (dims.size() == 1 && dims[0] == 1) {
    std::vector<ExprPtr> v;
    v.push_back(intLit(value, r));
    return vec(std::move(v), r);
  }
  return build(0);
}

// ---- _3D and _plot -----------------------------------------------------------------------------

// PlotList = "(" [ Expr { "," Expr } ] ")" ;   each element stored as its text (5.2)
ExprPtr Parser::parsePlotList() {
  Token open = expect(Tok::LParen);
  std::vector<ExprPtr> items;
  std::vector<PlotCheck> checks;
  if (!at(Tok::RParen)) {
    do {
      ExprPtr e = parseExpr();
      std::string text = plotText(*e, file_);
      if (e->kind != ExprKind::Var) {
        error(DiagKind::BadPlot, e->range,
              "The expression " + text +
                  " can not be plotted. Only variable names are supported in _plot.");
      } else {
        checks.push_back({text, e->range, {}});
      }
      items.push_back(stringLit(text, e->range));
    } while (accept(Tok::Comma));
  }
  expect(Tok::RParen);
  SourceRange r{open.range.begin, prevEnd_};
  for (PlotCheck& c : checks) c.listRange = r;
  plotChecks_.push_back(std::move(checks));
  return vec(std::move(items), r);
}

// FIX-25: the names of a _plot list must be variables of the model, each once.
void Parser::checkPlotNames(const ClassDecl& c) {
  for (const std::vector<PlotCheck>& list : plotChecks_) {
    std::vector<std::string> seen;
    for (const PlotCheck& pc : list) {
      bool known = pc.name == "className";
      for (const Param& p : c.params) known = known || p.name.str() == pc.name;
      for (const PrivateInit& pi : c.privates) known = known || pi.name.str() == pc.name;
      if (!known) {
        error(DiagKind::BadPlot, pc.range,
              "The variable name " + pc.name + " is not defined in model " + c.name + ".");
      } else if (std::find(seen.begin(), seen.end(), pc.name) != seen.end()) {
        error(DiagKind::BadPlot, pc.range,
              "There are duplicates for plotting in model " + c.name + ".");
      }
      seen.push_back(pc.name);
    }
  }
  plotChecks_.clear();
}

// AttrValue = Pair ( "+" | "-" ) Pair | Expr ;   Pair = "(" Expr "," Expr ")" | Expr ;
// A 2-tuple on the left of "+"/"-" (and a 2-tuple right of it) is widened to (a, b, 0).
ExprPtr Parser::parseAttrValue() {
  ExprPtr e = parseExpr();
  if (e->kind == ExprKind::Binary && (e->op == BinOp::Add || e->op == BinOp::Sub)) {
    auto isPair = [](const Expr& x) { return x.kind == ExprKind::Vector && x.args.size() == 2; };
    if (isPair(*e->args[0])) {
      for (ExprPtr& side : e->args) {
        if (isPair(*side)) side->args.push_back(intLit(0, side->range));
      }
    }
  }
  return e;
}

// ThreeD = "(" [ Shape { [ "," ] Shape } ] ")" ;
// With one shape the value is its entry, with several the vector of entries.
ExprPtr Parser::parseThreeD() {
  DepthGuard depth(*this);
  depth.add();
  Token open = expect(Tok::LParen);
  std::vector<ExprPtr> shapes;
  while (!at(Tok::RParen)) {
    shapes.push_back(parseShape());
    accept(Tok::Comma);
    if (at(Tok::EndOfFile)) fail("')'");
  }
  take();
  SourceRange r{open.range.begin, prevEnd_};
  if (shapes.size() == 1) return std::move(shapes[0]);
  return vec(std::move(shapes), r);
}

namespace {

enum class Shape3D { Box, Cylinder, Cone, Sphere, Text, Obj, Triangle };

struct ShapeName {
  std::string_view name;
  Shape3D kind;
};

constexpr ShapeName kShapes[] = {
    {"Box", Shape3D::Box},           {"Cylinder", Shape3D::Cylinder}, {"Cone", Shape3D::Cone},
    {"Sphere", Shape3D::Sphere},     {"Text", Shape3D::Text},         {"Obj", Shape3D::Obj},
    {"Triangle", Shape3D::Triangle},
};

constexpr std::string_view kAttributes[] = {"center",       "size",        "color",   "rotation",
                                            "transparency", "coordinates", "radius",  "length",
                                            "width",        "height",      "content", "points"};

}  // namespace

// Shape     = "(" ShapeBody ")" | ShapeBody ;
// ShapeBody = VarName { VarName "=" AttrValue } ;      (kind, then attributes; DIALECT-2015 2.5)
ExprPtr Parser::parseShape() {
  if (at(Tok::LParen)) {
    DepthGuard depth(*this);
    depth.add();
    take();
    ExprPtr e = parseShape();
    expect(Tok::RParen);
    return e;
  }
  if (!at(Tok::Ident)) fail("a 3D object (Box, Cylinder, Cone, Sphere, Text, Obj or Triangle)");
  Token kindTok = take();
  std::string kindName(file_.slice(kindTok.range));
  std::map<std::string, ExprPtr> attrs;  // QUIRK-18: the first of a repeated attribute counts
  while (at(Tok::Ident) && peek(1).kind == Tok::Equals) {
    Token an = take();
    std::string attr(file_.slice(an.range));
    take();
    ExprPtr v = parseAttrValue();
    if (std::find(std::begin(kAttributes), std::end(kAttributes), attr) == std::end(kAttributes)) {
      error(DiagKind::Bad3DAttribute, v->range, attr + " is not a valid _3D parameter");
      continue;
    }
    attrs.emplace(attr, std::move(v));
  }
  SourceRange whole{kindTok.range.begin, prevEnd_};
  const ShapeName* sn = nullptr;
  for (const ShapeName& s : kShapes) {
    if (s.name == kindName) sn = &s;
  }
  // The attribute errors are static errors, not syntax errors: report them and go on.
  if (!sn) {
    error(DiagKind::Bad3DAttribute, kindTok.range, "Unsupported 3D object " + kindName);
    return vec({}, whole);
  }
  const Shape3D kind = sn->kind;
  SourceRange dr = kindTok.range;  // defaults carry the kind's position

  auto take3 = [&](const char* a) -> ExprPtr {
    auto it = attrs.find(a);
    if (it == attrs.end()) return nullptr;
    ExprPtr e = std::move(it->second);
    attrs.erase(it);
    return e;
  };
  auto fail3 = [&](SourceRange r, std::string msg) {
    error(DiagKind::Bad3DAttribute, r, std::move(msg));
  };
  // A literal vector must have an allowed length and no string or boolean element.
  auto checkVector = [&](const char* a, const Expr& e, std::initializer_list<size_t> lengths) {
    if (e.kind == ExprKind::StringLit || e.kind == ExprKind::BoolLit) {
      fail3(e.range, std::string("Value of _3D parameter '") + a +
                         "' is not a valid vector: " + std::string(file_.slice(e.range)));
      return;
    }
    if (e.kind != ExprKind::Vector) return;
    bool lengthOk = std::find(lengths.begin(), lengths.end(), e.args.size()) != lengths.end();
    bool elemsOk = true;
    for (const ExprPtr& x : e.args)
      elemsOk = elemsOk && x->kind != ExprKind::StringLit && x->kind != ExprKind::BoolLit;
    if (!lengthOk || !elemsOk) {
      std::string allowed;
      for (size_t n : lengths) allowed += (allowed.empty() ? "" : " or ") + std::to_string(n);
      fail3(e.range, std::string("Value of _3D parameter '") + a + "' is not a valid vector of " +
                         allowed + " numbers: " + std::string(file_.slice(e.range)));
    }
  };
  auto notNumber = [&](const char* a, const Expr& e) {
    if (e.kind == ExprKind::StringLit || e.kind == ExprKind::BoolLit || e.kind == ExprKind::Vector)
      fail3(e.range, "_3D object " + kindName + "'s '" + a + "' parameter is not a number");
  };
  auto cannot = [&](const char* a) {
    auto it = attrs.find(a);
    if (it != attrs.end())
      fail3(it->second->range, "_3D object " + kindName + " can't have '" + a + "' parameter");
  };

  // Which attributes each kind accepts (7.1).
  bool cyl = kind == Shape3D::Cylinder || kind == Shape3D::Cone;
  if (!(cyl || kind == Shape3D::Sphere)) cannot("radius");
  if (!(cyl || kind == Shape3D::Box)) {
    cannot("length");
    cannot("width");
  }
  if (!(kind == Shape3D::Box || kind == Shape3D::Triangle)) cannot("height");
  if (!(kind == Shape3D::Text || kind == Shape3D::Obj)) cannot("content");
  if (kind == Shape3D::Triangle) cannot("size");
  if (kind != Shape3D::Triangle) cannot("points");

  ExprPtr center = take3("center");
  ExprPtr color = take3("color");
  ExprPtr rotation = take3("rotation");
  ExprPtr coords = take3("coordinates");
  ExprPtr transp = take3("transparency");
  if (center) checkVector("center", *center, {2, 3});
  if (color) checkVector("color", *color, {3});
  if (rotation && !isNumberLit(*rotation)) checkVector("rotation", *rotation, {1, 3});
  if (coords && coords->kind != ExprKind::Var && coords->kind != ExprKind::Field &&
      coords->kind != ExprKind::Call) {
    static constexpr std::string_view kCoords[] = {"Global", "global", "Camera", "camera"};
    if (coords->kind != ExprKind::StringLit ||
        std::find(std::begin(kCoords), std::end(kCoords), coords->text) == std::end(kCoords))
      fail3(coords->range, "_3D object " + kindName + "'s 'coordinates' parameter is not correct");
  }
  if (transp && (transp->kind == ExprKind::StringLit || transp->kind == ExprKind::BoolLit ||
                 transp->kind == ExprKind::Vector))
    fail3(transp->range, "_3D object " + kindName +
                             "'s 'transparency' parameter should either be a float number "
                             "between 0 to 1 or negative value");
  for (const char* a : {"radius", "length", "width", "height"}) {
    auto it = attrs.find(a);
    if (it != attrs.end()) notNumber(a, *it->second);
  }
  if (!center) center = ints3(0, 0, 0, dr);
  if (!color) color = ints3(1, 1, 1, dr);
  if (!rotation) rotation = ints3(0, 0, 0, dr);
  if (!coords) coords = stringLit("Global", dr);
  if (!transp) transp = floatLit(-1.0, "-1.0", dr);

  // "Given" means written and different from the default expression (QUIRK-19).
  auto given = [&](const ExprPtr& e, const Expr& def) { return e && !equalExpr(*e, def); };
  ExprPtr size;
  std::vector<ExprPtr> extra;  // content (Text, Obj) or height (Triangle)
  ExprPtr points;
  switch (kind) {
    case Shape3D::Box: {
      ExprPtr s = take3("size"), l = take3("length"), w = take3("width"), h = take3("height");
      ExprPtr d = floatLit(0.4, "0.4", dr);
      if (s) checkVector("size", *s, {2, 3});
      if (s && (s->kind == ExprKind::StringLit || s->kind == ExprKind::BoolLit))
        fail3(s->range,
              "_3D object Box size parameter can't be " + std::string(file_.slice(s->range)));
      ExprPtr sd;
      {
        std::vector<ExprPtr> v;
        for (int i = 0; i < 3; ++i) v.push_back(floatLit(0.4, "0.4", dr));
        sd = vec(std::move(v), dr);
      }
      bool comps = given(l, *d) || given(w, *d) || given(h, *d);
      if (given(s, *sd) && comps) fail3(whole, "Conflicting size for Box");
      if (s && !comps) {
        size = std::move(s);
      } else {
        std::vector<ExprPtr> v;
        v.push_back(l ? std::move(l) : floatLit(0.4, "0.4", dr));
        v.push_back(w ? std::move(w) : floatLit(0.4, "0.4", dr));
        v.push_back(h ? std::move(h) : floatLit(0.4, "0.4", dr));
        size = vec(std::move(v), dr);
      }
      break;
    }
    case Shape3D::Cylinder:
    case Shape3D::Cone: {
      ExprPtr s = take3("size"), rad = take3("radius"), len = take3("length");
      take3("width");
      if (s) checkVector("size", *s, {2});
      if (s && (s->kind == ExprKind::StringLit || s->kind == ExprKind::BoolLit))
        fail3(s->range, "_3D object " + kindName + " size parameter can't be " +
                            std::string(file_.slice(s->range)));
      ExprPtr rd = floatLit(0.2, "0.2", dr), ld = floatLit(0.4, "0.4", dr);
      bool comps = given(rad, *rd) || given(len, *ld);
      std::vector<ExprPtr> sdv;
      sdv.push_back(floatLit(0.4, "0.4", dr));
      sdv.push_back(floatLit(0.2, "0.2", dr));
      ExprPtr sd = vec(std::move(sdv), dr);
      if (given(s, *sd) && comps) fail3(whole, "Conflicting size for " + kindName);
      if (s && !comps) {
        // The user writes (length, radius); the stored value is (radius, length), but only a
        // literal vector is reversed (QUIRK-19).
        if (s->kind == ExprKind::Vector && s->args.size() == 2) std::swap(s->args[0], s->args[1]);
        size = std::move(s);
      } else {
        std::vector<ExprPtr> v;
        v.push_back(rad ? std::move(rad) : floatLit(0.2, "0.2", dr));
        v.push_back(len ? std::move(len) : floatLit(0.4, "0.4", dr));
        size = vec(std::move(v), dr);
      }
      break;
    }
    case Shape3D::Sphere:
    case Shape3D::Text:
    case Shape3D::Obj: {
      ExprPtr s = take3("size");
      ExprPtr rad = kind == Shape3D::Sphere ? take3("radius") : nullptr;
      if (s && (s->kind == ExprKind::Vector || s->kind == ExprKind::StringLit ||
                s->kind == ExprKind::BoolLit))
        fail3(s->range, "_3D object " + kindName + " size parameter can't be " +
                            std::string(file_.slice(s->range)));
      ExprPtr d = floatLit(0.2, "0.2", dr);
      if (given(s, *d) && given(rad, *d)) fail3(whole, "Conflicting size for " + kindName);
      size = given(rad, *d) ? std::move(rad) : s ? std::move(s) : floatLit(0.2, "0.2", dr);
      if (kind != Shape3D::Sphere) {
        ExprPtr content = take3("content");
        if (kind == Shape3D::Obj && content && isLiteral(*content) &&
            content->kind != ExprKind::StringLit)
          fail3(content->range, "_3D object Obj's 'content' parameter is not a string");
        extra.push_back(content ? std::move(content) : stringLit(" ", dr));
      }
      break;
    }
    case Shape3D::Triangle: {
      points = take3("points");
      ExprPtr h = take3("height");
      if (points) checkVector("points", *points, {3});
      if (!points) {
        std::vector<ExprPtr> v;
        v.push_back(ints3(0, 0, 0, dr));
        v.push_back(ints3(1, 0, 0, dr));
        v.push_back(ints3(0, 1, 0, dr));
        points = vec(std::move(v), dr);
      }
      extra.push_back(h ? std::move(h) : floatLit(0.4, "0.4", dr));
      break;
    }
  }
  std::vector<ExprPtr> entry;
  entry.push_back(stringLit(kind == Shape3D::Obj ? "OBJ" : kindName, kindTok.range));
  entry.push_back(std::move(center));
  entry.push_back(kind == Shape3D::Triangle ? std::move(points) : std::move(size));
  entry.push_back(std::move(color));
  entry.push_back(std::move(rotation));
  if (kind == Shape3D::Text || kind == Shape3D::Obj) entry.push_back(std::move(extra[0]));
  entry.push_back(std::move(coords));
  entry.push_back(std::move(transp));
  if (kind == Shape3D::Triangle) entry.push_back(std::move(extra[0]));
  return vec(std::move(entry), whole);
}

}  // namespace acumen::parse_detail
