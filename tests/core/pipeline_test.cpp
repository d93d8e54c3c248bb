// The front-end pipeline facade (core/sim/pipeline.h): check, compile and load report exactly
// the diagnostics the stages gave when each caller assembled them by hand, for every golden
// file and every example; each stage runs only on a complete product of the one before; the
// symbolic pass is never skipped (the IDE's old checker skipped it and marked every lagrange
// line red); a loaded model runs bit for bit like one built stage by stage.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/lang/parser.h"
#include "core/lang/resolve.h"
#include "core/sim/hypotheses.h"
#include "core/sim/pipeline.h"
#include "core/sim/semantics_reference.h"
#include "core/sym/expand.h"
#include "tests/core/golden_support.h"

using namespace acumen;
using namespace acumen::golden;

namespace {

// The stages as `acumen-cli check` assembled them before the facade existed: the oracle.
Diagnostics byHand(const SourceFile& f) {
  Diagnostics d;
  ParseResult parsed = parseProgram(f, d);
  if (parsed.ok() && expandSymbolic(parsed.program, d)) {
    ResolvedProgram resolved;
    resolve(parsed.program, d, resolved);
  }
  return d;
}

std::string describe(const SourceFile& f, const Diagnostics& d) {
  std::string out;
  for (const Diagnostic& x : d.all()) {
    out += std::string(diagKindName(x.kind)) + " " + std::to_string(x.range.begin) + "-" +
           std::to_string(x.range.end) + " " + x.message;
    for (const DiagNote& n : x.notes)
      out += " [note " + std::to_string(n.range.begin) + " " + n.message + "]";
    out += "\n";
  }
  return out + renderDiagnostics(f, d.all());
}

std::vector<fs::path> everyModel() {
  std::vector<fs::path> out;
  for (const char* dir : {"lex", "parse", "sym", "resolve", "run"})
    for (const auto& p : filesIn(kData / dir, ".acm")) out.push_back(p);
  for (const auto& p : filesIn(fs::path(ACUMEN_SOURCE_DIR) / "examples", ".acm")) out.push_back(p);
  return out;
}

constexpr const char* kLagrangePendulum = R"(
class Pendulum(m, l, g)
  private a := 0.5; a' := 0; a'' := 0; L := 0 end
  L = 0.5*m*(l*a')^2 + m*g*l*cos(a);
  lagrange L over a
end
class Main(simulator)
  private p := create Pendulum(1, 2, 9.81) end
  simulator.endTime := 1
end
)";

}  // namespace

TEST(Pipeline, ReportsTheSameDiagnosticsAsTheStagesByHandForEveryGoldenFileAndExample) {
  auto files = everyModel();
  ASSERT_GE(files.size(), 80u);
  size_t withErrors = 0;
  for (const auto& p : files) {
    SourceFile f(p.filename().string(), readFile(p));
    Diagnostics want = byHand(f);
    CheckedProgram got = check(f);
    EXPECT_EQ(describe(f, got.diags), describe(f, want)) << p;
    EXPECT_EQ(got.ok(), !want.hasErrors()) << p;
    // compile() on the same file: a model exactly when check found no error, same messages.
    Diagnostics compiled;
    std::optional<CompiledModel> model = compile(f, compiled);
    EXPECT_EQ(model.has_value(), got.ok()) << p;
    EXPECT_EQ(describe(f, compiled), describe(f, want)) << p;
    if (want.hasErrors()) ++withErrors;
  }
  EXPECT_GE(withErrors, 30u);  // the fail_ files of every stage are among them
}

TEST(Pipeline, RunsTheSymbolicPassBeforeResolving) {
  SourceFile f("pendulum.acm", kLagrangePendulum);
  // Without the symbolic pass the resolver rejects the lagrange statement's primed names.
  Diagnostics skipped;
  ParseResult parsed = parseProgram(f, skipped);
  ASSERT_TRUE(parsed.ok());
  ResolvedProgram rp;
  ASSERT_FALSE(resolve(parsed.program, skipped, rp)) << "the test model needs the symbolic pass";
  CheckedProgram c = check(f);
  EXPECT_TRUE(c.ok()) << c.rendered();
  EXPECT_TRUE(c.diags.all().empty()) << c.rendered();
  EXPECT_GE(c.resolved.mainClass, 0);
}

