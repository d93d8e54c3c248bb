// The 2015 dialect's front end (DIALECT-2015 1, 2, 5, 7): dialect recognition, directives,
// desugaring to the 2013 core (each 2015 text must give the AST of its hand translation), the
// `_3D` defaults, QUIRK-15, the golden files of tests/data/dialect2015/, and runs that must
// agree with the 2013 form of the same model.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/lang/lexer.h"
#include "core/lang/parser.h"
#include "core/lang/pretty.h"
#include "core/lang/resolve.h"
#include "core/sim/pipeline.h"
#include "core/sym/expand.h"
#include "tests/core/golden_support.h"
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::golden;

namespace {

ParseResult parse(const std::string& text, Diagnostics& d, const std::string& name = "t.acm") {
  SourceFile f(name, text);
  return parseProgram(f, d);
}

// The 2015 text and the 2013 text parse to equal programs, without diagnostics.
void expectSameAst(const std::string& text2015, const std::string& text2013) {
  Diagnostics d1, d2;
  ParseResult a = parse(text2015, d1);
  ParseResult b = parse(text2013, d2);
  SourceFile f1("2015.acm", text2015), f2("2013.acm", text2013);
  ASSERT_TRUE(d1.all().empty()) << renderDiagnostics(f1, d1.all());
  ASSERT_TRUE(d2.all().empty()) << renderDiagnostics(f2, d2.all());
  EXPECT_EQ(a.program.dialect, Dialect::Acumen2015);
  EXPECT_EQ(b.program.dialect, Dialect::Acumen2013);
  EXPECT_TRUE(equalProgram(a.program, b.program)) << "2015 as 2013:\n"
                                                  << printProgram(a.program) << "\nexpected:\n"
                                                  << printProgram(b.program);
}

// One expression in a 2015 model, in the prefix form of dumpExpr.
std::string dump2015(const std::string& expr) {
  Diagnostics d;
  ParseResult r = parse("model Main(simulator) = always x = " + expr + "\n", d);
  EXPECT_TRUE(d.all().empty()) << expr << ": " << (d.all().empty() ? "" : d.all()[0].message);
  if (r.program.classes.empty() || r.program.classes[0].body.empty()) return "";
  return dumpExpr(*r.program.classes[0].body[0]->exprs[1]);
}

// The value of `_3D = (shapes)` in a 2015 model.
std::string dump3D(const std::string& shapes) {
  Diagnostics d;
  ParseResult r = parse("model Main(simulator) = always _3D = (" + shapes + ")\n", d);
  EXPECT_TRUE(d.all().empty()) << shapes << ": " << (d.all().empty() ? "" : d.all()[0].message);
  if (r.program.classes.empty() || r.program.classes[0].body.empty()) return "";
  return dumpExpr(*r.program.classes[0].body[0]->exprs[1]);
}

std::string dump2013(const std::string& expr) {
  Diagnostics d;
  ParseResult r = parse("class Main(simulator) x = " + expr + " end\n", d);
  EXPECT_TRUE(d.all().empty()) << expr;
  if (r.program.classes.empty() || r.program.classes[0].body.empty()) return "";
  return dumpExpr(*r.program.classes[0].body[0]->exprs[1]);
}

}  // namespace

TEST(Dialect, EachFileIsReadByItsFirstDefinition) {
  auto dialect = [](const std::string& t) { return readFileHeader(SourceFile("t", t)).dialect; };
  EXPECT_EQ(dialect("class Main(s) end"), Dialect::Acumen2013);
  EXPECT_EQ(dialect("// c\n/* model */ #semantics \"2013 Reference\"\nclass A() end"),
            Dialect::Acumen2013);
  EXPECT_EQ(dialect("model Main(s) ="), Dialect::Acumen2015);
  EXPECT_EQ(dialect(""), Dialect::Acumen2015);  // an empty program (1.5)
  EXPECT_EQ(dialect("#include \"a.acm\"\n"), Dialect::Acumen2015);
  FileHeader h = readFileHeader(SourceFile("t", "#semantics \"2014 Reference\"\n#include \"x\"\n"));
  ASSERT_EQ(h.directives.size(), 2u);
  EXPECT_EQ(h.directives[0].kind, Directive::Semantics);
  EXPECT_EQ(h.directives[0].text, "2014 Reference");
  EXPECT_EQ(h.directives[1].text, "x");
}

