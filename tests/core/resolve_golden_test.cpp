// Golden files of the static passes (tests/data/resolve/, conventions of tests/data/README.md):
// each file is parsed, expanded (EXT, 14.3) and resolved (spec 4); its diagnostics must equal
// the expect-error / expect-warning comments, and every static kind of Appendix B must appear.
// Also: the resolver's work grows linearly with the number of classes.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <string>

#include "core/lang/parser.h"
#include "core/lang/resolve.h"
#include "core/sim/pipeline.h"
#include "core/support/diagnostics.h"
#include "core/sym/expand.h"
#include "tests/core/golden_support.h"

using namespace acumen;
using namespace acumen::golden;

namespace {

// The front end every caller uses (core/sim/pipeline.h): parse, symbolic pass, resolve.
CheckedProgram resolveText(const SourceFile& f) {
  return check(f);
}

}  // namespace

TEST(ResolveGolden, EveryFileMatchesItsExpectations) {
  auto files = filesIn(kData / "resolve", ".acm");
  ASSERT_GE(files.size(), 15u);
  for (const auto& p : files) {
    SourceFile f(p.filename().string(), readFile(p));
    CheckedProgram r = resolveText(f);
    ASSERT_TRUE(r.parsed) << p.filename() << " must parse:\n" << r.rendered();
    expectSameDiagnostics(p, readExpectations(f.text()), actual(f, r.diags));
    EXPECT_EQ(r.ok(), !isFailFile(p)) << p.filename();
  }
}

TEST(ResolveGolden, EveryStaticDiagnosticKindIsExercised) {
  std::set<std::string> seen;
  for (const auto& p : filesIn(kData / "resolve", ".acm"))
    for (const auto& e : readExpectations(readFile(p))) seen.insert(e.kind);
  for (DiagKind k :
       {DiagKind::DuplicateClass, DiagKind::UndeclaredVariable, DiagKind::UndefinedClass,
        DiagKind::ContinuousTargetNotField, DiagKind::DiscreteTargetNotField,
        DiagKind::UnknownFunction, DiagKind::DuplicateDeclaration, DiagKind::MissingLowerDerivative,
        DiagKind::PrimesAfterClassName, DiagKind::NoMain, DiagKind::MainArity,
        DiagKind::CreateArity, DiagKind::SimulatorAssigned}) {
    EXPECT_TRUE(seen.count(diagKindName(k))) << diagKindName(k) << " has no golden file";
  }
}

TEST(ResolveGolden, SimulatorParametersOfOtherSemanticsAreDeletedUnlessFilteringIsOff) {
  // 4.5: valid_scoping.acm writes simulator.minTimeStep (enclosure only) and endTime (both);
  // simulator_assigned.acm turns the filtering off, so its minTimeStep write stays.
  auto countWrites = [](const std::string& file, const std::string& param) {
    SourceFile f(file, readFile(kData / "resolve" / file));
    CheckedProgram r = resolveText(f);
    EXPECT_TRUE(r.ok()) << r.rendered();
    int n = 0;
    if (r.resolved.mainClass < 0) return -1;
    for (const StmtPtr& s : r.resolved.classes[static_cast<size_t>(r.resolved.mainClass)].body)
      if (s->kind == StmtKind::Assign && s->exprs[0]->kind == ExprKind::Field &&
          s->exprs[0]->name.id == param)
        ++n;
    return n;
  };
  EXPECT_EQ(countWrites("valid_scoping.acm", "minTimeStep"), 0);
  EXPECT_EQ(countWrites("valid_scoping.acm", "endTime"), 1);
  EXPECT_EQ(countWrites("simulator_assigned.acm", "minTimeStep"), 1);
}

// ---- scaling -----------------------------------------------------------------------------------

namespace {

// `n` small classes like those of the 10 MB parser test, each creating the next one.
std::string manyClasses(int n) {
  std::string text;
  text.reserve(static_cast<size_t>(n) * 300);
  for (int i = 0; i < n; ++i) {
    std::string c = std::to_string(i), next = std::to_string((i + 1) % n);
    text += "class C" + c +
            "(a, b)\n"
            "  private x := a; x' := b; x'' := 0; y := [1, 2.5, -3]; s := \"idle\" end\n"
            "  x'' = -a * x + sum k*k for k in 1:4 if k % 2 == 0;\n"
            "  if x > 0 && x' < 0 x' := -0.7 * x' end;\n"
            "  if x > 100 create C" +
            next + "(1, type(C" + c +
            ")) end;\n"
            "  switch s case \"idle\" claim x > 0 y = [x, x', 0] case \"busy\" y = -y end\n"
            "end\n";
  }
  text += "class Main(simulator) private c := create C0(1, 2) end end\n";
  return text;
}

}  // namespace

