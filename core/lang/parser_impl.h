// The parser's implementation class, shared by parser.cpp (the 2013 grammar, spec section 3 and
// EXT 14.3) and parser2015.cpp (the 2015 grammar, DIALECT-2015 1.6-1.9). Internal to core/lang.
//
// Two counters drive error handling:
//  * depth_ bounds the nesting (parser.h); it is released by RAII guards, also while an
//    error unwinds;
//  * openEnds_ counts the constructs closed by 'end' (if, switch, for, let, implicit,
//    private) that were entered and not yet closed. A recovery point remembers its value, so
//    after an error it knows how many 'end's still belong to the construct that failed and
//    skips past them.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/lang/lexer.h"
#include "core/lang/parser.h"
#include "core/support/limits.h"

namespace acumen::parse_detail {

using namespace prec;

inline constexpr const char* kStopMessage = "too many errors; stopping here";

struct ParseAbort {};  // a syntax error: unwind to the nearest recovery point
struct ParseStop {};   // too many errors: unwind to the top

struct BinaryOpInfo {
  Tok tok;
  BinOp op;
  int level;
  const char* call = nullptr;  // 2015 `u cross v`, `u dot v`: the call cross(u, v), dot(u, v)
};

// The one precedence table (spec 3.4). Every level is left-associative except kRange.
inline constexpr BinaryOpInfo kBinaryOps[] = {
    {Tok::OrOr, BinOp::Or, kOr},
    {Tok::AndAnd, BinOp::And, kAnd},
    {Tok::Pipe, BinOp::BitOr, kBitOr},
    {Tok::Amp, BinOp::BitAnd, kBitAnd},
    {Tok::EqEq, BinOp::Eq, kEquality},
    {Tok::Neq, BinOp::Neq, kEquality},
    {Tok::Lt, BinOp::Lt, kRelational},
    {Tok::Gt, BinOp::Gt, kRelational},
    {Tok::Le, BinOp::Le, kRelational},
    {Tok::Ge, BinOp::Ge, kRelational},
    {Tok::Shl, BinOp::Shl, kShift},
    {Tok::Shr, BinOp::Shr, kShift},
    {Tok::Colon, BinOp::Add /* unused: ranges are ExprKind::Range */, kRange},
    {Tok::Plus, BinOp::Add, kAdditive},
    {Tok::Minus, BinOp::Sub, kAdditive},
    {Tok::DotPlus, BinOp::EAdd, kAdditive},
    {Tok::DotMinus, BinOp::ESub, kAdditive},
    {Tok::Star, BinOp::Mul, kMultiplicative},
    {Tok::Slash, BinOp::Div, kMultiplicative},
    {Tok::DotStar, BinOp::EMul, kMultiplicative},
    {Tok::DotSlash, BinOp::EDiv, kMultiplicative},
    {Tok::Percent, BinOp::Mod, kMultiplicative},
    {Tok::Caret, BinOp::Pow, kPower},
    {Tok::DotCaret, BinOp::EPow, kPower},
    {Tok::PlusMinus, BinOp::PlusMinus, kPlusMinus},
};

inline const BinaryOpInfo* binaryOpFor(Tok k) {
  for (const BinaryOpInfo& i : kBinaryOps) {
    if (i.tok == k) return &i;
  }
  return nullptr;
}

inline bool isNumber(Tok k) {
  return k == Tok::IntLit || k == Tok::FloatLit;
}

// Constructs closed by 'end'; the error-recovery skipper keeps them balanced.
inline bool opensEnd(Tok k) {
  return k == Tok::KwIf || k == Tok::KwSwitch || k == Tok::KwFor || k == Tok::KwLet ||
         k == Tok::KwImplicit || k == Tok::KwPrivate;
}

class Parser {
 public:
  Parser(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts,
         Dialect dialect = Dialect::Acumen2013)
      : file_(file), diags_(diags), opts_(opts), d15_(dialect == Dialect::Acumen2015) {
    LexOptions lo;
    lo.ext = opts.ext;
    lo.dialect2015 = d15_;
    lo.maxErrors = opts.maxErrors;
    size_t before = diags.errorCount();
    toks_ = tokenize(file, diags, lo);
    errors_ = lexErrors_ = diags.errorCount() - before;
  }

  size_t errors() const { return errors_; }
  size_t warnings() const { return warnings_; }

  // Program = { ClassDecl } ;
  void parseProgram(Program& prog) {
    try {
      parseDirectives(prog);
      while (!at(Tok::EndOfFile)) {
        if (!at(Tok::KwClass)) {
          try {
            if (at(Tok::Ident) && file_.slice(tok().range) == "model") mixedDialect(prog);
            fail(prog.classes.empty() ? "'class' or 'model'" : "'class'");
          } catch (ParseAbort&) {
          }
          take();
          skipToClass();
          continue;
        }
        ClassDecl c;
        size_t savedOpen = openEnds_;
        if (!firstDef_.has_value()) firstDef_ = tok().range;
        try {
          parseClass(c);
        } catch (ParseAbort&) {
          openEnds_ = savedOpen;
          skipToClass();
        }
        prog.classes.push_back(std::move(c));
      }
    } catch (ParseStop&) {
    }
  }

