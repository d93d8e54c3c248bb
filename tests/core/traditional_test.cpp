// The Traditional semantics (spec 7 and 8): the numbered examples and rules with the values the
// spec gives.
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

TEST(Traditional, EndRuleRepeatedAddition) {  // 8.7
  auto r = run("class Main(simulator) end");
  ASSERT_EQ(r->status, sim::RunStatus::Finished);
  expectBits(r->time(), 10.009999999999831, "time");
  sim::SimulationOptions o;
  o.endTime = 0;  // one continuous step still runs
  auto z = run("class Main(simulator) end", "traditional", o);
  expectBits(z->time(), 0.01, "time with endTime 0");
}

TEST(Traditional, DiscreteAssignmentsAreSimultaneous) {  // 8.4: x := y; y := x swaps
  auto r = start(
      "class Main(simulator)\n  private x := 1; y := 2; done := false end\n"
      "  if not(done)  x := y; y := x; done := true  end\nend\n");
  ASSERT_EQ(r->sim->stepToNextRow(), sim::RunStatus::Running);
  EXPECT_EQ(r->field("#0", "x").asInt(), 2);
  EXPECT_EQ(r->field("#0", "y").asInt(), 1);
}

TEST(Traditional, IntegrationDependsOnDeclarationsOnly) {  // 4.4
  sim::SimulationOptions o;
  o.endTime = 0.015;
  auto r =
      run("class Main(simulator)\n  private up := false; h := 1; h' := 0; h'' := -10 end\n"
          "  if up  h'' = -9.81  else  h' = 0  end\nend\n",
          "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  // h' = 0 then h' += h''*h: h' does not stay at 0.
  expectBits(r->num("#0", "h'"), 0.0 + -10 * 0.01, "h'");
}

TEST(Traditional, SemiImplicitEulerOrder) {  // 8.5
  sim::SimulationOptions o;
  o.endTime = 0.005;
  auto r = run("class Main(simulator)\n  private x := 1; x' := 2; x'' := 0 end\n  x'' = -x\nend\n",
               "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished);
  double xdd = -1.0, xd = 2.0 + xdd * 0.01, x = 1.0 + xd * 0.01;
  expectBits(r->num("#0", "x''"), xdd, "x''");
  expectBits(r->num("#0", "x'"), xd, "x'");
  expectBits(r->num("#0", "x"), x, "x (uses the new x')");
}

TEST(Traditional, ConflictsOfSection89) {
  auto cont = run("class Main(simulator)\n  private x := 0 end\n  x = 1;\n  x = 2\nend\n");
  EXPECT_EQ(cont->status, sim::RunStatus::Error);
  EXPECT_NE(cont->errorText().find("repeated continuous assignment to x"), std::string::npos)
      << cont->errorText();
  auto same = run(
      "class Main(simulator)\n  private x := 0; y := 0 end\n  x = 1;  x = 1;  y := 3;  y := 3;\n"
      "  simulator.endTime := 0.01\nend\n");
  EXPECT_EQ(same->status, sim::RunStatus::Finished) << same->errorText();
  auto kinds = run("class Main(simulator)\n  private y := 0 end\n  y := 1;  y := 1.0\nend\n");
  EXPECT_EQ(kinds->status, sim::RunStatus::Error);  // 1 and 1.0 differ (5.2)
  EXPECT_NE(kinds->errorText().find("repeated discrete assignment to y"), std::string::npos);
  // Even when the field already holds one of the values (15, item 1).
  auto held = run("class Main(simulator)\n  private y := 1 end\n  y := 1;  y := 2\nend\n");
  EXPECT_EQ(held->status, sim::RunStatus::Error);
  auto mixed =
      run("class Main(simulator)\n  private x := 0; x' := 0 end\n  x' = 1;\n  x := 5;\n"
          "  simulator.endTime := 0\nend\n");
  EXPECT_EQ(mixed->status, sim::RunStatus::Finished)
      << mixed->errorText();  // := and = on one field: allowed
  expectBits(mixed->num("#0", "x"), 5.0 + 1 * 0.01, "x");
}

TEST(Traditional, DiscretisedControllerNeverUpdates) {  // 8.10
  auto r =
      run("class Main(simulator)\n  private c := 0; c' := 1; u := 0; T := 0.1 end\n  c' = 1;\n"
          "  if c > T  c := 0;  u = 5  end\nend\n");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(r->field("#0", "u").asInt(), 0);
  auto fixed =
      run("class Main(simulator)\n  private c := 0; c' := 1; u := 0; T := 0.1 end\n  c' = 1;\n"
          "  if c > T  c := 0;  u := 5  end\nend\n");
  ASSERT_EQ(fixed->status, sim::RunStatus::Finished);
  EXPECT_EQ(fixed->field("#0", "u").asInt(), 5);
}

TEST(Traditional, SwitchMatchesKindsExactly) {  // QUIRK-7
  auto r = run(
      "class Main(simulator)\n  private m := 1.0 end\n  switch m  case 1  m := 2.0  end\nend\n");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("no case matching 1.0"), std::string::npos) << r->errorText();
}

TEST(Traditional, CreateIdsAreDepthFirst) {  // 7.2, 7.5
  auto r = start(
      "class Main(simulator)\n  private a := create A(); b := create B() end\nend\n"
      "class A() private x := create B(); y := create B() end end\n"
      "class B() private k := 0 end end\n");
  ASSERT_EQ(r->sim->stepToNextRow(), sim::RunStatus::Running);
  std::vector<std::string> ids;
  for (const auto& o : r->trace.objects()) ids.push_back(o.id + ":" + o.className);
  EXPECT_EQ(ids, (std::vector<std::string>{"#0:Main", "#0.0:Simulator", "#0.1:A", "#0.1.0:B",
                                           "#0.1.1:B", "#0.2:B"}));
  EXPECT_EQ(formatValue(r->field("#0", "b"),
                        [&](uint32_t o) { return r->sim->state().store().idText(o); }),
            "#0.2");
}

TEST(Traditional, TerminateReparentsChildren) {  // 7.6
  auto r = start(
      "class Main(simulator)\n  private a := create A(); n := 0 end\n"
      "  if n == 0  terminate a;  n := 1  end\nend\n"
      "class A() private x := create B() end end\nclass B() private k := 0 end end\n");
  ASSERT_EQ(r->sim->stepToNextRow(), sim::RunStatus::Running);
  const Store& st = r->sim->state().store();
  EXPECT_EQ(r->object("#0.1"), kNoObject);
  uint32_t b = r->object("#0.1.0");
  ASSERT_NE(b, kNoObject);
  EXPECT_EQ(st.objects[b].parent, Store::kMain);  // keeps its id, new parent
  // Reading through the dangling reference fails clearly (FIX-12).
  auto d =
      run("class Main(simulator)\n  private a := create A(); n := 0; k := 0 end\n"
          "  if n == 0  terminate a;  n := 1  end;\n  if n == 1  k := a.k  end\nend\n"
          "class A() private k := 0 end end\n");
  EXPECT_EQ(d->status, sim::RunStatus::Error);
  EXPECT_NE(d->errorText().find("object #0.1 no longer exists"), std::string::npos)
      << d->errorText();
  auto m = run("class Main(simulator)\n  terminate self\nend\n");
  EXPECT_NE(m->errorText().find("Main cannot be terminated"), std::string::npos) << m->errorText();
}

TEST(Traditional, AccessRules) {  // 7.7
  auto r =
      run("class Main(simulator)\n  private a := create A(); b := 0 end\nend\n"
          "class A() private c := create C(); v := 0 end\n  v = c.k\nend\n"
          "class C() private k := 3; g := 0 end\n  g = parent.v\nend\n");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("is neither self nor a child of self"), std::string::npos)
      << r->errorText();
  // Only Main sees the time.
  auto t =
      run("class Main(simulator)\n  private a := create A(simulator) end\nend\n"
          "class A(s) private t := 0 end\n  t = s.time\nend\n");
  EXPECT_EQ(t->status, sim::RunStatus::Error);
  EXPECT_NE(t->errorText().find("object #0.0 is neither self nor a child of self"),
            std::string::npos);
}