TEST(Pipeline, StopsAfterASyntaxErrorSoNoFollowOnErrorsAppear) {
  // `y` is undeclared, but the resolver must not run on a tree with a syntax error.
  SourceFile f("bad.acm", "class Main(simulator) private x := 1 end\n  x = y +;\nend\n");
  CheckedProgram c = check(f);
  EXPECT_FALSE(c.parsed);
  EXPECT_FALSE(c.expanded);
  EXPECT_FALSE(c.ok());
  ASSERT_EQ(c.diags.all().size(), 1u) << c.rendered();
  EXPECT_EQ(c.diags.all()[0].kind, DiagKind::Expected);
  EXPECT_FALSE(compile(c).has_value());
  // The classes that could be parsed stay available (the IDE completes their fields).
  ASSERT_EQ(c.program.classes.size(), 1u);
  EXPECT_EQ(c.program.classes[0].name, "Main");
}

TEST(Pipeline, StopsAfterASymbolicError) {
  // Two unknowns, one equation: a symbolic error; the undeclared `q` would be a static one.
  SourceFile f("bad.acm",
               "class Main(simulator) private x := 0; x' := 0; x'' := 0; y := 0; y' := 0; "
               "y'' := 0 end\n  implicit x'', y'' x'' + y'' = q end\nend\n");
  CheckedProgram c = check(f);
  EXPECT_TRUE(c.parsed);
  EXPECT_FALSE(c.expanded);
  ASSERT_FALSE(c.diags.all().empty());
  for (const Diagnostic& d : c.diags.all())
    EXPECT_NE(d.kind, DiagKind::UndeclaredVariable) << c.rendered();
}

TEST(Pipeline, OptionsReachTheStages) {
  // strict2013: FIX-1's warning (missing ';' after an inner 'end') becomes an error.
  const char* fix1 =
      "class Main(simulator) private x := 0 end\n  if x > 1 x = 0 end\n  x = 1\nend\n";
  SourceFile f("fix1.acm", fix1);
  CheckedProgram lenient = check(f);
  EXPECT_TRUE(lenient.ok()) << lenient.rendered();
  ASSERT_EQ(lenient.diags.all().size(), 1u) << lenient.rendered();
  EXPECT_EQ(lenient.diags.all()[0].kind, DiagKind::MissingSemicolonAccepted);
  FrontEndOptions strict;
  strict.strict2013 = true;
  EXPECT_FALSE(check(f, strict).ok());

  // collectDerived: the systems of implicit/lagrange (acumen-cli derive).
  SourceFile p("pendulum.acm", kLagrangePendulum);
  EXPECT_TRUE(check(p).derived.empty());
  FrontEndOptions derive;
  derive.collectDerived = true;
  CheckedProgram d = check(p, derive);
  ASSERT_EQ(d.derived.size(), 1u);
  EXPECT_EQ(d.derived[0].className, "Pendulum");
  ASSERT_EQ(d.derived[0].unknowns.size(), 1u);
  EXPECT_EQ(d.derived[0].unknowns[0].str(), "a''");

  // ext = false: `lagrange` and `over` are ordinary names, so the statement is a syntax error.
  FrontEndOptions noExt;
  noExt.ext = false;
  EXPECT_FALSE(check(p, noExt).parsed);
}

TEST(Pipeline, LoadRunsBitForBitLikeTheStagesByHand) {
  SourceFile f("pendulum.acm", kLagrangePendulum);
  Diagnostics d;
  std::optional<CompiledModel> model = compile(f, d);
  ASSERT_TRUE(model) << renderDiagnostics(f, d.all());
  sim::Simulation byHandSim(*model, *sim::registry().find("traditional"));
  ASSERT_EQ(byHandSim.run(), sim::RunStatus::Finished);

  LoadedModel loaded = load(f);
  ASSERT_TRUE(loaded) << loaded.rendered();
  EXPECT_EQ(&loaded.simulation->semantics(), &sim::registry().defaultSemantics());
  ASSERT_EQ(loaded.simulation->run(), sim::RunStatus::Finished);
  EXPECT_EQ(sim::finalStoreJson(*loaded.model, loaded.simulation->state().store(),
                                loaded.simulation->time(), 0),
            sim::finalStoreJson(*model, byHandSim.state().store(), byHandSim.time(), 0));
  EXPECT_EQ(loaded.simulation->stepCount(), byHandSim.stepCount());
}