  ExprPtr parseWholeExpression() {
    size_t before = errors_;
    ExprPtr e;
    try {
      e = parseExpr();
      if (!at(Tok::EndOfFile)) fail("end of input");
    } catch (ParseAbort&) {
    } catch (ParseStop&) {
    }
    return errors_ == before ? std::move(e) : nullptr;
  }

  // ---- the 2015 dialect (parser2015.cpp) ---------------------------------------------------

  // File = [ "#semantics" String ] { "#include" String } ... ;   (both dialects)
  void parseDirectives(Program& prog);
  // ... { Model } ;
  void parseProgram2015(Program& prog);

 private:
  [[noreturn, gnu::noinline]] void mixedDialect(const Program& prog);
  void skipToModel();
  void parseModel(ClassDecl& c);
  PrivateInit parseInit2015(ClassDecl& c);
  void parseActions(std::vector<StmtPtr>& out);
  bool atActionsEnd() const;
  void recoverAction();
  StmtPtr parseAction();
  void parseBranch(std::vector<StmtPtr>& out);
  bool parenthesisedActionsAhead() const;
  StmtPtr parseIf2015();
  StmtPtr parseForeach();
  StmtPtr parseMatch();
  ExprPtr parseLabel();
  ExprPtr parseCreate2015();
  StmtPtr parseAssign2015(ExprPtr target);
  ExprPtr parseThreeD();
  ExprPtr parseShape();
  ExprPtr parseAttrValue();
  ExprPtr parsePlotList();
  ExprPtr parseExpr2015();
  ExprPtr parseLet2015();
  ExprPtr parseUnary2015();
  ExprPtr parseCall2015();
  ExprPtr parseAccess2015();
  ExprPtr parseAtom2015();
  ExprPtr parseParenAtom();
  ExprPtr parseIdentAtom();
  ExprPtr derivatives2016(ExprPtr e, int primes, std::vector<ExprPtr>* wrt, SourceRange r);
  ExprPtr parseZerosOnes();
  ExprPtr indexExpr(ExprPtr base, SourceRange r);
  size_t matchingParen(size_t open) const;
  void checkPlotNames(const ClassDecl& c);

  struct PlotCheck {
    std::string name;
    SourceRange range;
    SourceRange listRange;
  };
  std::vector<std::vector<PlotCheck>> plotChecks_;  // per _plot list of the current model
  std::optional<SourceRange> firstDef_;             // the first class/model: fixes the dialect
  unsigned actionParens_ = 0;  // enclosing "( Actions )" and "match ... [ ... ]" being parsed

  const BinaryOpInfo* opFor(Tok k) const;

 private:
  // ---- tokens -------------------------------------------------------------------------------

  const Token& tok() const { return toks_[pos_]; }
  const Token& peek(size_t k) const { return toks_[std::min(pos_ + k, toks_.size() - 1)]; }
  bool at(Tok k) const { return tok().kind == k; }

  Token take() {
    Token t = toks_[pos_];
    if (pos_ + 1 < toks_.size()) ++pos_;
    prevEnd_ = t.range.end;
    return t;
  }

  bool accept(Tok k) {
    if (!at(k)) return false;
    take();
    return true;
  }

  Token expect(Tok k) {
    if (!at(k)) failExpecting(k);
    return take();
  }

  // The 'end' of a construct opened by `opener` (for the note of a missing 'end').
  Token expectEnd(const Token& opener) {
    if (at(Tok::KwEnd)) return take();
    failEnd(opener);
  }

  [[noreturn, gnu::noinline]] void failEnd(const Token& opener) {
    Diagnostic d = expectedDiag("'end'");
    d.notes.push_back(
        {opener.range, std::string("to match this '") + tokenSpelling(opener.kind) + "'"});
    report(std::move(d));
    throw ParseAbort{};
  }

  // ---- diagnostics --------------------------------------------------------------------------

  std::string describe(const Token& t) const {
    switch (t.kind) {
      case Tok::EndOfFile:
        return "end of file";
      case Tok::Ident:
      case Tok::IntLit:
      case Tok::FloatLit: {
        std::string s(file_.slice(t.range));
        if (s.size() > 24) s = s.substr(0, 21) + "...";
        return "'" + s + "'";
      }
      case Tok::StringLit: {
        std::string s(file_.slice(t.range));
        if (s.size() > 24) s = s.substr(0, 21) + "...";
        return "string " + s;
      }
      default:
        return std::string("'") + tokenSpelling(t.kind) + "'";
    }
  }

  // Where an error about the current token goes: the token itself, or just after the last
  // token when the file ended (so the caret is not on an empty last line).
  SourceRange errorRange() const {
    if (at(Tok::EndOfFile)) return {prevEnd_, prevEnd_};
    return tok().range;
  }

