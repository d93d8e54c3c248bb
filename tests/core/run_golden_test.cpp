// Golden files of the run phase (tests/data/run/, conventions of tests/data/README.md): each
// model is compiled and run to its end with the Traditional semantics (spec 8).
//   * `// expect-final #ID.FIELD = VALUE [~ TOL]` announces a field of the final state;
//   * `// expect-error[Runtime] COL: message` announces the run-time error that ends a fail_
//     file (message including the "(at time t, object ...)" part of 8 / Appendix B);
//   * a file without fail_ must end normally and have no diagnostics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/sim/pipeline.h"
#include "core/sim/semantics.h"
#include "core/sim/simulation.h"
#include "tests/core/golden_support.h"

using namespace acumen;
using namespace acumen::golden;

namespace {

struct FinalExpectation {
  uint32_t line;
  std::string object;  // "#0.1"
  std::string field;   // "x'"
  std::string value;   // a number, or the printed form of another value ("done", true)
  std::string tolerance;
};

std::vector<FinalExpectation> readFinals(const std::string& text) {
  static const std::regex re(
      R"(//\s*expect-final\s+(#\d+(?:\.\d+)*)\.([A-Za-z_]\w*'*)\s*=\s*(.*?)(?:\s+~\s+(\S+))?\s*$)");
  std::vector<FinalExpectation> out;
  std::istringstream in(text);
  std::string line;
  for (uint32_t n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (std::regex_search(line, m, re)) out.push_back({n, m[1], m[2], m[3], m[4]});
  }
  return out;
}

bool parseNumber(const std::string& s, double* d) {
  if (s.empty()) return false;
  char* end = nullptr;
  *d = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// The value of a field of a live object of the final store, or an explanation.
bool finalValue(const sim::Simulation& sim, const std::string& id, const std::string& field,
                Value* out, std::string* why) {
  const Store& st = sim.state().store();
  const CompiledModel& m = sim.model();
  for (uint32_t o = 0; o < st.objects.size(); ++o) {
    if (!st.objects[o].alive || st.idText(o) != id) continue;
    const ClassInfo& c = m.classes[static_cast<size_t>(st.objects[o].cls)];
    for (size_t k = 0; k < c.fields.size(); ++k) {
      if (c.fields[k].str() == field) {
        *out = st.slot(o, static_cast<int32_t>(k));
        return true;
      }
    }
    *why = "no field " + field + " in " + id + " : " + c.name;
    return false;
  }
  *why = "no live object " + id;
  return false;
}

void checkFinal(const fs::path& p, const sim::Simulation& sim, const FinalExpectation& e) {
  std::string where =
      p.filename().string() + ":" + std::to_string(e.line) + ": " + e.object + "." + e.field;
  Value v;
  std::string why;
  if (!finalValue(sim, e.object, e.field, &v, &why)) {
    ADD_FAILURE() << where << ": " << why;
    return;
  }
  double want = 0;
  if (!parseNumber(e.value, &want)) {
    EXPECT_TRUE(e.tolerance.empty()) << where << ": a tolerance needs a number";
    EXPECT_EQ(formatValue(v), e.value) << where;
    return;
  }
  if (!v.isNumber()) {
    ADD_FAILURE() << where << ": expected the number " << e.value << ", found " << formatValue(v);
    return;
  }
  if (e.tolerance.empty()) {
    // Bit-exact: the values come from the spec's reference results or exact binary arithmetic.
    EXPECT_EQ(v.asDouble(), want) << where << ": " << formatDouble(v.asDouble()) << " vs "
                                  << e.value;
  } else {
    double tol = 0;
    ASSERT_TRUE(parseNumber(e.tolerance, &tol)) << where << ": bad tolerance " << e.tolerance;
    EXPECT_NEAR(v.asDouble(), want, tol) << where;
  }
}

}  // namespace

TEST(RunGolden, EveryModelEndsAsAnnounced) {
  auto files = filesIn(kData / "run", ".acm");
  ASSERT_GE(files.size(), 15u);
  const sim::Semantics* traditional = sim::registry().find("traditional");
  ASSERT_NE(traditional, nullptr);
  for (const auto& p : files) {
    SourceFile f(p.filename().string(), readFile(p));
    Diagnostics diags;
    std::optional<CompiledModel> model = compile(f, diags);
    ASSERT_TRUE(model) << p.filename() << " must compile:\n" << renderDiagnostics(f, diags.all());
    sim::Simulation sim(*model, *traditional);
    sim::RunStatus status = sim.run();
    if (const Diagnostic* err = sim.error()) diags.add(*err);
    expectSameDiagnostics(p, readExpectations(f.text()), actual(f, diags));
    EXPECT_EQ(status, isFailFile(p) ? sim::RunStatus::Error : sim::RunStatus::Finished)
        << p.filename();
    auto finals = readFinals(f.text());
    if (!isFailFile(p)) {
      EXPECT_FALSE(finals.empty()) << p.filename() << " announces no value";
    }
    for (const auto& e : finals) checkFinal(p, sim, e);
  }
}

TEST(RunGolden, TheRunTimeErrorsOfAppendixBAreExercised) {
  // The message stems of Appendix B's run-time entries that have a golden file.
  std::set<std::string> messages;
  for (const auto& p : filesIn(kData / "run", ".acm"))
    for (const auto& e : readExpectations(readFile(p)))
      if (e.kind == "Runtime") messages.insert(e.message);
  for (const char* stem :
       {"repeated discrete assignment to ", "repeated continuous assignment to ",
        "no case matching ", "index ", "condition is not a boolean", "object #",
        "the discrete phase does not reach a fixed point", "expected ", "too many arguments"}) {
    bool found = false;
    for (const auto& m : messages) found = found || m.rfind(stem, 0) == 0;
    EXPECT_TRUE(found) << "no run golden file for \"" << stem << "...\"";
  }
}
