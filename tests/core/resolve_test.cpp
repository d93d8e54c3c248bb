// The resolver (spec 4): name resolution, target checks, expansion, filtering and every static
// error of 4.8 with the FIXes, each at its source position.
#include "core/lang/resolve.h"

#include "core/lang/parser.h"
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

// Compiles `text` and expects exactly one error of `kind` at line:col.
void expectError(const std::string& text, DiagKind kind, uint32_t line, uint32_t col,
                 const std::string& words) {
  auto r = compileOnly(text);
  EXPECT_FALSE(r->model.has_value());
  bool found = false;
  for (const Diagnostic& d : r->diags.all()) {
    if (d.kind != kind || d.severity != Severity::Error) continue;
    found = true;
    LineCol lc = r->file->lineCol(d.range.begin);
    EXPECT_EQ(lc.line, line) << d.message;
    EXPECT_EQ(lc.column, col) << d.message;
    EXPECT_NE(d.message.find(words), std::string::npos) << d.message;
  }
  EXPECT_TRUE(found) << r->diagText();
}

}  // namespace

TEST(Resolve, DuplicateClass) {
  expectError("class Main(s) end\nclass A() end\nclass A() end\n", DiagKind::DuplicateClass, 3, 7,
              "class A defined twice");
}

TEST(Resolve, UndeclaredVariable) {
  expectError("class Main(s)\n  private x := 0 end\n  x = y + 1\nend\n",
              DiagKind::UndeclaredVariable, 3, 7, "variable y not declared");
}

TEST(Resolve, PrivateInitialisersSeeOnlyParameters) {
  expectError("class Main(s)\n  private a := 1; b := a end\nend\n", DiagKind::UndeclaredVariable, 2,
              24, "variable a not declared");
}

TEST(Resolve, UndefinedClassInTypeAndCreate) {
  expectError("class Main(s)\n  private c := type(Nope) end\nend\n", DiagKind::UndefinedClass, 2,
              16, "class Nope not defined");
  expectError("class Main(s)\n  private c := create Nope() end\nend\n", DiagKind::UndefinedClass, 2,
              16, "class Nope not defined");
}

TEST(Resolve, ContinuousTargetNotField) {
  expectError("class Main(s)\n  for i = 1:3  i = 2  end\nend\n", DiagKind::ContinuousTargetNotField,
              2, 16, "not a field");
}

TEST(Resolve, DiscreteTargetNotFieldFix4) {
  expectError("class Main(s)\n  private v := [1, 2] end\n  v(1) := 0\nend\n",
              DiagKind::DiscreteTargetNotField, 3, 3, "not a field");
}

TEST(Resolve, UnknownFunctionFix3) {
  expectError("class Main(s)\n  private x := 0 end\n  x = max(1, 2)\nend\n",
              DiagKind::UnknownFunction, 3, 7, "unknown function max");
}

TEST(Resolve, DuplicateDeclarationFix11) {
  // A private named like a parameter is a warning (issue 12 item 7; see parser2015_test), two
  // privates of one name stay an error.
  expectError("class Main(s)\n  private x := 0; x := 1 end\nend\n", DiagKind::DuplicateDeclaration,
              2, 19, "x declared twice");
}

TEST(Resolve, MissingLowerDerivativeFix5) {
  expectError("class Main(s)\n  private x'' := 0; x := 0 end\nend\n",
              DiagKind::MissingLowerDerivative, 2, 11, "x'' declared without x'");
}

TEST(Resolve, PrimesAfterClassNameFix16) {
  expectError("class Main(s)\n  private c := 0 end\n  c := Main'\nend\n",
              DiagKind::PrimesAfterClassName, 3, 8, "primes after the class name Main");
}

TEST(Resolve, MissingMainAndArityFix6) {
  expectError("class A() end\n", DiagKind::NoMain, 1, 1, "no class Main");
  expectError("class Main(a, b) end\n", DiagKind::MainArity, 1, 7, "exactly one parameter");
  expectError("class Main(s)\n  private b := create B(1, 2) end\nend\nclass B(x) end\n",
              DiagKind::CreateArity, 2, 16, "too many arguments to create B");
  expectError("class Main(s)\n  private b := create B() end\nend\nclass B(x) end\n",
              DiagKind::CreateArity, 2, 16, "not enough arguments to create B");
}

TEST(Resolve, AllErrorsOfOneProgramAreReported) {
  auto r = compileOnly("class Main(s)\n  private x := 0 end\n  x = y;\n  x = z\nend\n");
  size_t n = 0;
  for (const Diagnostic& d : r->diags.all()) n += d.kind == DiagKind::UndeclaredVariable;
  EXPECT_EQ(n, 2u);
}