  [[gnu::noinline]] Diagnostic expectedDiag(const std::string& what) const {
    Diagnostic d;
    d.severity = Severity::Error;
    d.kind = DiagKind::Expected;
    d.range = errorRange();
    d.message = what + " expected but " + describe(tok()) + " found";
    // QUIRK-1: "1e5" lexes as 1 followed by the name e5. Say why.
    if (pos_ > 0 && toks_[pos_ - 1].kind == Tok::IntLit && at(Tok::Ident) &&
        toks_[pos_ - 1].range.end == tok().range.begin) {
      std::string_view id = file_.slice(tok().range);
      if (id[0] == 'e' || id[0] == 'E') {
        d.message += " (an exponent needs a decimal point: write 1.0e5, not 1e5)";
      }
    }
    return d;
  }

  [[gnu::noinline]] void report(Diagnostic d) {
    if (d.severity == Severity::Warning) {
      ++warnings_;
      diags_.add(std::move(d));
      return;
    }
    // Two errors at one spot (e.g. at the end of the file, where several constructs miss
    // their 'end') say nothing new: keep the first.
    if (d.kind == DiagKind::Expected && d.range.begin == lastErrorAt_) return;
    if (d.kind == DiagKind::Expected) lastErrorAt_ = d.range.begin;
    // The lexer has its own budget; this one counts syntax errors only.
    if (errors_ - lexErrors_ >= opts_.maxErrors) {
      diags_.error(DiagKind::Other, d.range, kStopMessage);
      ++errors_;
      throw ParseStop{};
    }
    ++errors_;
    diags_.add(std::move(d));
  }

  void error(DiagKind kind, SourceRange r, std::string msg) {
    report(Diagnostic{Severity::Error, kind, r, std::move(msg), {}});
  }

  void warning(DiagKind kind, SourceRange r, std::string msg) {
    report(Diagnostic{Severity::Warning, kind, r, std::move(msg), {}});
  }

  // "<what> expected but <token> found", then unwind to the nearest recovery point.
  // Out of line, so that the strings of a message do not enlarge the stack frames of the
  // recursive parse functions (the depth bound is only useful if each level is small).
  [[noreturn, gnu::noinline]] void failExpecting(Tok k) {
    fail(std::string("'") + tokenSpelling(k) + "'");
  }

  [[noreturn, gnu::noinline]] void fail(const char* what) { fail(std::string(what)); }

  // QUIRK-5: nothing that binds tighter than ':' may follow a range.
  [[noreturn, gnu::noinline]] void failAfterRange() {
    Diagnostic d = expectedDiag("end of range");
    d.message += " (the operands after ':' are multiplicative: write 0:(n-1), not 0:n-1)";
    report(std::move(d));
    throw ParseAbort{};
  }

  // Spec 3.4: a primary takes one ".field"; a.b.c and a.p(0) are syntax errors.
  [[noreturn, gnu::noinline]] void failAfterField() {
    Diagnostic d = expectedDiag("operator");
    d.message += at(Tok::Dot) ? " (only one '.field' may follow a primary: write "
                                "let v = a.b in v.c end)"
                              : " (a field of another object cannot be indexed directly: "
                                "write let v = a.p in v(0) end)";
    report(std::move(d));
    throw ParseAbort{};
  }

  [[noreturn, gnu::noinline]] void fail(const std::string& what) {
    report(expectedDiag(what));
    throw ParseAbort{};
  }

  // ---- depth --------------------------------------------------------------------------------

  struct DepthGuard {
    Parser& p;
    unsigned n = 0;
    explicit DepthGuard(Parser& parser) : p(parser) {}
    void add() {
      if (p.depth_ >= p.opts_.maxDepth) {
        p.error(DiagKind::NestingTooDeep, p.errorRange(),
                "expression nested too deeply (more than " + std::to_string(p.opts_.maxDepth) +
                    " levels; " + limitSetting("max-nesting-depth") + ")");
        throw ParseAbort{};
      }
      ++p.depth_;
      ++n;
    }
    ~DepthGuard() { p.depth_ -= n; }
    DepthGuard(const DepthGuard&) = delete;
    DepthGuard& operator=(const DepthGuard&) = delete;
  };

  // ---- recovery -----------------------------------------------------------------------------

  // Skips tokens after an error. `open` 'end's still belong to constructs that failed; they
  // are skipped with everything inside them. Stops before ';' (unless !stopAtSemi), 'else',
  // 'case', a free 'end', 'class' and the end of the file; or right after the 'end' that
  // closes the last open construct. A `sum`'s own `for` and `if` do not open anything.
  void skip(size_t open, bool stopAtSemi = true) {
    int sumFors = 0, sumIfs = 0;
    while (!at(Tok::EndOfFile) && !at(Tok::KwClass)) {
      Tok k = tok().kind;
      if (k == Tok::KwSum) {
        ++sumFors;
      } else if (k == Tok::KwFor && sumFors > 0) {
        --sumFors;
        ++sumIfs;
      } else if (k == Tok::KwIf && sumIfs > 0) {
        --sumIfs;
      } else if (opensEnd(k)) {
        ++open;
      } else if (k == Tok::KwEnd) {
        sumFors = sumIfs = 0;
        if (open == 0) return;
        take();
        if (--open == 0) return;
        continue;
      } else if (open == 0 && (k == Tok::KwElse || k == Tok::KwCase)) {
        return;
      } else if (k == Tok::Semi) {
        sumFors = sumIfs = 0;
        if (open == 0 && stopAtSemi) return;
      }
      take();
    }
  }