TEST(ResolveScaling, WorkPerClassDoesNotGrowWithTheNumberOfClasses) {
  // Each class name lookup costs a hash probe, not a scan of all classes: the number of names
  // compared during resolution (resolveWorkCounter) per class must be the same for 500 and
  // for 8000 classes (about 2 MB). A quadratic resolver gives 16 times more per class.
  auto workPerClass = [](int n, double* seconds) {
    SourceFile f("many.acm", manyClasses(n));
    Diagnostics d;
    ParseResult parsed = parseProgram(f, d);
    EXPECT_TRUE(parsed.ok()) << renderDiagnostics(f, d.all()).substr(0, 2000);
    ResolvedProgram rp;
    uint64_t before = resolveWorkCounter();
    auto t0 = std::chrono::steady_clock::now();
    EXPECT_TRUE(resolve(parsed.program, d, rp)) << renderDiagnostics(f, d.all()).substr(0, 2000);
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(rp.classes.size(), static_cast<size_t>(n) + 1);
    EXPECT_EQ(rp.classIndex("C" + std::to_string(n - 1)), n - 1);
    EXPECT_EQ(rp.classIndex("Main"), n);
    return static_cast<double>(resolveWorkCounter() - before) / n;
  };
  double tSmall = 0, tLarge = 0;
  double small = workPerClass(500, &tSmall);
  double large = workPerClass(8000, &tLarge);
  std::printf(
      "resolver: %.1f name comparisons per class (500 classes), %.1f (8000 classes, "
      "%.3f s)\n",
      small, large, tLarge);
  EXPECT_GT(small, 0.0);
  EXPECT_LT(large, small * 1.5);
  // About 1.5 s on the development machine (most of it first-touch page faults of the
  // output tree); the bound only catches a hang or a gross regression, not speed.
  EXPECT_LT(tLarge, 30.0);
}

// ---- every diagnostic kind has a golden file ---------------------------------------------------

TEST(GoldenCoverage, EveryDiagKindIsExercisedByAGoldenFileOrANamedUnitTest) {
  // The enumerators, read from the header itself so that a new kind cannot be forgotten here.
  std::string header = readFile(fs::path(ACUMEN_SOURCE_DIR) / "core/support/diagnostics.h");
  size_t from = header.find("enum class DiagKind {");
  ASSERT_NE(from, std::string::npos);
  std::string body = header.substr(from, header.find("};", from) - from);
  body = std::regex_replace(body, std::regex("//[^\n]*"), "");
  body = body.substr(body.find('{') + 1);
  std::vector<std::string> kinds;
  std::smatch m;
  for (std::string rest = body; std::regex_search(rest, m, std::regex(R"(([A-Za-z]\w*)\s*,?)"));
       rest = m.suffix())
    kinds.push_back(m[1]);
  ASSERT_GE(kinds.size(), 30u);
  for (size_t i = 0; i < kinds.size(); ++i)
    EXPECT_EQ(kinds[i], diagKindName(static_cast<DiagKind>(i))) << "enumerator " << i;

  // Kinds that no golden file can produce, with the unit test that covers them.
  const std::map<std::string, std::string> byUnitTest = {
      // _3D errors come from the scene stage, which the run goldens do not drive.
      {"Scene", "core_scene_test SceneErrors.*"},
  };
  std::set<std::string> seen;
  for (const auto& entry : fs::recursive_directory_iterator(kData)) {
    if (entry.path().extension() != ".acm") continue;
    for (const auto& e : readExpectations(readFile(entry.path()))) seen.insert(e.kind);
  }
  for (const std::string& k : kinds) {
    if (byUnitTest.count(k)) {
      EXPECT_FALSE(seen.count(k)) << k << " now has a golden file; drop it from the list";
      continue;
    }
    EXPECT_TRUE(seen.count(k)) << k << " is exercised by no golden file under tests/data";
  }
}