TEST(Dialect, TheFirstTokenOfAFileMustBeModelOrClass) {
  Diagnostics d;
  parse("x = 1\n", d);
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].message, "'model' or 'class' expected but 'x' found");
}

TEST(Dialect, MixingNamesTheLineThatFixedTheDialect) {
  Diagnostics d;
  parse("class A()\nend\n\nmodel B() =\n", d);
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].kind, DiagKind::MixedDialects);
  EXPECT_EQ(d.all()[0].message,
            "this file uses the 2013 dialect (line 1); a 2015 definition starts here (a file keeps "
            "one dialect; put the other in an #include)");
  EXPECT_EQ(d.all()[0].range.begin, 15u);
}

TEST(Semantics, DirectiveNamesMapToOurIds) {
  std::string err;
  EXPECT_EQ(semanticsIdForDirective("2015 Reference", &err), "reference-2015");
  EXPECT_EQ(semanticsIdForDirective("2015 Optimized", &err), "reference-2015");
  EXPECT_EQ(semanticsIdForDirective("", &err), "reference-2015");  // HEAD's default
  EXPECT_EQ(semanticsIdForDirective("optimized2014", &err), "reference-2014");
  EXPECT_EQ(semanticsIdForDirective("2013 Reference", &err), "traditional");
  EXPECT_EQ(semanticsIdForDirective("reference2013", &err), "traditional");
  EXPECT_EQ(semanticsIdForDirective("2012 Parallel", &err), "sequential-2012");
  // The longest name that is a prefix wins; the rest must be "-arg...".
  EXPECT_EQ(semanticsIdForDirective("reference2014-x", &err), "reference-2014");
  EXPECT_EQ(semanticsIdForDirective("reference2014x", &err), "");
  EXPECT_EQ(err, "Unrecognized semantics string: reference2014x");
  EXPECT_EQ(semanticsIdForDirective("enclosure-pwl-contraction", &err), "");
  EXPECT_NE(err.find("not available"), std::string::npos);
}

TEST(Semantics, FIX19DirectiveElseTheDialectsDefault) {
  auto id = [](const std::string& t) {
    return defaultSemanticsId(readFileHeader(SourceFile("t", t)));
  };
  EXPECT_EQ(id("class Main(s) end"), "traditional");
  EXPECT_EQ(id("model Main(s) ="), "reference-2015");
  EXPECT_EQ(id("#semantics \"2013 Reference\"\nmodel Main(s) ="), "traditional");
  EXPECT_EQ(id("#semantics \"2014 Reference\"\nclass Main(s) end"), "reference-2014");
}

// ---- desugaring (DIALECT-2015 2.2) -----------------------------------------------------------

TEST(Desugar, TheBouncingBallOfTheSpecIsItsHandTranslation) {
  expectSameAst(R"(
model Ball(h0) =
initially
  h = h0, h' = 0, h'' = 0, _3D = ()
always
  h'' = -9.81,
  if h < 0 && h' < 0 then h'+ = -0.7 * h' noelse,
  _3D = (Sphere center = (0, 0, h) size = 0.1 color = (1, 0.5, 0))
model Main(simulator) =
initially
  b = create Ball(2)
always
  simulator.endTime+ = 5
)",
                R"(
class Ball(h0)
  private h := h0; h' := 0; h'' := 0; _3D := [] end
  h'' = -9.81;
  if h < 0 && h' < 0 h' := -0.7 * h' end;
  _3D = ["Sphere", [0, 0, h], 0.1, [1, 0.5, 0], [0, 0, 0], "Global", -1.0]
end
class Main(simulator)
  private b := create Ball(2) end
  simulator.endTime := 5
end
)");
}