  void skipToClass() {
    while (!at(Tok::EndOfFile) && !at(Tok::KwClass)) take();
  }

  // ---- names --------------------------------------------------------------------------------

  // VarName = Ident { "'" } ;
  Name parseVarName(SourceRange* range = nullptr) {
    if (!at(Tok::Ident)) fail("variable name");
    Token id = take();
    Name n{std::string(file_.slice(id.range)), 0};
    while (at(Tok::Prime)) {
      take();
      ++n.primes;
    }
    if (range) *range = {id.range.begin, prevEnd_};
    return n;
  }

  // ---- classes ------------------------------------------------------------------------------

  // ClassDecl = "class" Ident "(" [ VarName { "," VarName } ] ")" [ PrivateSec ] StmtSeq "end" ;
  void parseClass(ClassDecl& c) {
    Token kw = take();
    c.range = kw.range;
    if (!at(Tok::Ident)) fail("class name");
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
    if (at(Tok::KwPrivate)) parsePrivate(c);
    parseStmtSeq(c.body);
    expectEnd(kw);
    c.range.end = prevEnd_;
  }

  // PrivateSec = "private" [ Init { ";" Init } ] [ ";" ] "end" ;
  void parsePrivate(ClassDecl& c) {
    Token kw = take();
    c.hasPrivate = true;
    ++openEnds_;
    auto atEnd = [&] { return at(Tok::KwEnd) || at(Tok::KwClass) || at(Tok::EndOfFile); };
    bool first = true;
    while (!atEnd()) {
      size_t startPos = pos_;
      if (at(Tok::Semi)) {
        // Only "private ; end" may have a ';' with no initialiser before it.
        if (first && peek(1).kind == Tok::KwEnd) {
          take();
          break;
        }
        error(DiagKind::Expected, tok().range, "initialiser expected but ';' found");
        take();
        continue;
      }
      first = false;
      size_t savedOpen = openEnds_;
      try {
        c.privates.push_back(parseInit());
      } catch (ParseAbort&) {
        size_t open = openEnds_ - savedOpen;
        openEnds_ = savedOpen;
        skip(open);
      }
      if (accept(Tok::Semi) || atEnd()) continue;
      try {
        fail("';' or 'end'");
      } catch (ParseAbort&) {
        skip(0);
        accept(Tok::Semi);
      }
      if (pos_ == startPos) take();  // a stray 'else' or 'case' here
    }
    expectEnd(kw);
    --openEnds_;
  }

  // Init = VarName ":=" ( CreateExpr | Expr ) ;
  PrivateInit parseInit() {
    PrivateInit init;
    init.name = parseVarName(&init.nameRange);
    expect(Tok::ColonEq);
    init.value = at(Tok::KwCreate) ? parseCreate() : parseExpr();
    init.range = {init.nameRange.begin, prevEnd_};
    return init;
  }

  // ---- statements ---------------------------------------------------------------------------

  // Tokens that end a statement sequence (its FOLLOW set, plus 'class' for recovery).
  bool atSeqEnd() const {
    Tok k = tok().kind;
    return k == Tok::KwEnd || k == Tok::KwElse || k == Tok::KwCase || k == Tok::KwClass ||
           k == Tok::EndOfFile;
  }

  bool canStartExpr(Tok k) const {
    switch (k) {
      case Tok::Ident:
      case Tok::IntLit:
      case Tok::FloatLit:
      case Tok::StringLit:
      case Tok::KwTrue:
      case Tok::KwFalse:
      case Tok::LParen:
      case Tok::LBracket:
      case Tok::Minus:
      case Tok::KwSum:
      case Tok::KwType:
      case Tok::KwLet:
        return true;
      default:
        return false;
    }
  }

  bool canStartStmt(Tok k) const {
    switch (k) {
      case Tok::KwIf:
      case Tok::KwSwitch:
      case Tok::KwFor:
      case Tok::KwCreate:
      case Tok::KwTerminate:
      case Tok::KwMove:
      case Tok::KwImplicit:
      case Tok::KwLagrange:
        return true;
      default:
        return canStartExpr(k);
    }
  }

  // StmtSeq = [ Stmt { ";" Stmt } ] [ ";" ] ;
  void parseStmtSeq(std::vector<StmtPtr>& out) {
    bool first = true;
    while (!atSeqEnd()) {
      if (at(Tok::Semi)) {
        // "[ ';' ]" alone is a valid (empty) sequence; two ';' in a row are not.
        Tok next = peek(1).kind;
        if (first && (next == Tok::KwEnd || next == Tok::KwElse || next == Tok::KwCase ||
                      next == Tok::EndOfFile)) {
          take();
          return;
        }
        error(DiagKind::Expected, tok().range, "statement expected but ';' found");
        take();
        continue;
      }
      first = false;
      size_t savedOpen = openEnds_;
      bool recovered = false;
      try {
        out.push_back(parseStmt());
      } catch (ParseAbort&) {
        size_t open = openEnds_ - savedOpen;
        openEnds_ = savedOpen;
        skip(open);
        recovered = true;
      }
      if (accept(Tok::Semi) || atSeqEnd()) continue;
      if (recovered) continue;  // the skip ended after an 'end'; resume with what follows
      StmtKind last = out.back()->kind;
      bool endsWithEnd = last == StmtKind::If || last == StmtKind::Switch || last == StmtKind::For;
      if (endsWithEnd && !opts_.strict2013 && canStartStmt(tok().kind)) {
        // FIX-1: a missing ';' directly after the 'end' of an if, switch or for.
        warning(DiagKind::MissingSemicolonAccepted, {prevEnd_, prevEnd_},
                "missing ';' after 'end' accepted (2013 requires ';' between statements)");
        continue;
      }
      try {
        fail("';'");
      } catch (ParseAbort&) {
        skip(0);
        accept(Tok::Semi);
      }
    }
  }

