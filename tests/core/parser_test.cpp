#include "core/lang/parser.h"

#include <gtest/gtest.h>
#include <pthread.h>

#include "core/lang/pretty.h"
#include "tests/sanitizers.h"

using namespace acumen;

namespace {

// Parses one expression and returns its prefix dump, or "ERROR: <first message>".
std::string ex(const std::string& text, ParseOptions opts = {}) {
  SourceFile f("e.acm", text);
  Diagnostics d;
  ExprPtr e = parseExpression(f, d, opts);
  if (!e) return "ERROR: " + (d.all().empty() ? std::string("?") : d.all()[0].message);
  return dumpExpr(*e);
}

struct Parsed {
  SourceFile file;
  Diagnostics diags;
  ParseResult result;
};

std::unique_ptr<Parsed> prog(const std::string& text, ParseOptions opts = {}) {
  auto p = std::make_unique<Parsed>();
  p->file = SourceFile("p.acm", text);
  p->result = parseProgram(p->file, p->diags, opts);
  return p;
}

// The body of class A in "class A() <body> end".
std::unique_ptr<Parsed> body(const std::string& stmts, ParseOptions opts = {}) {
  return prog("class A()\n" + stmts + "\nend\n", opts);
}

std::string firstError(const Parsed& p) {
  for (const auto& d : p.diags.all())
    if (d.severity == Severity::Error) return d.message;
  return "";
}

LineCol pos(const Parsed& p, size_t i) {
  return p.file.lineCol(p.diags.all().at(i).range.begin);
}

}  // namespace

// ---- precedence and associativity (spec 3.4) -----------------------------------------------

TEST(ParserExpr, PrecedenceLadder) {
  EXPECT_EQ(ex("a || b && c"), "(|| a (&& b c))");
  EXPECT_EQ(ex("a && b | c"), "(&& a (| b c))");
  EXPECT_EQ(ex("a | b & c"), "(| a (& b c))");
  EXPECT_EQ(ex("a & b == c"), "(& a (== b c))");
  EXPECT_EQ(ex("a == b < c"), "(== a (< b c))");
  EXPECT_EQ(ex("a < b << c"), "(< a (<< b c))");
  EXPECT_EQ(ex("a << b : c"), "(<< a (range b c))");
  EXPECT_EQ(ex("a : b + c"),
            "ERROR: end of range expected but '+' found (the operands after ':' "
            "are multiplicative: write 0:(n-1), not 0:n-1)");
  EXPECT_EQ(ex("a + b : c"), "(range (+ a b) c)");
  EXPECT_EQ(ex("a + b * c"), "(+ a (* b c))");
  EXPECT_EQ(ex("a * b ^ c"), "(* a (^ b c))");
  EXPECT_EQ(ex("a ^ b +/- c"), "(^ a (+/- b c))");
  EXPECT_EQ(ex("-a +/- b"), "(+/- (neg a) b)");
  EXPECT_EQ(ex("-a.b"), "(neg (field a b))");
}

TEST(ParserExpr, AllBinaryOperators) {
  EXPECT_EQ(ex("a .+ b .- c"), "(.- (.+ a b) c)");
  EXPECT_EQ(ex("a .* b ./ c % d"), "(% (./ (.* a b) c) d)");
  EXPECT_EQ(ex("a .^ b"), "(.^ a b)");
  EXPECT_EQ(ex("a ~= b"), "(~= a b)");
  EXPECT_EQ(ex("a >= b"), "(>= a b)");
  EXPECT_EQ(ex("a <= b"), "(<= a b)");
  EXPECT_EQ(ex("a > b"), "(> a b)");
  EXPECT_EQ(ex("a >> b"), "(>> a b)");
}

TEST(ParserExpr, LeftAssociative) {
  EXPECT_EQ(ex("a - b - c"), "(- (- a b) c)");
  EXPECT_EQ(ex("a / b / c"), "(/ (/ a b) c)");
  EXPECT_EQ(ex("a < b < c"), "(< (< a b) c)");  // comparisons do not chain
  EXPECT_EQ(ex("a || b || c"), "(|| (|| a b) c)");
}