TEST(Desugar, BranchesElseifNoelseMatchForeach) {
  expectSameAst(R"(
model Main(simulator) =
initially
  x = 0, m = "a", k = 0
always
  if x > 1 then k+ = 1, x+ = 0 elseif x < 0 then k+ = 2 else (k+ = 3, x+ = 1),
  if x > 5 then k+ = 4 noelse,
  match m with [ "a" claim x > 0 -> m+ = "b" | -2 -> | "b" -> m+ = "a", k+ = 0 ],
  foreach c in children do terminate c,
  foreach c in children do (terminate c, k+ = 1)
)",
                R"(
class Main(simulator)
  private x := 0; m := "a"; k := 0 end
  if x > 1 k := 1; x := 0 else if x < 0 k := 2 else k := 3; x := 1 end end;
  if x > 5 k := 4 end;
  switch m case "a" claim x > 0 m := "b" case -2 case "b" m := "a"; k := 0 end;
  for c = children terminate c end;
  for c = children terminate c; k := 1 end
end
)");
}

TEST(Desugar, QUIRK15ThenTakesEveryActionElseTakesOne) {
  // `e+ = 4` follows the if (always active); the inner else takes one create, and
  // `phase+ = false` belongs to the outer then (the 13_Simulator_Parameters form).
  expectSameAst(R"(
model A(a, b) =
model Main(simulator) =
initially
  c = true, b = 0, d = 0, e = 0, phase = true
always
  if c then b+ = 1, d+ = 2 else d+ = 3, e+ = 4,
  if phase then if c then create A(1, 2) else create A(17, 42), phase+ = false noelse
)",
                R"(
class A(a, b) end
class Main(simulator)
  private c := true; b := 0; d := 0; e := 0; phase := true end
  if c b := 1; d := 2 else d := 3 end;
  e := 4;
  if phase if c create A(1, 2) else create A(17, 42) end; phase := false end
end
)");
}

TEST(Desugar, ExpressionsBecomeThe2013Forms) {
  EXPECT_EQ(dump2015("(1, 2, 3)"), dump2013("[1, 2, 3]"));
  EXPECT_EQ(dump2015("()"), dump2013("[]"));
  EXPECT_EQ(dump2015("((1), (2))"), dump2013("[[1], [2]]"));  // QUIRK-16
  EXPECT_EQ(dump2015("((1, 2), (3, 4))"), dump2013("[[1, 2], [3, 4]]"));
  EXPECT_EQ(dump2015("((1))"), dump2013("1"));
  EXPECT_EQ(dump2015("zeros(2, 3)"), dump2013("[[0, 0, 0], [0, 0, 0]]"));
  EXPECT_EQ(dump2015("ones(2)"), dump2013("[1, 1]"));
  EXPECT_EQ(dump2015("a <> b"), dump2013("a ~= b"));
  EXPECT_EQ(dump2015("0:n"), dump2013("0:1:n"));
  EXPECT_EQ(dump2015("0:2:n"), dump2013("0:2:n"));
  EXPECT_EQ(dump2015("u cross v + u dot v"), dump2013("cross(u, v) + dot(u, v)"));
  EXPECT_EQ(dump2015("a * u dot v"), dump2013("dot(a * u, v)"));  // same level, left to right
  EXPECT_EQ(dump2015("-x"), dump2013("(-1) * x"));
  EXPECT_EQ(dump2015("-sin(x)^2"), dump2013("((-1) * sin(x))^2"));  // QUIRK-3
  EXPECT_EQ(dump2015("-2.5"), dump2013("-2.5"));
  EXPECT_EQ(dump2015("-(3)"), dump2013("-3"));
  EXPECT_EQ(dump2015("2^3^2"), dump2013("(2^3)^2"));  // QUIRK-4
  EXPECT_EQ(dump2015("let a = 1, b = a in a + b"), dump2013("let a = 1; b = a in a + b end"));
  EXPECT_EQ(dump2015("typeOf(Main)"), dump2013("type(Main)"));
  EXPECT_EQ(dump2015("sum i * i for i in 0:3 if i <> 2"),
            dump2013("sum i * i for i in 0:1:3 if i ~= 2"));
  EXPECT_EQ(dump2015("[1 .. 2]"), dump2013("[1 .. 2]"));
  EXPECT_EQ(dump2015("v(1)"), dump2013("v(1)"));
  // Indexing after a field or a call is the resolver's index form (2013: a syntax error).
  EXPECT_EQ(dump2015("a.p(0)"), "(call () (field a p) 0)");
  EXPECT_EQ(dump2015("m(1)(2)"), "(call () (call m 1) 2)");
  EXPECT_EQ(dump2015("o?f"), "(? f o)");
}