  // Stmt = IfStmt | SwitchStmt | ForStmt | CreateExpr | "terminate" Expr | "move" Expr Expr
  //      | Expr ":=" ( CreateExpr | Expr ) | Expr "=" Expr | Expr "=[t]" Expr | Expr "=[i]" Expr
  //      | ImplicitStmt | LagrangeStmt                                                (EXT)
  StmtPtr parseStmt() {
    DepthGuard depth(*this);
    depth.add();
    switch (tok().kind) {
      case Tok::KwIf:
        return parseIf();
      case Tok::KwSwitch:
        return parseSwitch();
      case Tok::KwFor:
        return parseFor();
      case Tok::KwCreate: {
        ExprPtr e = parseCreate();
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
        s->exprs.push_back(parseExpr());
        s->exprs.push_back(parseExpr());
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
    if (!canStartExpr(tok().kind)) fail("statement");
    return parseAssign();
  }

  // Expr ( ":=" ( CreateExpr | Expr ) | "=" Expr | "=[t]" Expr | "=[i]" Expr )
  StmtPtr parseAssign() {
    ExprPtr target = parseExpr();
    AssignKind kind;
    switch (tok().kind) {
      case Tok::ColonEq:
        kind = AssignKind::Discrete;
        break;
      case Tok::Equals:
        kind = AssignKind::Continuous;
        break;
      case Tok::EqT:
        kind = AssignKind::EqT;
        break;
      case Tok::EqI:
        kind = AssignKind::EqI;
        break;
      default:
        fail("':=' or '='");
    }
    take();
    ExprPtr value = kind == AssignKind::Discrete && at(Tok::KwCreate) ? parseCreate() : parseExpr();
    auto s = std::make_unique<Stmt>(StmtKind::Assign, SourceRange{target->range.begin, prevEnd_});
    s->assign = kind;
    s->exprs.push_back(std::move(target));
    s->exprs.push_back(std::move(value));
    return s;
  }

  // IfStmt = "if" Expr StmtSeq [ "else" StmtSeq ] "end" ;
  StmtPtr parseIf() {
    Token kw = take();
    ++openEnds_;
    auto s = std::make_unique<Stmt>(StmtKind::If, kw.range);
    s->exprs.push_back(parseExpr());
    parseStmtSeq(s->body);
    if (accept(Tok::KwElse)) {
      s->hasElse = true;
      parseStmtSeq(s->elseBody);
    }
    expectEnd(kw);
    --openEnds_;
    s->range.end = prevEnd_;
    return s;
  }

  // SwitchStmt = "switch" Expr { Clause } "end" ;
  // Clause     = "case" Ground [ "claim" Expr ] StmtSeq ;
  StmtPtr parseSwitch() {
    Token kw = take();
    ++openEnds_;
    auto s = std::make_unique<Stmt>(StmtKind::Switch, kw.range);
    s->exprs.push_back(parseExpr());
    while (at(Tok::KwCase)) {
      SwitchCase c;
      Token ck = take();
      c.range = ck.range;
      size_t savedOpen = openEnds_;
      try {
        c.label = parseGround();
        if (accept(Tok::KwClaim)) c.claim = parseExpr();
      } catch (ParseAbort&) {
        size_t open = openEnds_ - savedOpen;
        openEnds_ = savedOpen;
        skip(open, /*stopAtSemi=*/false);
      }
      parseStmtSeq(c.body);
      c.range.end = prevEnd_;
      s->cases.push_back(std::move(c));
    }
    if (!at(Tok::KwEnd)) fail("'case' or 'end'");
    take();
    --openEnds_;
    s->range.end = prevEnd_;
    return s;
  }

  // Ground = [ "-" ] IntLit | [ "-" ] FloatLit | StringLit | "true" | "false" ;
  ExprPtr parseGround() {
    switch (tok().kind) {
      case Tok::Minus:
        if (isNumber(peek(1).kind)) return parseLiteral();
        break;
      case Tok::IntLit:
      case Tok::FloatLit:
      case Tok::StringLit:
      case Tok::KwTrue:
      case Tok::KwFalse:
        return parseLiteral();
      default:
        break;
    }
    fail("literal");
  }

  // ForStmt = "for" VarName "=" Expr StmtSeq "end" ;
  StmtPtr parseFor() {
    Token kw = take();
    ++openEnds_;
    auto s = std::make_unique<Stmt>(StmtKind::For, kw.range);
    SourceRange nr;
    s->name = parseVarName(&nr);
    s->nameRanges.push_back(nr);
    expect(Tok::Equals);
    s->exprs.push_back(parseExpr());
    parseStmtSeq(s->body);
    expectEnd(kw);
    --openEnds_;
    s->range.end = prevEnd_;
    return s;
  }

  // ImplicitStmt = "implicit" VarName { "," VarName } EqSeq "end" ;        (EXT, 14.3)
  // EqSeq        = Equation { ";" Equation } [ ";" ] ;
  // Equation     = Expr "=" Expr ;
  StmtPtr parseImplicit() {
    Token kw = take();
    ++openEnds_;
    auto s = std::make_unique<Stmt>(StmtKind::Implicit, kw.range);
    do {
      SourceRange nr;
      s->names.push_back(parseVarName(&nr));
      s->nameRanges.push_back(nr);
    } while (accept(Tok::Comma));
    do {
      if (!canStartExpr(tok().kind)) fail("equation");
      s->exprs.push_back(parseExpr());
      expect(Tok::Equals);
      s->exprs.push_back(parseExpr());
    } while (accept(Tok::Semi) && !at(Tok::KwEnd));
    expectEnd(kw);
    --openEnds_;
    s->range.end = prevEnd_;
    return s;
  }

  // LagrangeStmt = "lagrange" Expr "over" VarName { "," VarName }    (2015: "over" "(" ... ")")
  //                [ "forces" Expr { "," Expr } ]                              (EXT, 14.3)
  //                [ "dissipation" Expr ]                          (issue 15: Rayleigh R)
  //                [ "subject" "to" Expr { "," Expr } ] ;   (issue 15: holonomic c_k(q) = 0)
  // `dissipation`, `subject` and `to` are words only here: after a complete list an
  // identifier cannot continue the statement, so no program that parsed before changes.
  StmtPtr parseLagrange() {
    Token kw = take();
    auto s = std::make_unique<Stmt>(StmtKind::Lagrange, kw.range);
    s->exprs.push_back(parseExpr());
    expect(Tok::KwOver);
    // In the 2015 dialect ',' separates actions, so several coordinates (and forces) are
    // written in parentheses: lagrange L over (q1, q2) forces (f1, f2).
    bool paren = d15_ && accept(Tok::LParen);
    do {
      SourceRange nr;
      s->names.push_back(parseVarName(&nr));
      s->nameRanges.push_back(nr);
    } while ((paren || !d15_) && accept(Tok::Comma));
    if (paren) expect(Tok::RParen);
    if (accept(Tok::KwForces)) {
      bool fparen = d15_ && accept(Tok::LParen);
      do {
        s->exprs.push_back(parseExpr());
      } while ((fparen || !d15_) && accept(Tok::Comma));
      if (fparen) expect(Tok::RParen);
    }
    if (atWord("dissipation")) {
      take();
      s->dissipation = parseExpr();
    }
    if (atWord("subject")) {
      take();
      if (!atWord("to")) fail("'to' after 'subject'");
      take();
      bool cparen = d15_ && accept(Tok::LParen);
      do {
        s->constraints.push_back(parseExpr());
      } while ((cparen || !d15_) && accept(Tok::Comma));
      if (cparen) expect(Tok::RParen);
    }
    s->range.end = prevEnd_;
    return s;
  }

  bool atWord(std::string_view w) { return at(Tok::Ident) && file_.slice(tok().range) == w; }

  // CreateExpr = "create" Ident "(" [ Expr { "," Expr } ] ")" ;
  ExprPtr parseCreate() {
    Token kw = take();
    auto e = std::make_unique<Expr>(ExprKind::Create, kw.range);
    if (!at(Tok::Ident)) fail("class name");
    e->name.id = std::string(file_.slice(take().range));
    expect(Tok::LParen);
    parseArgs(e->args, Tok::RParen);
    e->range.end = prevEnd_;
    return e;
  }

  // [ Expr { "," Expr } ] closer
  void parseArgs(std::vector<ExprPtr>& args, Tok closer) {
    if (!accept(closer)) {
      do {
        args.push_back(parseExpr());
      } while (accept(Tok::Comma));
      if (!at(closer)) fail(std::string("',' or '") + tokenSpelling(closer) + "'");
      take();
      // push_back leaves up to twice the room needed (a vector of five: room for eight).
      if (args.capacity() > args.size()) args.shrink_to_fit();
    }
  }

  // ---- expressions --------------------------------------------------------------------------

  // Expr = LetExpr | OrExpr ;
  ExprPtr parseExpr() {
    DepthGuard depth(*this);
    depth.add();
    if (d15_) return parseExpr2015();
    if (at(Tok::KwLet)) return parseLet();
    return parseBinary(kOr);
  }

  // LetExpr = "let" Binding { ";" Binding } [ ";" ] "in" Expr "end" ;
  // Binding = VarName "=" Expr ;
  ExprPtr parseLet() {
    Token kw = take();
    ++openEnds_;
    auto e = std::make_unique<Expr>(ExprKind::Let, kw.range);
    do {
      e->names.push_back(parseVarName());
      expect(Tok::Equals);
      e->args.push_back(parseExpr());
    } while (accept(Tok::Semi) && !at(Tok::KwIn));
    if (!at(Tok::KwIn)) fail("';' or 'in'");
    take();
    e->args.push_back(parseExpr());
    expectEnd(kw);
    --openEnds_;
    e->range.end = prevEnd_;
    return e;
  }

  // OrExpr .. PmExpr of spec 3.4, by precedence climbing over kBinaryOps:
  //   OrExpr     = AndExpr    { "||" AndExpr } ;           ... one rule per level ...
  //   RangeExpr  = AddExpr [ ":" MulExpr [ ":" MulExpr ] ] ;
  //   PmExpr     = Unary      { "+/-" Unary } ;
  // Parses an expression whose operators all bind at `minLevel` or tighter. Each link of a
  // left-deep chain counts one level of depth, so `1+1+...+1` cannot build an unbounded tree.
  ExprPtr parseBinary(int minLevel) {
    DepthGuard depth(*this);
    ExprPtr lhs = d15_ ? parseUnary2015() : parseUnary();
    int maxLevel = kPlusMinus;
    while (const BinaryOpInfo* info = opFor(tok().kind)) {
      if (info->level < minLevel) break;
      // 2015: `x+ = e` is a discrete assignment, not an addition.
      if (d15_ && info->tok == Tok::Plus && peek(1).kind == Tok::Equals) break;
      if (info->level > maxLevel) failAfterRange();
      depth.add();
      if (info->level == kRange) {
        lhs = parseRangeRest(std::move(lhs));
        maxLevel = kRange - 1;
        continue;
      }
      take();
      ExprPtr rhs = parseBinary(info->level + 1);
      if (info->call) {
        auto e = std::make_unique<Expr>(ExprKind::Call, SourceRange::cover(lhs->range, rhs->range));
        e->name = {info->call, 0};
        e->args.push_back(std::move(lhs));
        e->args.push_back(std::move(rhs));
        lhs = std::move(e);
        continue;
      }
      auto e = std::make_unique<Expr>(ExprKind::Binary, SourceRange::cover(lhs->range, rhs->range));
      e->op = info->op;
      e->args.reserve(2);
      e->args.push_back(std::move(lhs));
      e->args.push_back(std::move(rhs));
      lhs = std::move(e);
    }
    return lhs;
  }

  // The part of RangeExpr after its AddExpr:  ":" MulExpr [ ":" MulExpr ]
  ExprPtr parseRangeRest(ExprPtr first) {
    take();
    auto e = std::make_unique<Expr>(ExprKind::Range, first->range);
    e->args.push_back(std::move(first));
    e->args.push_back(parseBinary(kMultiplicative));
    if (accept(Tok::Colon)) e->args.push_back(parseBinary(kMultiplicative));
    if (d15_ && e->args.size() == 2) {  // 2015: a:b means a:1:b (DIALECT-2015 2.2)
      auto one = std::make_unique<Expr>(ExprKind::IntLit, e->args[0]->range);
      one->ival = 1;
      e->args.insert(e->args.begin() + 1, std::move(one));
    }
    e->range.end = prevEnd_;
    return e;
  }

  // Unary = "-" Postfix | Postfix ;   ("-" before a number is a negative literal: Ground)
  ExprPtr parseUnary() {
    if (at(Tok::Minus) && !isNumber(peek(1).kind)) {
      Token m = take();
      ExprPtr operand = parsePostfix();
      auto e = std::make_unique<Expr>(ExprKind::Neg, SourceRange{m.range.begin, prevEnd_});
      e->args.push_back(std::move(operand));
      return e;
    }
    return parsePostfix();
  }

  // Postfix = Primary [ "." VarName ] ;
  // With ParseOptions::pathAccess:  Postfix = Primary { "." VarName [ "(" Expr { "," Expr } ")" ] }
  // ;
  ExprPtr parsePostfix() {
    ExprPtr e = parsePrimary();
    if (opts_.pathAccess) {
      while (at(Tok::Dot)) {
        take();
        auto f = std::make_unique<Expr>(ExprKind::Field, e->range);
        f->name = parseVarName();
        f->args.push_back(std::move(e));
        if (at(Tok::LParen)) {
          take();
          parseArgs(f->args, Tok::RParen);
        }
        f->range.end = prevEnd_;
        e = std::move(f);
      }
      return e;
    }
    if (at(Tok::Dot)) {
      take();
      auto f = std::make_unique<Expr>(ExprKind::Field, e->range);
      f->name = parseVarName();
      f->range.end = prevEnd_;
      f->args.push_back(std::move(e));
      if (at(Tok::Dot) || at(Tok::LParen)) failAfterField();
      return f;
    }
    return e;
  }

  // Primary = SumExpr
  //         | "[" NumLit ".." NumLit "]"                 (* interval *)
  //         | "type" "(" Ident ")"
  //         | VarName "(" [ Expr { "," Expr } ] ")"      (* call, or indexing *)
  //         | VarName
  //         | "[" [ Expr { "," Expr } ] "]"              (* vector *)
  //         | Ground
  //         | "(" Expr ")" ;
  ExprPtr parsePrimary() {
    switch (tok().kind) {
      case Tok::KwSum:
        return parseSum();
      case Tok::LBracket:
        return isIntervalAhead() ? parseInterval() : parseVector();
      case Tok::KwType: {
        Token kw = take();
        expect(Tok::LParen);
        if (!at(Tok::Ident)) fail("class name");
        auto e = std::make_unique<Expr>(ExprKind::TypeOf, kw.range);
        e->name.id = std::string(file_.slice(take().range));
        expect(Tok::RParen);
        e->range.end = prevEnd_;
        return e;
      }
      case Tok::Ident: {
        uint32_t begin = tok().range.begin;
        Name n = parseVarName();
        if (at(Tok::LParen)) {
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
      case Tok::Minus:
        if (!isNumber(peek(1).kind)) fail("expression");  // "--x" (spec 3.4)
        return parseLiteral();
      case Tok::IntLit:
      case Tok::FloatLit:
      case Tok::StringLit:
      case Tok::KwTrue:
      case Tok::KwFalse:
        return parseLiteral();
      case Tok::LParen: {
        take();
        ExprPtr e = parseExpr();
        expect(Tok::RParen);
        return e;
      }
      default:
        fail("expression");
    }
  }

  // "[" followed by NumLit ".."
  bool isIntervalAhead() const {
    size_t k = 1;
    if (peek(k).kind == Tok::Minus) ++k;
    return isNumber(peek(k).kind) && peek(k + 1).kind == Tok::DotDot;
  }

  // "[" NumLit ".." NumLit "]"     NumLit = [ "-" ] ( IntLit | FloatLit ) ;
  ExprPtr parseInterval() {
    Token open = take();
    auto e = std::make_unique<Expr>(ExprKind::Interval, open.range);
    e->args.push_back(parseNumLit());
    expect(Tok::DotDot);
    e->args.push_back(parseNumLit());
    expect(Tok::RBracket);
    e->range.end = prevEnd_;
    return e;
  }

  ExprPtr parseNumLit() {
    if (isNumber(tok().kind) || (at(Tok::Minus) && isNumber(peek(1).kind))) return parseLiteral();
    fail("number");
  }

  // "[" [ Expr { "," Expr } ] "]"
  ExprPtr parseVector() {
    Token open = take();
    auto e = std::make_unique<Expr>(ExprKind::Vector, open.range);
    parseArgs(e->args, Tok::RBracket);
    e->range.end = prevEnd_;
    return e;
  }

  // SumExpr = "sum" Expr "for" VarName "in" Expr [ "if" Expr ] ;   (FIX-2: "=" for "in")
  ExprPtr parseSum() {
    Token kw = take();
    auto e = std::make_unique<Expr>(ExprKind::Sum, kw.range);
    e->args.push_back(parseExpr());
    expect(Tok::KwFor);
    e->name = parseVarName();
    if (at(Tok::Equals) && !opts_.strict2013) {
      warning(DiagKind::SumWithEqualsAccepted, tok().range,
              "'sum ... for i = c' accepted; 2013 requires 'in'");
      take();
    } else {
      expect(Tok::KwIn);
    }
    e->args.push_back(parseExpr());
    if (accept(Tok::KwIf)) e->args.push_back(parseExpr());
    e->range.end = prevEnd_;
    return e;
  }

  // A literal (Ground), with a leading '-' folded in for numbers (spec 2.4).
  ExprPtr parseLiteral() {
    uint32_t begin = tok().range.begin;
    bool neg = accept(Tok::Minus);
    Token t = take();
    SourceRange r{begin, t.range.end};
    switch (t.kind) {
      case Tok::IntLit: {
        auto e = std::make_unique<Expr>(ExprKind::IntLit, r);
        // -2147483648 cannot be written: 2147483648 is already a lexical error.
        e->ival = neg ? -t.ival : t.ival;
        return e;
      }
      case Tok::FloatLit: {
        auto e = std::make_unique<Expr>(ExprKind::FloatLit, r);
        e->dval = neg ? -t.dval : t.dval;
        e->text = (neg ? "-" : "") + std::string(file_.slice(t.range));
        return e;
      }
      case Tok::StringLit: {
        auto e = std::make_unique<Expr>(ExprKind::StringLit, r);
        std::string_view s = file_.slice(t.range);
        // Strip the quotes (an unclosed string has only the opening one).
        s.remove_prefix(1);
        if (!(t.flags & TokUnterminated) && !s.empty()) s.remove_suffix(1);
        e->text = std::string(s);
        return e;
      }
      default: {
        auto e = std::make_unique<Expr>(ExprKind::BoolLit, r);
        e->bval = t.kind == Tok::KwTrue;
        return e;
      }
    }
  }

  const SourceFile& file_;
  Diagnostics& diags_;
  const ParseOptions& opts_;
  std::vector<Token> toks_;
  size_t pos_ = 0;
  uint32_t prevEnd_ = 0;
  unsigned depth_ = 0;
  size_t openEnds_ = 0;
  size_t errors_ = 0;  // lexical + syntax
  size_t lexErrors_ = 0;
  size_t warnings_ = 0;
  uint32_t lastErrorAt_ = UINT32_MAX;
  bool d15_ = false;  // the 2015 dialect
};

}  // namespace acumen::parse_detail