TEST(ParserExpr, Quirk4PowerIsLeftAssociative) {
  EXPECT_EQ(ex("2^3^2"), "(^ (^ 2 3) 2)");
}

TEST(ParserExpr, Quirk3UnaryMinusBindsTighterThanPower) {
  EXPECT_EQ(ex("-x^2"), "(^ (neg x) 2)");
  EXPECT_EQ(ex("-2^2"), "(^ -2 2)");
  EXPECT_EQ(ex("-(x^2)"), "(neg (^ x 2))");
}

TEST(ParserExpr, MinusFoldsIntoNumericLiterals) {
  SourceFile f("e.acm", "-3");
  Diagnostics d;
  ExprPtr e = parseExpression(f, d);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, ExprKind::IntLit);
  EXPECT_EQ(e->ival, -3);
  EXPECT_EQ(ex("-2.5"), "-2.5");
  EXPECT_EQ(ex("1 - 3"), "(- 1 3)");
  EXPECT_EQ(ex("1 - -3"), "(- 1 -3)");
  EXPECT_EQ(ex("-(3)"), "(neg 3)");
}

TEST(ParserExpr, DoubleMinusIsAnError) {
  EXPECT_EQ(ex("--x"), "ERROR: expression expected but '-' found");
  EXPECT_EQ(ex("- -x"), "ERROR: expression expected but '-' found");
}

TEST(ParserExpr, Quirk5RangeOperandsAreMultiplicative) {
  EXPECT_EQ(ex("0:(n-1)"), "(range 0 (- n 1))");
  EXPECT_EQ(ex("0:n*2"), "(range 0 (* n 2))");
  EXPECT_EQ(ex("1:2:10"), "(range 1 2 10)");
  EXPECT_EQ(ex("0:n-1").substr(0, 38), "ERROR: end of range expected but '-' f");
  EXPECT_EQ(ex("1:2:3:4").substr(0, 38), "ERROR: end of range expected but ':' f");
}

TEST(ParserExpr, OneFieldPerPrimary) {
  EXPECT_EQ(ex("a.b"), "(field a b)");
  EXPECT_EQ(ex("c.x'"), "(field c x')");
  EXPECT_EQ(ex("(a.b).c"), "(field (field a b) c)");
  EXPECT_EQ(ex("a.b.c").substr(0, 40), "ERROR: operator expected but '.' found (");
  EXPECT_EQ(ex("a.p(0)").substr(0, 40), "ERROR: operator expected but '(' found (");
}

TEST(ParserExpr, Primaries) {
  EXPECT_EQ(ex("f(a, b)"), "(call f a b)");
  EXPECT_EQ(ex("f()"), "(call f)");
  EXPECT_EQ(ex("x'(1)"), "(call x' 1)");
  EXPECT_EQ(ex("m(1, 1)"), "(call m 1 1)");
  EXPECT_EQ(ex("[1, 2.5, -3]"), "(vec 1 2.5 -3)");
  EXPECT_EQ(ex("[]"), "(vec)");
  EXPECT_EQ(ex("[[1, 0], [0, 1]]"), "(vec (vec 1 0) (vec 0 1))");
  EXPECT_EQ(ex("[1..2]"), "(interval 1 2)");
  EXPECT_EQ(ex("[-1.5 .. 2]"), "(interval -1.5 2)");
  EXPECT_EQ(ex("type(Ball)"), "(type Ball)");
  EXPECT_EQ(ex("\"Sphere\""), "\"Sphere\"");
  EXPECT_EQ(ex("true && false"), "(&& true false)");
  EXPECT_EQ(ex("x''"), "x''");
  EXPECT_EQ(ex("x ''"), "x''");  // 2013 accepted a space before the prime
  EXPECT_EQ(ex("((a))"), "a");
  EXPECT_EQ(ex("2.*3"), "(* 2.0 3)");
  EXPECT_EQ(ex("m +/- r"), "(+/- m r)");
}