TEST(Resolve, AppendedIntegrationFollowsDeclarations) {
  Diagnostics diags;
  SourceFile f("t.acm",
               "class Main(s)\n  private x := 0; y' := 0; y := 1; x'' := 0; x' := 0 end\nend\n");
  ParseResult p = parseProgram(f, diags);
  ResolvedProgram rp;
  ASSERT_TRUE(resolve(p.program, diags, rp)) << renderDiagnostics(f, diags.all());
  const ResolvedClass& c = rp.classes[static_cast<size_t>(rp.mainClass)];
  auto name = [&](int slot) { return c.fields[static_cast<size_t>(slot)].str(); };
  ASSERT_EQ(c.integrations.size(), 3u);
  // Groups in the order of their first declaration: x (x' += x'', x += x'), then y.
  EXPECT_EQ(name(c.integrations[0].target), "x'");
  EXPECT_EQ(name(c.integrations[0].source), "x''");
  EXPECT_EQ(name(c.integrations[1].target), "x");
  EXPECT_EQ(name(c.integrations[1].source), "x'");
  EXPECT_EQ(name(c.integrations[2].target), "y");
  EXPECT_EQ(name(c.integrations[2].source), "y'");
}

TEST(Resolve, SimulatorParametersOfOtherSemanticsAreDeleted) {
  auto r =
      run("class Main(simulator)\n  simulator.startTime := 3;\n  simulator.minTimeStep := 0.1;\n"
          "  simulator.endTime := 0.05\nend\n");
  EXPECT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  auto bad = run("class Main(simulator)\n  simulator.foo := 1\nend\n");
  EXPECT_EQ(bad->status, sim::RunStatus::Error);
  EXPECT_NE(bad->errorText().find("variable foo not declared (in object #0.0)"), std::string::npos)
      << bad->errorText();
}

TEST(Resolve, AssigningSimulatorItselfWarnsAndKeepsParameters) {
  auto r = compileOnly(
      "class Main(simulator)\n  private t := 0 end\n  if t > 1  simulator := 0  end;\n"
      "  simulator.startTime := 3\nend\n");
  ASSERT_TRUE(r->model.has_value()) << r->diagText();
  bool warned = false;
  for (const Diagnostic& d : r->diags.all()) warned |= d.kind == DiagKind::SimulatorAssigned;
  EXPECT_TRUE(warned);
  sim::Simulation s(*r->model, sim::registry().defaultSemantics());
  EXPECT_EQ(s.run(), sim::RunStatus::Error);  // startTime is kept, and is not a Traditional field
}

TEST(Resolve, IntervalsAndClaimsForTraditional) {
  auto r =
      run("class Main(simulator)\n  private a := 0; b := 0; m := \"x\" end\n  a = [1 .. 2];\n"
          "  b = 5 +/- 0.1;\n  switch m case \"x\" claim a > 100 end;\n  simulator.endTime := "
          "0\nend\n");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(r->num("#0", "a"), 1.5);
  EXPECT_TRUE(r->field("#0", "b").isInt());
  EXPECT_EQ(r->field("#0", "b").asInt(), 5);
}

TEST(Resolve, ClassNameWinsOverFieldAndParameterHidesConstant) {
  auto r = run(
      "class Main(simulator)\n  private Dot := 1; r := 0; c := 0 end\n  c := Dot;\n"
      "  simulator.endTime := 0\nend\nclass Dot() end\nclass C(pi) private r := 2*pi end end\n");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(r->field("#0", "c").kind(), ValueKind::ClassName);  // QUIRK-6
  auto p =
      run("class Main(simulator)\n  private c := create C(2) end\n  simulator.endTime := 0\nend\n"
          "class C(pi) private r := 2*pi end end\n");
  ASSERT_EQ(p->status, sim::RunStatus::Finished) << p->errorText();
  EXPECT_EQ(p->field("#0.1", "r").asInt(), 4);
}

// core/lang/functions.h: the 2015-only functions, and a static arity check.
TEST(Resolve, FunctionsOfThe2015DialectOnly) {
  expectError("class Main(s)\n  private m := [[1, 2], [3, 4]] end\n  m = trans(m)\nend\n",
              DiagKind::UnknownFunction, 3, 7, "the 2013 dialect has no trans");
  expectError("class Main(s)\n  private x := 0 end\n  x := print(x)\nend\n",
              DiagKind::UnknownFunction, 3, 8, "unknown function print");
  auto r = compileOnly(
      "model Main(simulator) =\ninitially m = ((1, 2), (3, 4)), d = 0, s = \"\"\n"
      "always d = det(trans(m)), s = format(\"%.1f\", print(\"d=\", d))\n");
  EXPECT_TRUE(r->model.has_value()) << r->diagText();
}

TEST(Resolve, WrongNumberOfArgumentsIsStatic) {
  expectError("class Main(s)\n  private x := 0 end\n  if false x := atan2(1) end\nend\n",
              DiagKind::UnknownFunction, 3, 17, "function atan2 takes 2 arguments, not 1");
  expectError("model Main(simulator) =\ninitially x = 0\nalways x = print(\"a\", 1, 2)\n",
              DiagKind::UnknownFunction, 3, 12, "function print takes 1 or 2 arguments, not 3");
}