TEST(Desugar, ADiscreteAssignmentIsPlusThenEquals) {
  for (const char* form : {"x+ = 1", "x + = 1", "x+=1", "x += 1"}) {
    Diagnostics d;
    ParseResult r = parse(std::string("model Main(s) = initially x = 0 always ") + form, d);
    ASSERT_TRUE(d.all().empty()) << form;
    const Stmt& s = *r.program.classes[0].body[0];
    EXPECT_EQ(s.kind, StmtKind::Assign);
    EXPECT_EQ(s.assign, AssignKind::Discrete) << form;
  }
}

TEST(Desugar, ThreeDShapesGetTheDefaultsOfSection25) {
  auto entry = [](const std::string& shape) { return dump3D(shape); };
  // Sphere: ("Sphere", c, s, k, r, co, t)
  EXPECT_EQ(entry("Sphere"),
            dump2013(R"(["Sphere", [0, 0, 0], 0.2, [1, 1, 1], [0, 0, 0], "Global", -1.0])"));
  EXPECT_EQ(entry("Sphere radius = 0.5"),
            dump2013(R"(["Sphere", [0, 0, 0], 0.5, [1, 1, 1], [0, 0, 0], "Global", -1.0])"));
  // Box: size, else (length, width, height), each 0.4 by default.
  EXPECT_EQ(entry("Box length = 2 height = 3"),
            dump2013(R"(["Box", [0, 0, 0], [2, 0.4, 3], [1, 1, 1], [0, 0, 0], "Global", -1.0])"));
  // Cylinder: the user writes size = (length, radius); stored (radius, length) (QUIRK-19).
  EXPECT_EQ(entry("Cylinder size = (2, 0.1)"),
            dump2013(R"(["Cylinder", [0, 0, 0], [0.1, 2], [1, 1, 1], [0, 0, 0], "Global", -1.0])"));
  EXPECT_EQ(entry("Cone radius = 0.3"),
            dump2013(R"(["Cone", [0, 0, 0], [0.3, 0.4], [1, 1, 1], [0, 0, 0], "Global", -1.0])"));
  EXPECT_EQ(entry("Cylinder size = s"),
            dump2013(R"(["Cylinder", [0, 0, 0], s, [1, 1, 1], [0, 0, 0], "Global", -1.0])"));
  // Text and Obj carry their content before the coordinates; Obj's kind is upper case.
  EXPECT_EQ(entry("Text content = \"hi\" size = 0.5 coordinates = \"camera\""),
            dump2013(R"(["Text", [0, 0, 0], 0.5, [1, 1, 1], [0, 0, 0], "hi", "camera", -1.0])"));
  EXPECT_EQ(entry("Obj content = \"m.obj\""),
            dump2013(R"(["OBJ", [0, 0, 0], 0.2, [1, 1, 1], [0, 0, 0], "m.obj", "Global", -1.0])"));
  // Triangle: points, then height last.
  EXPECT_EQ(entry("Triangle height = 1"),
            dump2013(R"(["Triangle", [0, 0, 0], [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [1, 1, 1],
                        [0, 0, 0], "Global", -1.0, 1])"));
  // A 2-tuple beside + or - is widened to 3 elements; a lone one stays 2D.
  EXPECT_EQ(
      entry("Box center = (1, 2) + (x, 0)"),
      dump2013(
          R"(["Box", [1, 2, 0] + [x, 0, 0], [0.4, 0.4, 0.4], [1, 1, 1], [0, 0, 0], "Global", -1.0])"));
  EXPECT_EQ(entry("Box center = (1, 2) transparency = 0.5"),
            dump2013(R"(["Box", [1, 2], [0.4, 0.4, 0.4], [1, 1, 1], [0, 0, 0], "Global", 0.5])"));
  // QUIRK-18: a repeated attribute: the first one counts.
  EXPECT_EQ(entry("Sphere size = 1 size = 2"),
            dump2013(R"(["Sphere", [0, 0, 0], 1, [1, 1, 1], [0, 0, 0], "Global", -1.0])"));
  // Several shapes (commas optional) are a vector of entries.
  EXPECT_EQ(dump3D("(Sphere) (Sphere size = 1), Sphere"),
            dump2013(R"([["Sphere", [0, 0, 0], 0.2, [1, 1, 1], [0, 0, 0], "Global", -1.0],
                         ["Sphere", [0, 0, 0], 1, [1, 1, 1], [0, 0, 0], "Global", -1.0],
                         ["Sphere", [0, 0, 0], 0.2, [1, 1, 1], [0, 0, 0], "Global", -1.0]])"));
}