TEST(Pipeline, LoadHonoursTheRequestedSemanticsAndOptions) {
  RunRequest r;
  r.semantics = sim::registry().find("rk4");
  ASSERT_NE(r.semantics, nullptr);
  r.simulation.endTime = 0.25;
  LoadedModel loaded = load(SourceFile("pendulum.acm", kLagrangePendulum), r);
  ASSERT_TRUE(loaded) << loaded.rendered();
  EXPECT_EQ(&loaded.simulation->semantics(), r.semantics);
  ASSERT_EQ(loaded.simulation->run(), sim::RunStatus::Finished);
  EXPECT_DOUBLE_EQ(loaded.simulation->time(), 0.25);
}

TEST(Pipeline, LoadOfABrokenModelGivesDiagnosticsAndNoSimulation) {
  LoadedModel loaded = load(SourceFile("bad.acm", "class Main(simulator) x = 1 end\n"));
  EXPECT_FALSE(loaded);
  EXPECT_EQ(loaded.model, nullptr);
  ASSERT_TRUE(loaded.diags.hasErrors());
  EXPECT_EQ(loaded.diags.all()[0].kind, DiagKind::UndeclaredVariable) << loaded.rendered();
  EXPECT_EQ(loaded.rendered().rfind("bad.acm:1:", 0), 0u) << loaded.rendered();
}

// FIX-19 (DIALECT-2015 1.4): no explicit choice -> the #semantics directive -> the dialect's
// default; an explicit choice overrides the directive.
TEST(Pipeline, ChoosesTheSemanticsOfTheFile) {
  auto idOf = [](const char* text, const char* requested = nullptr) {
    RunRequest r;
    r.semantics = requested ? sim::registry().find(requested) : nullptr;
    LoadedModel m = load(SourceFile("f.acm", text), r);
    return m ? m.simulation->semantics().info().id : "error: " + m.rendered();
  };
  const char* m2015 = "model Main(simulator) =\ninitially x = 0\nalways x = 1\n";
  EXPECT_EQ(idOf(m2015), "reference-2015");
  EXPECT_EQ(idOf("class Main(simulator)\n  private x := 0 end\nend\n"), "traditional");
  std::string with2014 = std::string("#semantics \"2014 Reference\"\n") + m2015;
  EXPECT_EQ(idOf(with2014.c_str()), "reference-2014");
  EXPECT_EQ(idOf(with2014.c_str(), "traditional"), "traditional");
}

// An enclosure semantics in #semantics parses; it is an error only when it would choose.
TEST(Pipeline, AnUnavailableSemanticsIsAnErrorOnlyWhenItChooses) {
  SourceFile f("enc.acm",
               "#semantics \"enclosure2014-contraction\"\n"
               "model Main(simulator) =\ninitially x = 1, x' = 0\nalways x' = -x\n");
  CheckedProgram checked = check(f);
  EXPECT_TRUE(checked.ok()) << checked.rendered();
  LoadedModel chosen = load(f);
  EXPECT_FALSE(chosen);
  ASSERT_TRUE(chosen.diags.hasErrors());
  EXPECT_EQ(chosen.diags.all()[0].kind, DiagKind::UnknownSemantics);
  EXPECT_NE(chosen.rendered().find("enc.acm:1:1: error: semantics \"enclosure2014-contraction\" "
                                   "not available"),
            std::string::npos)
      << chosen.rendered();
  RunRequest r;
  r.semantics = sim::registry().find("reference-2015");
  LoadedModel overridden = load(f, r);
  ASSERT_TRUE(overridden) << overridden.rendered();
  EXPECT_FALSE(overridden.diags.hasErrors());
  EXPECT_NE(overridden.rendered().find("warning"), std::string::npos);
  EXPECT_EQ(overridden.simulation->run(), sim::RunStatus::Finished);
}

