#include "core/lang/pretty.h"

#include <gtest/gtest.h>

#include "core/lang/parser.h"

using namespace acumen;

namespace {

ExprPtr parseE(const std::string& text) {
  SourceFile f("e.acm", text);
  Diagnostics d;
  ExprPtr e = parseExpression(f, d);
  EXPECT_TRUE(e) << text << "\n" << renderDiagnostics(f, d.all());
  return e;
}

// The canonical text of an expression, checked to parse back to the same tree.
std::string pe(const std::string& text) {
  ExprPtr e = parseE(text);
  if (!e) return "";
  std::string out = printExpr(*e);
  ExprPtr back = parseE(out);
  EXPECT_TRUE(back && equalExpr(*e, *back)) << text << " -> " << out;
  return out;
}

std::string pp(const std::string& text) {
  SourceFile f("p.acm", text);
  Diagnostics d;
  ParseResult r = parseProgram(f, d);
  EXPECT_TRUE(r.ok()) << renderDiagnostics(f, d.all());
  std::string out = printProgram(r.program);
  SourceFile g("q.acm", out);
  Diagnostics d2;
  ParseResult r2 = parseProgram(g, d2);
  EXPECT_TRUE(r2.ok()) << out << renderDiagnostics(g, d2.all());
  EXPECT_TRUE(equalProgram(r.program, r2.program)) << out;
  return out;
}

}  // namespace

TEST(Pretty, MinimalParentheses) {
  EXPECT_EQ(pe("(a + b) * c"), "(a + b) * c");
  EXPECT_EQ(pe("a + (b * c)"), "a + b * c");
  EXPECT_EQ(pe("(a - b) - c"), "a - b - c");
  EXPECT_EQ(pe("a - (b - c)"), "a - (b - c)");
  EXPECT_EQ(pe("(2^3)^2"), "2 ^ 3 ^ 2");
  EXPECT_EQ(pe("2^(3^2)"), "2 ^ (3 ^ 2)");
  EXPECT_EQ(pe("(a || b) && c"), "(a || b) && c");
  EXPECT_EQ(pe("a < (b << c)"), "a < b << c");
  EXPECT_EQ(pe("(a + b) +/- r"), "(a + b) +/- r");
}

TEST(Pretty, UnaryMinusAndNegativeLiterals) {
  EXPECT_EQ(pe("-x^2"), "-x ^ 2");  // (-x)^2, QUIRK-3
  EXPECT_EQ(pe("-(x^2)"), "-(x ^ 2)");
  EXPECT_EQ(pe("-(-x)"), "-(-x)");  // "--x" would not parse
  EXPECT_EQ(pe("-(-3)"), "-(-3)");
  EXPECT_EQ(pe("-(3)"), "-(3)");  // "-3" would be the literal -3
  EXPECT_EQ(pe("-3"), "-3");
  EXPECT_EQ(pe("1 - -3"), "1 - -3");
  EXPECT_EQ(pe("-a.b"), "-a.b");
  EXPECT_EQ(pe("(-a).b"), "(-a).b");
}

TEST(Pretty, RangesKeepTheirParentheses) {
  EXPECT_EQ(pe("0:(n-1)"), "0:(n - 1)");  // QUIRK-5
  EXPECT_EQ(pe("(a+b):c"), "a + b:c");
  EXPECT_EQ(pe("1:2:n*2"), "1:2:n * 2");
  EXPECT_EQ(pe("(1:2):3"), "(1:2):3");
}

TEST(Pretty, SumAndLetAreWrappedWhenTheyAreOperands) {
  EXPECT_EQ(pe("(sum k for k in v) / n"), "(sum k for k in v) / n");
  EXPECT_EQ(pe("sum k for k in v / n"), "sum k for k in v / n");
  EXPECT_EQ(pe("sum (sum j for j in w) for k in v if k > 0"),
            "sum (sum j for j in w) for k in v if k > 0");
  EXPECT_EQ(pe("sum k for k in (sum j for j in w if j > 0)"),
            "sum k for k in (sum j for j in w if j > 0)");
  EXPECT_EQ(pe("1 + (let y = 2 in y end)"), "1 + (let y = 2 in y end)");
  EXPECT_EQ(pe("f(let y = 2; z = 3 in y end)"), "f(let y = 2; z = 3 in y end)");
}