TEST(ParserExpr, SumForInIf) {
  EXPECT_EQ(ex("sum i*i for i in 1:4 if i % 2 == 0"), "(sum i (* i i) (range 1 4) (== (% i 2) 0))");
  EXPECT_EQ(ex("sum k for k in v"), "(sum k k v)");
  EXPECT_EQ(ex("(sum k for k in v) / n"), "(/ (sum k k v) n)");
  EXPECT_EQ(ex("sum k for k in v / n"), "(sum k k (/ v n))");
}

TEST(ParserExpr, Fix2SumWithEqualsIsAWarning) {
  SourceFile f("e.acm", "sum k for k = v");
  Diagnostics d;
  ExprPtr e = parseExpression(f, d);
  ASSERT_TRUE(e);
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].severity, Severity::Warning);
  EXPECT_EQ(d.all()[0].kind, DiagKind::SumWithEqualsAccepted);
  EXPECT_EQ(d.all()[0].range.begin, 12u);
  ParseOptions strict;
  strict.strict2013 = true;
  EXPECT_EQ(ex("sum k for k = v", strict), "ERROR: 'in' expected but '=' found");
}

TEST(ParserExpr, Let) {
  EXPECT_EQ(ex("let x = 1; y = 2 in x + y end"), "(let (x 1) (y 2) (+ x y))");
  EXPECT_EQ(ex("let v = a.p; in v(0) end"), "(let (v (field a p)) (call v 0))");
  EXPECT_EQ(ex("1 + (let y = 2 in y*y end)"), "(+ 1 (let (y 2) (* y y)))");
  EXPECT_EQ(ex("1 + let y = 2 in y end"), "ERROR: expression expected but 'let' found");
  EXPECT_EQ(ex("f(let y = 2 in y end)"), "(call f (let (y 2) y))");
}

TEST(ParserExpr, Quirk1NumbersNeedAPointBeforeTheExponent) {
  EXPECT_EQ(ex("1.0e-3"), "0.001");
  std::string e = ex("1e5");
  EXPECT_EQ(e,
            "ERROR: end of input expected but 'e5' found (an exponent needs a decimal point: "
            "write 1.0e5, not 1e5)");
}

TEST(ParserExpr, RangesCoverTheText) {
  SourceFile f("e.acm", "a + f(b, c) * -x.y");
  Diagnostics d;
  ExprPtr e = parseExpression(f, d);
  ASSERT_TRUE(e);
  EXPECT_EQ(f.slice(e->range), "a + f(b, c) * -x.y");
  EXPECT_EQ(f.slice(e->args[1]->range), "f(b, c) * -x.y");
  EXPECT_EQ(f.slice(e->args[1]->args[0]->range), "f(b, c)");
  EXPECT_EQ(f.slice(e->args[1]->args[1]->range), "-x.y");
  EXPECT_EQ(f.slice(e->args[1]->args[1]->args[0]->range), "x.y");
}

// ---- statements and classes (spec 3.1-3.3) -------------------------------------------------

TEST(ParserProgram, ClassesParamsAndPrivate) {
  auto p = prog(
      "class Tank(area, level0)\n"
      "  private\n"
      "    level := level0;  level' := 0;\n"
      "    valve := create Valve(0.5);\n"
      "    inflow := 0.2 * area;\n"
      "  end\n"
      "  level' = (inflow - valve.flow) / area\n"
      "end\n"
      "class example_1BB () end\n"
      "class Ball(mode, x, x', x'') private end end\n");
  ASSERT_TRUE(p->result.ok()) << firstError(*p);
  ASSERT_EQ(p->result.program.classes.size(), 3u);
  const ClassDecl& t = p->result.program.classes[0];
  EXPECT_EQ(t.name, "Tank");
  EXPECT_EQ(p->file.slice(t.nameRange), "Tank");
  ASSERT_EQ(t.params.size(), 2u);
  EXPECT_EQ(t.params[1].name.id, "level0");
  ASSERT_EQ(t.privates.size(), 4u);
  EXPECT_EQ(t.privates[1].name, (Name{"level", 1}));
  EXPECT_EQ(p->file.slice(t.privates[1].range), "level' := 0");
  EXPECT_EQ(t.privates[2].value->kind, ExprKind::Create);
  EXPECT_EQ(t.privates[2].value->name.id, "Valve");
  ASSERT_EQ(t.body.size(), 1u);
  EXPECT_EQ(t.body[0]->assign, AssignKind::Continuous);
  EXPECT_TRUE(p->result.program.classes[1].params.empty());
  EXPECT_FALSE(p->result.program.classes[1].hasPrivate);
  const ClassDecl& b = p->result.program.classes[2];
  EXPECT_TRUE(b.hasPrivate);
  EXPECT_EQ(b.params[3].name, (Name{"x", 2}));
  EXPECT_EQ(p->file.slice(b.range), "class Ball(mode, x, x', x'') private end end");
}