TEST(Desugar, PlotListsAreStoredAsStrings) {
  Diagnostics d;
  ParseResult r = parse("model Main(s) = initially x = 0, x' = 0, _plot = (x, x')\n", d);
  ASSERT_TRUE(d.all().empty());
  EXPECT_EQ(dumpExpr(*r.program.classes[0].privates[2].value), dump2013("[\"x\", \"x'\"]"));
}

TEST(Desugar, ClaimsAndHypothesesAreNewStatements) {
  Diagnostics d;
  ParseResult r = parse(
      "model Main(s) = initially x = 0 always claim x < 1, hypothesis \"h\" x < 2, hypothesis x < "
      "3\n",
      d);
  ASSERT_TRUE(d.all().empty());
  const auto& body = r.program.classes[0].body;
  ASSERT_EQ(body.size(), 3u);
  EXPECT_EQ(body[0]->kind, StmtKind::Claim);
  EXPECT_EQ(body[1]->kind, StmtKind::Hypothesis);
  EXPECT_EQ(body[1]->text, "h");
  EXPECT_TRUE(body[1]->hasElse);
  EXPECT_FALSE(body[2]->hasElse);
  // The resolver keeps hypotheses apart from the body that traditional runs.
  ResolvedProgram rp;
  Diagnostics d2;
  ASSERT_TRUE(resolve(r.program, d2, rp));
  const ResolvedClass& m = rp.classes[static_cast<size_t>(rp.mainClass)];
  EXPECT_TRUE(m.body.empty());
  ASSERT_EQ(m.hypotheses.size(), 2u);
  EXPECT_EQ(dumpExpr(*m.hypotheses[0]->exprs[0]), "(< (field self x) 2)");
}

TEST(Desugar, EveryProgramGetsTheParametersModel) {
  Diagnostics d;
  ParseResult r = parse("model Main(simulator) =\n", d);
  ASSERT_EQ(r.program.classes.size(), 2u);
  EXPECT_EQ(r.program.classes[1].name, "Parameters");
  EXPECT_TRUE(r.program.classes[1].synthesized);
  EXPECT_EQ(printProgram(r.program), "class Main(simulator)\nend\n");
}

// ---- includes (DIALECT-2015 1.4, FIX-17) -----------------------------------------------------

TEST(Include, ModelsOfIncludedFilesComeFirstAndPointAtTheIncludeLine) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("acumen_include_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "lib.acm") << "model Ball(h) =\ninitially x = h\n";
  std::ofstream(dir / "lib2013.acm") << "class Pair(a, b)\nend\n";  // a file of the other dialect
  std::string main =
      "#include \"lib.acm\"\n#include \"lib2013.acm\"\nmodel Main(simulator) =\n"
      "initially b = create Ball(1), p = create Pair(1, 2), y = nope\n";
  std::ofstream(dir / "main.acm") << main;
  SourceFile f((dir / "main.acm").string(), main);
  Diagnostics d;
  ParseOptions po;
  po.stdlibDir = (dir / "stdlib").string();
  ParseResult r = parseProgram(f, d, po);
  ASSERT_TRUE(d.all().empty()) << renderDiagnostics(f, d.all());
  ASSERT_EQ(r.program.classes.size(), 4u);
  EXPECT_EQ(r.program.classes[0].name, "Ball");
  EXPECT_EQ(r.program.classes[1].name, "Pair");
  EXPECT_EQ(r.program.classes[2].name, "Main");
  EXPECT_EQ(r.program.classes[0].range, (SourceRange{0, 18}));
  EXPECT_EQ(r.program.classes[1].range, (SourceRange{19, 41}));
  ResolvedProgram rp;
  EXPECT_FALSE(resolve(r.program, d, rp));  // only `nope` is wrong
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].message, "variable nope not declared");
  fs::remove_all(dir);
}