// The static checks of Reference 2014/2015 run when one of them is chosen, not under
// traditional (DIALECT-2015 5.1).
TEST(Pipeline, ReferenceRulesApplyWhenAReferenceSemanticsIsChosen) {
  SourceFile f("h.acm",
               "model Main(simulator) =\ninitially x = 0\n"
               "always if x > 0 then hypothesis x < 1 noelse\n");
  LoadedModel byDefault = load(f);
  EXPECT_FALSE(byDefault);
  ASSERT_TRUE(byDefault.diags.hasErrors());
  EXPECT_EQ(byDefault.diags.all()[0].kind, DiagKind::SemanticsRule) << byDefault.rendered();
  RunRequest r;
  r.semantics = sim::registry().find("traditional");
  EXPECT_TRUE(load(f, r)) << load(f, r).rendered();
}

// FIX-21, FIX-27 (DIALECT-2015 2.2, 5.4): `create f.g()` in `initially` and the field test
// `a?f` run under Reference 2015 (HEAD's own 13_Simulator_Parameters demo: the appended
// Parameters model, created through simulator.parameters, has no field a); every other
// semantics refuses them at load, each at its position.
TEST(Pipeline, FieldTestsAndCreateFromAFieldInInitiallyAreReference2015Only) {
  SourceFile f("p.acm",
               "model Main(simulator) =\n"
               "initially p = create simulator.parameters(), hasA = true, hasP = false\n"
               "always hasA = p?a, hasP = p?parent, simulator.endTime += 0.1\n");
  LoadedModel m = load(f);  // a 2015 file: reference-2015 by default
  ASSERT_TRUE(m) << m.rendered();
  ASSERT_EQ(m.simulation->run(), sim::RunStatus::Finished) << m.simulation->error()->message;
  const Store& st = m.simulation->state().store();
  const CompiledModel& cm = m.simulation->model();
  const ClassInfo& main = cm.classes[static_cast<size_t>(cm.mainClass)];
  auto field = [&](const char* name) {
    int32_t slot = main.slotByName[static_cast<size_t>(cm.nameId(Name{name, 0}))];
    return st.slot(0, slot);
  };
  ASSERT_TRUE(field("p").isObject());
  uint32_t p = field("p").objectIndex();
  EXPECT_EQ(cm.classes[static_cast<size_t>(st.objects[p].cls)].name, "Parameters");
  EXPECT_EQ(st.idText(p), "#0.1");
  EXPECT_FALSE(field("hasA").asBool());
  EXPECT_TRUE(field("hasP").asBool());
  for (const char* id : {"traditional", "reference-2014", "rk4"}) {
    RunRequest r;
    r.semantics = sim::registry().find(id);
    LoadedModel refused = load(f, r);
    EXPECT_FALSE(refused) << id;
    std::string text = refused.rendered();
    EXPECT_NE(text.find("p.acm:2:15: error: create of a model held in a field is not supported "
                        "in 'initially' by this semantics (FIX-21"),
              std::string::npos)
        << id << "\n"
        << text;
    EXPECT_NE(text.find("p.acm:3:15: error: the field test '?' is not supported by this "
                        "semantics (FIX-27"),
              std::string::npos)
        << id << "\n"
        << text;
  }
}

