// Run-time errors of Appendix B, one test each: message, object, field, time and position.
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

// Runs `body` as Main's body (with private section `priv`) and expects an error containing
// `words`, whose position starts at the first occurrence of `at` in the source.
void expectRuntime(const std::string& priv, const std::string& body, const std::string& words,
                   const std::string& at = "", const std::string& extra = "") {
  std::string text =
      "class Main(simulator)\n  private " + priv + " end\n  " + body + "\nend\n" + extra;
  auto r = run(text);
  ASSERT_EQ(r->status, sim::RunStatus::Error) << text;
  const Diagnostic* d = r->sim->error();
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->kind, DiagKind::Runtime);
  EXPECT_NE(d->message.find(words), std::string::npos) << d->message;
  EXPECT_NE(d->message.find("(at time "), std::string::npos) << d->message;
  if (!at.empty()) {
    size_t pos = text.find(at);
    ASSERT_NE(pos, std::string::npos);
    EXPECT_EQ(d->range.begin, pos) << d->message << "\n" << renderDiagnostic(*r->file, *d);
  }
}

}  // namespace

TEST(RuntimeErrors, Creation) {
  expectRuntime("g := 3; d := false", "if not(d)  create g();  d := true  end",
                "3 is not a class name", "create g()");
  expectRuntime("g := A; d := false", "if not(d)  create g(1, 2);  d := true  end",
                "too many arguments to create A", "create g(1, 2)", "class A() end\n");
}

TEST(RuntimeErrors, Objects) {
  expectRuntime("x := 1; y := 0", "y = x.f", "1 is not an object", "x.f");
  expectRuntime("a := create A(); y := 0", "y = let v = a.b in v.k end",
                "is neither self nor a child of self", "",
                "class A() private b := create B() end end\nclass B() private k := 1 end end\n");
  expectRuntime("a := create A()", "simulator.endTime := 1", "nested more than 1000 deep", "",
                "class A() private b := create A() end end\n"
                "class Z() end\n");
}

TEST(RuntimeErrors, Fields) {
  expectRuntime("a := create A(); y := 0", "y = a.nope",
                "variable nope not declared (in object #0.1)", "a.nope", "class A() end\n");
  expectRuntime("a := create A()", "a.nope := 1", "variable nope not declared (in object #0.1)",
                "a.nope", "class A() end\n");
}

TEST(RuntimeErrors, Control) {
  expectRuntime("m := \"z\"", "switch m  case \"a\"  m := \"b\"  end", "no case matching \"z\"");
  expectRuntime("y := 0", "for i = 3  y := i  end", "3 is neither a vector nor a list", "3  y");
  expectRuntime("y := 0", "y = sum i for i in 4", "4 is neither a vector nor a list", "4\nend");
  expectRuntime("y := 0", "if y  y := 1  end", "condition is not a boolean: 0", "y  y");
  expectRuntime("y := 0", "if y < 1 && 3  y := 1  end",
                "operand of && is not a boolean: 3");  // FIX-8
}

TEST(RuntimeErrors, Operators) {
  expectRuntime("y := 0", "y = [1] + \"a\"",
                "operator + is not defined for vector [1] and string \"a\"", "[1] + \"a\"");
  expectRuntime("y := 0", "y = cross([1, 2], [3, 4])",
                "cross product needs two vectors of length 3", "cross(");
  expectRuntime("y := 0", "y = [1] * [2]", "* is not a valid operation on vectors (vector-vector)");
  expectRuntime("v := [1, 2]; y := 0", "y = v(2)", "index 2 out of bounds", "v(2)");
  expectRuntime("v := 3; y := 0", "y = v(0)", "only vectors can be indexed", "v(0)");
  expectRuntime("v := [1, 2]; y := 0", "y = v(1.0)", "an index must be an integer", "v(1.0)");
  expectRuntime("y := 0; y' := 0", "y' = \"fast\"", "is not a number");
  expectRuntime("y := 0", "y = 7 % 0", "division by zero", "7 % 0");
  expectRuntime("y := 0", "y = sin(\"a\")", "function sin is not defined for string \"a\"");
}

TEST(RuntimeErrors, Conflicts) {
  expectRuntime("x := 0", "x := 1;  x := 2", "repeated discrete assignment to x");
  expectRuntime("x := 0", "x = 1;  x = 2", "repeated continuous assignment to x", "x = 2");
}

TEST(RuntimeErrors, ErrorNamesTimeObjectAndField) {
  auto r =
      run("class Main(simulator)\n  private b := create Ball() end\nend\n"
          "class Ball()\n  private x := 0; x' := 1; s := \"a\"; y := 0 end\n"
          "  if x > 0.5  y = s + 1  end\nend\n");
  ASSERT_EQ(r->status, sim::RunStatus::Error);
  const std::string msg = r->errorText();
  EXPECT_NE(msg.find("(at time 0.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("object #0.1 : Ball, field y)"), std::string::npos) << msg;
  LineCol lc = r->file->lineCol(r->sim->error()->range.begin);
  EXPECT_EQ(lc.line, 6u);
  EXPECT_EQ(lc.column, 19u);
  // The rows before the error are kept.
  EXPECT_GT(r->trace.rowCount(), 50u);
}

TEST(RuntimeErrors, SingularImplicitEquations) {
  auto r = compileOnly(
      "class Main(simulator)\n  private a := 0; a' := 0; a'' := 0; k := 0 end\n"
      "  implicit a''  k*a'' = 1  end\nend\n");
  if (!r->model) GTEST_SKIP() << "symbolic pass not available: " << r->diagText();
  sim::Simulation s(*r->model, sim::registry().defaultSemantics());
  ASSERT_EQ(s.run(), sim::RunStatus::Error);
  EXPECT_NE(s.error()->message.find("implicit equations are singular at time 0.0"),
            std::string::npos)
      << s.error()->message;
}

TEST(RuntimeErrors, ImplicitEquationsSolve) {
  sim::SimulationOptions o;
  o.endTime = 0.005;
  auto r = compileOnly(
      "class Main(simulator)\n  private a := 0; a' := 0; a'' := 0; b := 0; b' := 0; b'' := 0 end\n"
      "  implicit a'', b''  2*a'' + b'' = 4;  a'' - b'' = -1  end\nend\n");
  if (!r->model) GTEST_SKIP() << "symbolic pass not available: " << r->diagText();
  sim::Simulation s(*r->model, sim::registry().defaultSemantics(), o);
  ASSERT_EQ(s.run(), sim::RunStatus::Finished) << (s.error() ? s.error()->message : "");
  const Store& st = s.state().store();
  const ClassInfo& c = r->model->classes[static_cast<size_t>(r->model->mainClass)];
  auto val = [&](const char* n) {
    for (size_t k = 0; k < c.fields.size(); ++k)
      if (c.fields[k].str() == n) return st.slot(0, static_cast<int32_t>(k)).asDouble();
    return -1.0;
  };
  EXPECT_NEAR(val("a''"), 1.0, 1e-12);
  EXPECT_NEAR(val("b''"), 2.0, 1e-12);
}