TEST(Pretty, NumbersAndFields) {
  EXPECT_EQ(pe("2.*3"), "2. * 3");  // the source spelling is kept
  EXPECT_EQ(pe("1.0e-3"), "1.0e-3");
  EXPECT_EQ(pe("(3).x"), "(3).x");  // "3.x" would lex as 3. x
  EXPECT_EQ(pe("[1 .. 2.5]"), "[1 .. 2.5]");
  EXPECT_EQ(pe("x'' + y'(1)"), "x'' + y'(1)");
  EXPECT_EQ(pe("x ''"), "x''");  // never "x '"
}

TEST(Pretty, FloatsWithoutSpellingAreWrittenSoTheyLexAsFloats) {
  for (double v : {1.0, 0.1, 1e20, 1e-7, 123456.789, 2.5e300}) {
    Expr e(ExprKind::FloatLit, {});
    e.dval = v;
    std::string s = printExpr(e);
    SourceFile f("f.acm", s);
    Diagnostics d;
    ExprPtr back = parseExpression(f, d);
    ASSERT_TRUE(back) << s;
    EXPECT_EQ(back->kind, ExprKind::FloatLit) << s;
    EXPECT_EQ(back->dval, v) << s;
  }
}

TEST(Pretty, ProgramLayout) {
  EXPECT_EQ(pp("class A(x) private y:=1;z:=create B() end if x>0 y:=2 else y:=3 end; "
               "switch y case 1 claim x>0 z=1 case \"a\" end; for i=v y=i end end "
               "class B() private end end"),
            "class A(x)\n"
            "  private\n"
            "    y := 1;\n"
            "    z := create B()\n"
            "  end\n"
            "  if x > 0\n"
            "    y := 2\n"
            "  else\n"
            "    y := 3\n"
            "  end;\n"
            "  switch y\n"
            "    case 1 claim x > 0\n"
            "      z = 1\n"
            "    case \"a\"\n"
            "  end;\n"
            "  for i = v\n"
            "    y = i\n"
            "  end\n"
            "end\n"
            "\n"
            "class B()\n"
            "  private end\n"
            "end\n");
}

TEST(Pretty, AllStatementForms) {
  EXPECT_EQ(pp("class A() x =[t] 1; x =[i] 2; create B(1); terminate c; move c.x p; "
               "implicit a'', b'' a'' = 1; b'' = 2 end; lagrange L over a, b forces 0, 1 end"),
            "class A()\n"
            "  x =[t] 1;\n"
            "  x =[i] 2;\n"
            "  create B(1);\n"
            "  terminate c;\n"
            "  move c.x p;\n"
            "  implicit a'', b''\n"
            "    a'' = 1;\n"
            "    b'' = 2\n"
            "  end;\n"
            "  lagrange L over a, b forces 0, 1\n"
            "end\n");
}

TEST(Pretty, StatementsThatWouldContinueTheHeaderAreProtected) {
  // "if (c) (-x) = 1": the target starts with '-', which would continue the condition.
  std::string s = pp("class A() if (c) (-x) = 1 end; for i = (v) [a] = 1 end; move (a) (-b) end");
  EXPECT_NE(s.find("if (c)\n    (-x) = 1"), std::string::npos) << s;
  EXPECT_NE(s.find("for i = (v)\n    ([a]) = 1"), std::string::npos) << s;
  EXPECT_NE(s.find("move (a) (-b)"), std::string::npos) << s;
}

TEST(Pretty, SolveLinearIsShownAsAnEquivalentImplicitBlock) {
  Stmt s(StmtKind::SolveLinear, {});
  s.names = {{"a", 2}, {"b", 2}};
  for (int i = 0; i < 6; ++i) {
    auto e = std::make_unique<Expr>(ExprKind::IntLit, SourceRange{});
    e->ival = i + 1;
    s.exprs.push_back(std::move(e));
  }
  EXPECT_EQ(printStmt(s),
            "implicit a'', b''\n"
            "  1 * a'' + 2 * b'' + 5 = 0;\n"
            "  3 * a'' + 4 * b'' + 6 = 0\n"
            "end");
}

TEST(Pretty, DumpIsFullyParenthesised) {
  EXPECT_EQ(dumpExpr(*parseE("a + b * -c.d")), "(+ a (* b (neg (field c d))))");
  EXPECT_EQ(dumpExpr(*parseE("sum k for k in 0:3 if k > 1")), "(sum k k (range 0 3) (> k 1))");
  EXPECT_EQ(dumpExpr(*parseE("let x = 1 in type(C) end")), "(let (x 1) (type C))");
  EXPECT_EQ(dumpExpr(*parseE("[\"s\", true, 2.5, f()]")), "(vec \"s\" true 2.5 (call f))");
}