TEST(ParserProgram, EmptyFileIsAnEmptyProgram) {
  auto p = prog("");
  EXPECT_TRUE(p->result.ok());
  EXPECT_TRUE(p->result.program.classes.empty());
}

TEST(ParserProgram, AssignmentKinds) {
  auto p = body("x := 1; x = 2; p =[t] 3; p=[i] 4; c := create C(1, 2)");
  ASSERT_TRUE(p->result.ok()) << firstError(*p);
  const auto& s = p->result.program.classes[0].body;
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0]->assign, AssignKind::Discrete);
  EXPECT_EQ(s[1]->assign, AssignKind::Continuous);
  EXPECT_EQ(s[2]->assign, AssignKind::EqT);
  EXPECT_EQ(s[3]->assign, AssignKind::EqI);  // QUIRK-2
  EXPECT_EQ(s[4]->exprs[1]->kind, ExprKind::Create);
  EXPECT_EQ(s[4]->exprs[1]->args.size(), 2u);
}

TEST(ParserProgram, Quirk2EqIWithoutSpaceNeedsARightSide) {
  auto p = body("p=[i]");
  EXPECT_FALSE(p->result.ok());
  EXPECT_EQ(firstError(*p), "expression expected but 'end' found");
}

TEST(ParserProgram, IfElseSwitchFor) {
  auto p = body(
      "if x > 0 y = 1 else if x < 0 y = -1 else y = 0 end end;\n"
      "switch mode\n  case \"up\" claim h >= 0 h'' = -9.81\n  case -1 h = 0; z = 1\n"
      "  case 2.5\n  case true\nend;\n"
      "for i = 0:(n-1) s = s end;\n"
      "create Ball(1); terminate self; move b.x p");
  ASSERT_TRUE(p->result.ok()) << firstError(*p);
  const auto& s = p->result.program.classes[0].body;
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0]->kind, StmtKind::If);
  EXPECT_TRUE(s[0]->hasElse);
  ASSERT_EQ(s[0]->elseBody.size(), 1u);
  EXPECT_EQ(s[0]->elseBody[0]->kind, StmtKind::If);
  EXPECT_EQ(s[1]->kind, StmtKind::Switch);
  ASSERT_EQ(s[1]->cases.size(), 4u);
  EXPECT_EQ(s[1]->cases[0].label->text, "up");
  ASSERT_TRUE(s[1]->cases[0].claim);
  EXPECT_EQ(s[1]->cases[1].label->ival, -1);
  EXPECT_EQ(s[1]->cases[1].body.size(), 2u);
  EXPECT_EQ(s[1]->cases[2].label->dval, 2.5);
  EXPECT_TRUE(s[1]->cases[2].body.empty());
  EXPECT_TRUE(s[1]->cases[3].label->bval);
  EXPECT_EQ(s[2]->kind, StmtKind::For);
  EXPECT_EQ(s[2]->name.id, "i");
  EXPECT_EQ(s[3]->kind, StmtKind::Create);
  EXPECT_EQ(s[4]->kind, StmtKind::Terminate);
  EXPECT_EQ(s[5]->kind, StmtKind::Move);
  EXPECT_EQ(dumpExpr(*s[5]->exprs[0]), "(field b x)");
  EXPECT_EQ(dumpExpr(*s[5]->exprs[1]), "p");
  EXPECT_EQ(p->file.slice(s[2]->range), "for i = 0:(n-1) s = s end");
}