TEST(Traditional, ContinuousWritesIntoSiblingsAreNotChecked) {  // 7.7 last point
  auto r =
      run("class Main(simulator)\n  private a := create A(); b := create B(0) end\n"
          "  b.o := a;  simulator.endTime := 0\nend\nclass A() private v := 0 end end\n"
          "class B(o) private w := 0 end\n  if o ~= 0  o.v = 7  end\nend\n");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(r->field("#0.1", "v").asInt(), 7);
}

TEST(Traditional, ChildrenListAndClassName) {  // 6.7, 7.8
  auto r =
      run("class Main(simulator)\n  private a := create A(1); b := create A(2); s := 0; n := 0; ok "
          ":= false end\n"
          "  s = sum c.k for c in children if c.className == type(A);\n  n = length(children);\n"
          "  ok = a.parent == self;\n  simulator.endTime := 0\nend\nclass A(k) end\n");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(r->num("#0", "s"), 3.0);
  EXPECT_TRUE(r->field("#0", "s").isDouble());
  EXPECT_EQ(r->field("#0", "n").asInt(), 3);  // the simulator and the two As
  EXPECT_TRUE(r->field("#0", "ok").asBool());
}

TEST(Traditional, LetSumRangeAndIndexing) {  // 3.5 Demo, 6.7
  sim::SimulationOptions o;
  o.endTime = 0.5;
  auto r = run(
      "class Main(simulator)\n  private d := create Demo(0.2) end\nend\n"
      "class Demo(k)\n  private\n    v := [1, 2.5, -3];  m := [[1, 0], [0, 1]];\n"
      "    n := 0;  r := 0;  s := \"idle\";  t := 0;  t' := 1; q := 0\n  end\n"
      "  n = sum i*i for i in 1:4 if i % 2 == 0;\n  if s == \"idle\" && t > k\n    s := \"busy\"\n "
      " end;\n"
      "  q = let a = 2; b = 3 in a * b end;\n"
      "  switch s\n    case \"idle\"  r = 0\n    case \"busy\"  r = m(1, 1) + v(1)\n  end\nend\n",
      "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(r->num("#0.1", "n"), 20.0);
  EXPECT_EQ(r->field("#0.1", "s").str(), "busy");
  EXPECT_EQ(r->num("#0.1", "r"), 3.5);
  EXPECT_EQ(r->field("#0.1", "q").asInt(), 6);
}

TEST(Traditional, CreateThroughClassValue) {  // 7.5 step 1
  auto r = run(
      "class Main(simulator)\n  private g := Ant; done := false end\n"
      "  if not(done)  for c = [Ant, Bee]  create c(0)  end;  create g(1);  done := true  end;\n"
      "  simulator.endTime := 0\nend\nclass Ant(x) end\nclass Bee(x) end\n");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_NE(r->object("#0.3"), kNoObject);
  auto bad =
      run("class Main(simulator)\n  private g := 3; done := false end\n"
          "  if not(done)  create g(1);  done := true  end\nend\n");
  EXPECT_NE(bad->errorText().find("3 is not a class name"), std::string::npos) << bad->errorText();
  auto arity =
      run("class Main(simulator)\n  private g := Ant; done := false end\n"
          "  if not(done)  create g();  done := true  end\nend\nclass Ant(x) end\n");
  EXPECT_NE(arity->errorText().find("not enough arguments to create Ant"), std::string::npos);
}

TEST(Traditional, FixedPointBoundFix13) {
  sim::SimulationOptions o;
  o.limits.maxDiscreteSteps = 1000;
  auto r =
      run("class Main(simulator)\n  private n := 0 end\n  n := n + 1\nend\n", "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("does not reach a fixed point at time 0.0"), std::string::npos)
      << r->errorText();
  EXPECT_NE(r->errorText().find("#0.n"), std::string::npos) << r->errorText();
}

TEST(Traditional, NaNAssignedTwiceIsNoChangeFix14) {
  auto r = run(
      "class Main(simulator)\n  private z := 0 end\n  z := 0/0;\n  simulator.endTime := 0\nend\n");
  EXPECT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
}

TEST(Traditional, NaNReachingAStateVariableIsAnError) {
  auto r = run("class Main(simulator)\n  private x := 1; x' := 0 end\n  x' = sqrt(x - 2)\nend\n");
  ASSERT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("NaN or infinity reached the state variable x of #0 : Main"),
            std::string::npos)
      << r->errorText();
  EXPECT_NE(r->errorText().find("at time 0.0, object #0 : Main, field x"), std::string::npos)
      << r->errorText();
}

TEST(Traditional, LiveObjectBound) {
  sim::SimulationOptions o;
  o.limits.maxLiveObjects = 100;
  auto r = run("class Main(simulator)\n  create A()\nend\nclass A() end\n", "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("too many live objects (the limit is 100; limit max-objects: "
                                "--max-objects, or Model > Limits... in the IDE)"),
            std::string::npos)
      << r->errorText();
}

TEST(Traditional, ExpectsObserves) {  // 8.12
  auto ok =
      run("class Main(simulator)\n  private n := 3 end\n  simulator.expects := 3.0;  "
          "simulator.observes := n\nend\n");
  EXPECT_EQ(ok->status, sim::RunStatus::Finished) << ok->errorText();
  auto bad =
      run("class Main(simulator)\n  private n := 2 end\n  simulator.expects := 3.0;  "
          "simulator.observes := n\nend\n");
  EXPECT_EQ(bad->status, sim::RunStatus::Error);
  EXPECT_NE(bad->errorText().find("expected 3.0 but observed 2"), std::string::npos)
      << bad->errorText();
}

TEST(Traditional, TimeStepChangesApplyFromTheNextStatement) {  // 7.4
  auto r =
      run("class Main(simulator)\n  private t := 0; t' := 1 end\n  simulator.timeStep := 0.5;\n"
          "  simulator.endTime := 1\nend\n");
  ASSERT_EQ(r->status, sim::RunStatus::Finished);
  EXPECT_EQ(r->time(), 1.5);
  EXPECT_EQ(r->num("#0", "t"), 1.5);
}