// FIX-20: an undirected equation (or the 2016 derivative notation) runs under every semantics
// after the symbolic pass; traditional and reference-2014, which the real Acumen runs without
// BTA, say so with a warning at the first one. x'' + k*x = 0 with k = 4: x = cos(2t).
TEST(Pipeline, TheDerivativeNotationWarnsWhereHeadNeedsBta) {
  SourceFile f(
      "o.acm",
      "model Main(simulator) =\n"
      "initially x = 1, x' = 0, x'' = 0, k = 0\n"
      "always k = 4, x'' + k*x = 0, simulator.timeStep += 0.001, simulator.endTime += 1\n");
  for (const char* id : {"traditional", "reference-2014", "reference-2015", "dopri45"}) {
    RunRequest r;
    r.semantics = sim::registry().find(id);
    LoadedModel m = load(f, r);
    ASSERT_TRUE(m) << id << "\n" << m.rendered();
    bool warns = std::string(id) == "traditional" || std::string(id) == "reference-2014";
    std::string text = m.rendered();
    EXPECT_EQ(text.find("o.acm:3:15: warning: under ") != std::string::npos, warns) << id << "\n"
                                                                                    << text;
    if (warns) {
      EXPECT_NE(text.find("(FIX-20)"), std::string::npos) << text;
    }
    ASSERT_EQ(m.simulation->run(), sim::RunStatus::Finished) << id;
    const Store& st = m.simulation->state().store();
    const CompiledModel& cm = m.simulation->model();
    const ClassInfo& main = cm.classes[static_cast<size_t>(cm.mainClass)];
    int32_t x = main.slotByName[static_cast<size_t>(cm.nameId(Name{"x", 0}))];
    double t = m.simulation->state().time();
    EXPECT_NEAR(st.slot(0, x).asDouble(), std::cos(2 * t), 5e-3) << id << " at t = " << t;
  }
}

// DIALECT-2015 5.1: a hypothesis written in a 2015 file is compiled with the fields it reads,
// and Reference 2015 reports it (x = t passes x < 0.5 until t = 0.5).
TEST(Pipeline, HypothesesOfA2015FileAreCompiledAndReported) {
  LoadedModel m = load(SourceFile("h.acm",
                                  "model Main(simulator) =\ninitially x = 0, x' = 1\n"
                                  "always x' = 1, simulator.endTime += 1,\n"
                                  "  hypothesis \"low\" x < 0.5\n"));
  ASSERT_TRUE(m) << m.rendered();
  const ClassInfo& main = m.model->classes[static_cast<size_t>(m.model->mainClass)];
  ASSERT_EQ(main.hypotheses.size(), 1u);
  EXPECT_EQ(main.hypotheses[0].name, "low");
  EXPECT_EQ(main.hypotheses[0].dotText, std::vector<std::string>{"x"});
  EXPECT_EQ(m.simulation->run(), sim::RunStatus::Finished);
  const sim::HypothesisLog* log = sim::hypothesisLog(m.simulation->state());
  ASSERT_NE(log, nullptr);
  std::string report = log->reportText();
  EXPECT_NE(report.find("low"), std::string::npos) << report;
  EXPECT_NE(report.find("Falsified"), std::string::npos) << report;
}

// Issue 12 item 5: every check shows an unknown #semantics at its position as a warning (only
// a run that would use it fails); the run's error replaces that warning, never doubles it.
TEST(Pipeline, CheckWarnsAboutAnUnknownSemanticsWhereItIsWritten) {
  SourceFile f("u.acm",
               "#semantics \"2016 Fantastic\"\n"
               "model Main(simulator) =\ninitially x = 1, x' = 0\nalways x' = -x\n");
  CheckedProgram checked = check(f);
  EXPECT_TRUE(checked.ok()) << checked.rendered();
  ASSERT_EQ(checked.diags.all().size(), 1u) << checked.rendered();
  EXPECT_NE(checked.rendered().find("u.acm:1:1: warning: Unrecognized semantics string: 2016 "
                                    "Fantastic (a run needs a semantics chosen by --semantics"),
            std::string::npos)
      << checked.rendered();
  LoadedModel chosen = load(f);
  EXPECT_FALSE(chosen);
  ASSERT_EQ(chosen.diags.all().size(), 1u) << chosen.rendered();
  EXPECT_NE(chosen.rendered().find("u.acm:1:1: error: Unrecognized semantics string"),
            std::string::npos)
      << chosen.rendered();
  RunRequest r;
  r.semantics = sim::registry().find("reference-2015");
  LoadedModel overridden = load(f, r);
  ASSERT_TRUE(overridden) << overridden.rendered();
  ASSERT_EQ(overridden.diags.all().size(), 1u) << overridden.rendered();
  EXPECT_NE(overridden.rendered().find("warning: Unrecognized semantics string: 2016 Fantastic "
                                       "(ignored: the run uses reference-2015)"),
            std::string::npos)
      << overridden.rendered();
}