TEST(ParserProgram, CaseLabelsAreLiterals) {
  auto p = body("switch m case pi x = 1 end");
  EXPECT_EQ(firstError(*p), "literal expected but 'pi' found");
}

TEST(ParserProgram, SemicolonRules) {
  EXPECT_TRUE(body("x = 1;")->result.ok());  // one extra ';' is allowed
  EXPECT_TRUE(body(";")->result.ok());       // an empty sequence with its ';'
  EXPECT_TRUE(body("if c ; end")->result.ok());
  auto two = body("x = 1;;");
  EXPECT_EQ(firstError(*two), "statement expected but ';' found");
  auto missing = body("x := 1 y := 2");
  EXPECT_EQ(firstError(*missing), "';' expected but 'y' found");
  EXPECT_EQ(pos(*missing, 0).line, 2u);
  EXPECT_EQ(pos(*missing, 0).column, 8u);
}

TEST(ParserProgram, Fix1MissingSemicolonAfterEndIsAWarning) {
  for (std::string s :
       {"if c x = 1 end y = 2", "switch m case 1 x = 1 end y = 2", "for i = v x = i end y = 2"}) {
    auto p = body(s);
    EXPECT_TRUE(p->result.ok()) << s;
    ASSERT_EQ(p->diags.all().size(), 1u) << s;
    EXPECT_EQ(p->diags.all()[0].kind, DiagKind::MissingSemicolonAccepted);
    EXPECT_EQ(p->diags.all()[0].severity, Severity::Warning);
    EXPECT_EQ(p->result.program.classes[0].body.size(), 2u);
  }
  ParseOptions strict;
  strict.strict2013 = true;
  auto p = body("if c x = 1 end y = 2", strict);
  EXPECT_EQ(firstError(*p), "';' expected but 'y' found");
  // Not after other statements.
  EXPECT_FALSE(body("x = 1 y = 2")->result.ok());
}

TEST(ParserProgram, PrivateUsesColonEquals) {
  auto p = prog("class A() private x = 0 end end");
  EXPECT_EQ(firstError(*p), "':=' expected but '=' found");
  EXPECT_EQ(p->result.errors, 1u);
}

TEST(ParserProgram, ClassNameHasNoPrimes) {
  auto p = prog("class A'() end");
  EXPECT_EQ(firstError(*p), "'(' expected but ''' found");
}

TEST(ParserProgram, MissingEndHasANote) {
  auto p = prog("class A()\n  if x y = 1\n");
  ASSERT_FALSE(p->result.ok());
  const Diagnostic& d = p->diags.all()[0];
  EXPECT_EQ(d.message, "'end' expected but end of file found");
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_EQ(d.notes[0].message, "to match this 'if'");
  EXPECT_EQ(p->file.lineCol(d.notes[0].range.begin).line, 2u);
}

TEST(ParserProgram, ExtStatements) {
  auto p = body(
      "implicit a'', b''\n  m*a'' + b'' = f;\n  a'' - b'' = 0;\nend;\n"
      "lagrange L over a, b forces Q1, 0;\n"
      "lagrange T - V over q");
  ASSERT_TRUE(p->result.ok()) << firstError(*p);
  const auto& s = p->result.program.classes[0].body;
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0]->kind, StmtKind::Implicit);
  EXPECT_EQ(s[0]->names, (std::vector<Name>{{"a", 2}, {"b", 2}}));
  ASSERT_EQ(s[0]->exprs.size(), 4u);
  EXPECT_EQ(dumpExpr(*s[0]->exprs[0]), "(+ (* m a'') b'')");
  EXPECT_EQ(dumpExpr(*s[0]->exprs[3]), "0");
  EXPECT_EQ(p->file.slice(s[0]->nameRanges[1]), "b''");
  EXPECT_EQ(s[1]->kind, StmtKind::Lagrange);
  EXPECT_EQ(s[1]->names.size(), 2u);
  ASSERT_EQ(s[1]->exprs.size(), 3u);
  EXPECT_EQ(dumpExpr(*s[2]->exprs[0]), "(- T V)");
}