// ---- golden files ------------------------------------------------------------------------------

TEST(Dialect2015Golden, EveryFileMatchesItsExpectations) {
  auto files = filesIn(kData / "dialect2015", ".acm");
  ASSERT_GE(files.size(), 10u);
  for (const auto& p : files) {
    SourceFile f(p.string(), readFile(p));
    CheckedProgram checked = check(f);
    Diagnostics& d = checked.diags;
    if (checked.ok()) (void)chooseSemantics(checked, nullptr, d);  // FIX-19: the directive
    if (p.filename().string().rfind("fail_ref_", 0) == 0) checkReferenceRules(checked.program, d);
    expectSameDiagnostics(p, readExpectations(f.text()), actual(f, d));
  }
}

// ---- runs
// ----------------------------------------------------------------------------------------

TEST(Run2015, TheBouncingBallRunsAsIts2013Translation) {
  const char* m2015 = R"(
model Ball(h0) =
initially
  h = h0, h' = 0, h'' = 0, bounces = 0
always
  h'' = -9.81,
  if h < 0 && h' < 0 then h'+ = -0.7 * h', bounces+ = bounces + 1 noelse
model Main(simulator) =
initially
  b = create Ball(2)
always
  simulator.endTime+ = 5
)";
  const char* m2013 = R"(
class Ball(h0)
  private h := h0; h' := 0; h'' := 0; bounces := 0 end
  h'' = -9.81;
  if h < 0 && h' < 0 h' := -0.7 * h'; bounces := bounces + 1 end
end
class Main(simulator)
  private b := create Ball(2) end
  simulator.endTime := 5
end
)";
  auto a = acumen::testing::run(m2015);
  auto b = acumen::testing::run(m2013);
  ASSERT_TRUE(a->model) << a->diagText();
  ASSERT_TRUE(b->model) << b->diagText();
  // Physics: from 2 m the first impact is at sqrt(2*2/9.81) = 0.639 s, then each flight lasts
  // 0.7 times the one before: 1.278*(0.7 + 0.49 + ...) -> four impacts before t = 5 at least.
  EXPECT_GE(a->num("#0.1", "bounces"), 4.0);
  for (const char* f : {"h", "h'", "bounces"})
    EXPECT_EQ(a->num("#0.1", f), b->num("#0.1", f)) << f;  // bit for bit: -0.7*x == (-1*0.7)*x
  EXPECT_EQ(a->time(), b->time());
}

TEST(Run2015, AnInitiallyNameThatShadowsAParameterWins) {
  auto r = acumen::testing::run(R"(
model Bat(p) =
initially
  p = 10, q = 0
always
  q = p
model Main(simulator) =
initially
  b = create Bat(3)
always
  simulator.endTime+ = 0.1
)");
  ASSERT_TRUE(r->model) << r->diagText();
  EXPECT_EQ(r->num("#0.1", "p"), 10.0);
  EXPECT_EQ(r->num("#0.1", "q"), 10.0);
}

// Tuple labels (DIALECT-2015 3.1, QUIRK-22): a subject written as a tuple is compared with
// each label by value; here the second case is taken, so x' = 2 and x = 2 t.
TEST(Run2015, MatchOnATupleTakesTheEqualLabel) {
  const char* m =
      "model Main(simulator) =\n"
      "initially s1 = \"B\", s2 = 1, x = 0, x' = 0\n"
      "always\n"
      "  simulator.endTime + = 1,\n"
      "  match (s1, s2) with [ (\"A\", 1) -> x' = 1 | (\"B\", 1) -> x' = 2 | (\"B\", 2) -> x' = 3 "
      "]\n";
  for (const char* sem : {"reference-2015", "reference-2014", "traditional"}) {
    auto r = acumen::testing::run(m, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << sem << r->errorText() << r->diagText();
    EXPECT_DOUBLE_EQ(r->num("#0", "x'"), 2.0) << sem;
    EXPECT_NEAR(r->num("#0", "x"), 2.0 * r->time(), 1e-9) << sem;
  }
}
