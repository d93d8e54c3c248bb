#include "core/lang/ast.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/lang/parser.h"

using namespace acumen;

namespace {

Program parse(const std::string& text) {
  SourceFile f("a.acm", text);
  Diagnostics d;
  ParseResult r = parseProgram(f, d);
  EXPECT_TRUE(r.ok()) << renderDiagnostics(f, d.all());
  return std::move(r.program);
}

ExprPtr expr(const std::string& text) {
  SourceFile f("e.acm", text);
  Diagnostics d;
  ExprPtr e = parseExpression(f, d);
  EXPECT_TRUE(e) << renderDiagnostics(f, d.all());
  return e;
}

const char* kModel =
    "class A(x, x')\n"
    "  private v := [1, 2.5]; c := create B(1); s := \"s\" end\n"
    "  x' = -x + sum k for k in v if k > 0;\n"
    "  if x > 0 x := 1 else x := let y = 2 in y end end;\n"
    "  switch s case \"s\" claim x > 0 x = 1 case -2 end;\n"
    "  for i = v x = i end;\n"
    "  implicit x' x' = 1 end; lagrange x over x forces 0;\n"
    "  terminate c; move c.p self; create B(2)\n"
    "end\n"
    "class B(p) end\n";

}  // namespace

TEST(Ast, BinOpSpellingsMatchTheLexer) {
  EXPECT_STREQ(binOpSpelling(BinOp::Or), "||");
  EXPECT_STREQ(binOpSpelling(BinOp::Neq), "~=");
  EXPECT_STREQ(binOpSpelling(BinOp::EDiv), "./");
  EXPECT_STREQ(binOpSpelling(BinOp::EPow), ".^");
  EXPECT_STREQ(binOpSpelling(BinOp::PlusMinus), "+/-");
  EXPECT_STREQ(binOpSpelling(BinOp::Mod), "%");
}

TEST(Ast, NameSpelling) {
  EXPECT_EQ((Name{"x", 0}).str(), "x");
  EXPECT_EQ((Name{"x", 2}).str(), "x''");
  EXPECT_LT((Name{"x", 0}), (Name{"x", 1}));
}

TEST(Ast, EqualityIgnoresRangesAndFloatSpellings) {
  EXPECT_TRUE(equalExpr(*expr("a + 2.50"), *expr("(a)   +  2.5")));
  EXPECT_TRUE(equalProgram(parse("class A() x = 1 end"), parse("class A()\n  x = 1;\nend")));
}

TEST(Ast, EqualityNoticesEveryDifference) {
  EXPECT_FALSE(equalExpr(*expr("a + b"), *expr("a - b")));
  EXPECT_FALSE(equalExpr(*expr("a + b"), *expr("a + c")));
  EXPECT_FALSE(equalExpr(*expr("x'"), *expr("x''")));
  EXPECT_FALSE(equalExpr(*expr("1"), *expr("1.0")));  // kinds differ (QUIRK-7)
  EXPECT_FALSE(equalExpr(*expr("1"), *expr("2")));
  EXPECT_FALSE(equalExpr(*expr("\"a\""), *expr("\"b\"")));
  EXPECT_FALSE(equalExpr(*expr("true"), *expr("false")));
  EXPECT_FALSE(equalExpr(*expr("f(1)"), *expr("f(1, 2)")));
  EXPECT_FALSE(equalExpr(*expr("let x = 1 in x end"), *expr("let y = 1 in x end")));
  EXPECT_FALSE(equalExpr(*expr("0.0"), *expr("-0.0")));
  EXPECT_FALSE(equalProgram(parse("class A() x = 1 end"), parse("class A() x := 1 end")));
  EXPECT_FALSE(equalProgram(parse("class A() end"), parse("class B() end")));
  EXPECT_FALSE(equalProgram(parse("class A(x) end"), parse("class A(y) end")));
  EXPECT_FALSE(equalProgram(parse("class A() private end end"), parse("class A() end")));
  EXPECT_FALSE(equalProgram(parse("class A() if c x = 1 end end"),
                            parse("class A() if c x = 1 else end end")));
  EXPECT_FALSE(equalProgram(parse("class A() switch s case 1 end end"),
                            parse("class A() switch s case 1 claim c end end")));
}

TEST(Ast, CloneIsDeepAndEqual) {
  Program p = parse(kModel);
  for (const ClassDecl& c : p.classes) {
    for (const StmtPtr& s : c.body) {
      StmtPtr copy = s->clone();
      EXPECT_TRUE(equalStmt(*s, *copy));
      EXPECT_EQ(copy->range, s->range);
      EXPECT_EQ(copy->nameRanges, s->nameRanges);
      for (size_t i = 0; i < s->exprs.size(); ++i) {
        EXPECT_NE(copy->exprs[i].get(), s->exprs[i].get());  // new nodes, not shared
      }
    }
  }
  ExprPtr e = expr("f(a, [1, 2.5], \"s\") + -x.y");
  ExprPtr c = e->clone();
  EXPECT_TRUE(equalExpr(*e, *c));
  c->args[0]->args[0]->name.id = "changed";
  EXPECT_FALSE(equalExpr(*e, *c));  // the copy is independent
  EXPECT_EQ(e->args[0]->args[0]->name.id, "a");
}

TEST(Ast, EveryParsedNodeHasARangeInsideItsParent) {
  SourceFile f("a.acm", kModel);
  Diagnostics d;
  ParseResult r = parseProgram(f, d);
  ASSERT_TRUE(r.ok());
  size_t checked = 0;
  std::function<void(const Expr&, SourceRange)> walk = [&](const Expr& e, SourceRange outer) {
    EXPECT_TRUE(e.range.valid());
    EXPECT_FALSE(e.range.empty());
    EXPECT_GE(e.range.begin, outer.begin);
    EXPECT_LE(e.range.end, outer.end);
    ++checked;
    for (const ExprPtr& a : e.args) walk(*a, e.range);
  };
  std::function<void(const Stmt&, SourceRange)> walkS = [&](const Stmt& s, SourceRange outer) {
    EXPECT_GE(s.range.begin, outer.begin);
    EXPECT_LE(s.range.end, outer.end);
    for (const ExprPtr& e : s.exprs) walk(*e, s.range);
    for (const StmtPtr& b : s.body) walkS(*b, s.range);
    for (const StmtPtr& b : s.elseBody) walkS(*b, s.range);
    for (const SwitchCase& c : s.cases) {
      walk(*c.label, c.range);
      if (c.claim) walk(*c.claim, c.range);
      for (const StmtPtr& b : c.body) walkS(*b, c.range);
    }
  };
  for (const ClassDecl& c : r.program.classes) {
    for (const PrivateInit& p : c.privates) walk(*p.value, p.range);
    for (const StmtPtr& s : c.body) walkS(*s, c.range);
  }
  EXPECT_GT(checked, 40u);
}