TEST(ParserProgram, ExtWordsAreNamesWithoutExt) {
  ParseOptions no;
  no.ext = false;
  auto p = body("over = 1; forces = lagrange + implicit", no);
  EXPECT_TRUE(p->result.ok()) << firstError(*p);
  EXPECT_FALSE(body("over = 1")->result.ok());
}

// ---- recovery and limits --------------------------------------------------------------------

TEST(ParserRecovery, ReportsEveryIndependentError) {
  auto p = prog(
      "class A()\n"
      "  x = (1 + ;\n"  // 2:13
      "  y = 2;\n"
      "  if z > ) w = 1 end;\n"  // 4:10
      "  u = 3\n"
      "end\n"
      "class B() v = ] end\n"  // 7:15
      "class C() q = 1 end\n");
  ASSERT_EQ(p->result.errors, 3u);
  EXPECT_EQ(pos(*p, 0).line, 2u);
  EXPECT_EQ(pos(*p, 0).column, 12u);
  EXPECT_EQ(pos(*p, 1).line, 4u);
  EXPECT_EQ(pos(*p, 2).line, 7u);
  ASSERT_EQ(p->result.program.classes.size(), 3u);
  EXPECT_EQ(p->result.program.classes[2].name, "C");
  EXPECT_EQ(p->result.program.classes[2].body.size(), 1u);
  // The statements after an error in A are still there.
  EXPECT_EQ(p->result.program.classes[0].body.size(), 2u);  // y = 2 and u = 3
}

TEST(ParserRecovery, ErrorInsideNestedBlockResumesAfterItsEnd) {
  auto p = body("if a\n  if b x = ) end;\n  y = 1\nend;\nz = 2");
  EXPECT_EQ(p->result.errors, 1u);
  const auto& s = p->result.program.classes[0].body;
  ASSERT_EQ(s.size(), 2u);
  // The inner if recovers inside its own body and y = 1 survives after it.
  ASSERT_EQ(s[0]->body.size(), 2u);
  EXPECT_EQ(s[0]->body[0]->kind, StmtKind::If);
  EXPECT_TRUE(s[0]->body[0]->body.empty());
  EXPECT_EQ(s[0]->body[1]->kind, StmtKind::Assign);
}

TEST(ParserRecovery, ErrorInLetSkipsItsEnd) {
  auto p = body("x = let y = in y end;\nz = 2");
  EXPECT_EQ(p->result.errors, 1u);
  ASSERT_EQ(p->result.program.classes.size(), 1u);
  EXPECT_EQ(p->result.program.classes[0].body.size(), 1u);
}

TEST(ParserRecovery, GarbageAtTopLevel) {
  auto p = prog("x = 1; y = 2\nclass Main(simulator) end");
  EXPECT_EQ(p->result.errors, 1u);
  EXPECT_EQ(firstError(*p), "'class' or 'model' expected but 'x' found");  // DIALECT-2015 1.5
  EXPECT_EQ(p->result.program.classes.size(), 1u);
}

TEST(ParserRecovery, StopsAfterTooManyErrors) {
  std::string s = "class A()\n";
  for (int i = 0; i < 500; ++i) s += "x = );\n";
  s += "end\n";
  ParseOptions o;
  o.maxErrors = 20;
  auto p = prog(s, o);
  EXPECT_EQ(p->result.errors, 21u);
  EXPECT_EQ(p->diags.all().back().message, "too many errors; stopping here");
}

TEST(ParserLimits, DeepParenthesesGiveADiagnostic) {
  std::string s = "class Main(simulator) private x := 0 end x = ";
  s += std::string(20000, '(') + "1" + std::string(20000, ')') + " end";
  auto p = prog(s);
  ASSERT_EQ(p->result.errors, 1u);
  EXPECT_EQ(p->diags.all()[0].kind, DiagKind::NestingTooDeep);
  EXPECT_EQ(p->diags.all()[0].message,
            "expression nested too deeply (more than 1000 levels; limit max-nesting-depth: "
            "--max-nesting-depth, or Model > Limits... in the IDE)");
  EXPECT_EQ(p->result.program.classes.size(), 1u);
}

TEST(ParserLimits, LongOperatorChainGivesADiagnostic) {
  std::string s = "class Main(simulator) private x := 0 end x = 1";
  for (int i = 0; i < 200000; ++i) s += " + 1";
  s += "; x = 2 end";
  auto p = prog(s);
  ASSERT_EQ(p->result.errors, 1u);
  EXPECT_EQ(p->diags.all()[0].kind, DiagKind::NestingTooDeep);
  EXPECT_EQ(p->result.program.classes[0].body.size(), 1u);  // x = 2 after the skipped one
}

TEST(ParserLimits, ChainsBelowTheLimitParse) {
  std::string s = "1";
  for (int i = 0; i < 900; ++i) s += " + 1";
  EXPECT_EQ(ex(s).substr(0, 3), "(+ ");
  std::string v = "[";
  for (int i = 0; i < 100000; ++i) v += "1, ";
  v += "1]";  // siblings do not count as depth
  EXPECT_EQ(ex(v).substr(0, 5), "(vec ");
}

TEST(ParserLimits, DeepStatementNestingGivesADiagnostic) {
  std::string s = "class Main(simulator) ";
  for (int i = 0; i < 20000; ++i) s += "if true ";
  s += "x = 1";
  for (int i = 0; i < 20000; ++i) s += " end";
  s += " end";
  auto p = prog(s);
  ASSERT_EQ(p->result.errors, 1u);
  EXPECT_EQ(p->diags.all()[0].kind, DiagKind::NestingTooDeep);
}

TEST(ParserLimits, DepthIsConfigurable) {
  ParseOptions o;
  o.maxDepth = 10;
  EXPECT_EQ(ex("((((((((((((1))))))))))))", o),
            "ERROR: expression nested too deeply (more than 10 levels; limit max-nesting-depth: "
            "--max-nesting-depth, or Model > Limits... in the IDE)");
  EXPECT_EQ(ex("((1))", o), "1");
}

TEST(ParserLimits, LexicalErrorsAreCountedAndSorted) {
  auto p = prog("class A() x = 1 # 2 end\nclass B() y = \"open\nend");
  ASSERT_GE(p->diags.all().size(), 2u);
  for (size_t i = 1; i < p->diags.all().size(); ++i) {
    EXPECT_LE(p->diags.all()[i - 1].range.begin, p->diags.all()[i].range.begin);
  }
  EXPECT_EQ(p->diags.all()[0].kind, DiagKind::IllegalCharacter);
  EXPECT_GE(p->result.errors, 2u);
}

namespace {

struct DeepJob {
  std::string text;
  size_t errors = 99;
};

void* runDeep(void* arg) {
  auto* job = static_cast<DeepJob*>(arg);
  SourceFile f("deep.acm", job->text);
  Diagnostics d;
  job->errors = parseProgram(f, d).errors;  // the tree is destroyed on this thread too
  return nullptr;
}

}  // namespace

TEST(ParserLimits, FullDepthFitsInOneMegabyteOfStack) {
  // The IDE parses on worker threads: the deepest accepted tree must not need a big stack.
  // AddressSanitizer (debug preset) puts redzones around every frame's locals, so there the
  // same depth gets a proportionally larger stack; the release build checks the 1 MB.
  std::string s = "class Main(simulator) private x := 0 end x = ";
  for (int i = 0; i < 497; ++i) s += "f([";
  s += "1";
  for (int i = 0; i < 497; ++i) s += "])";
  s += " end";
  DeepJob job{s};
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, acumen_test::kSanitized ? 8 << 20 : 1 << 20);
  pthread_t t;
  ASSERT_EQ(pthread_create(&t, &attr, runDeep, &job), 0);
  pthread_join(t, nullptr);
  pthread_attr_destroy(&attr);
  EXPECT_EQ(job.errors, 0u);
}
