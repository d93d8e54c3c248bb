// Every model in examples/ runs to its end time; physics checks on the paper's models.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

std::string readExample(const std::string& name) {
  std::ifstream in(std::string(ACUMEN_SOURCE_DIR) + "/examples/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int column(const sim::Trace& t, const std::string& header) {
  for (size_t c = 0; c < t.columnCount(); ++c)
    if (t.column(c).header == header) return static_cast<int>(c);
  ADD_FAILURE() << "no column " << header;
  return -1;
}

double at(const sim::Trace& t, size_t row, int col, int element = -1) {
  const Value* v = t.value(row, static_cast<size_t>(col));
  if (!v) return NAN;
  if (element >= 0) return v->elems()[static_cast<size_t>(element)].asDouble();
  return v->asDouble();
}

}  // namespace

// Under traditional, and under the file's own default semantics (a 2015 file: reference-2015,
// whose run ends at a fixed point with time >= endTime, 3.3).
TEST(Examples, EveryExampleRunsToItsEndTime) {
  namespace fs = std::filesystem;
  size_t n = 0, own = 0;
  for (const auto& e : fs::directory_iterator(std::string(ACUMEN_SOURCE_DIR) + "/examples")) {
    if (e.path().extension() != ".acm") continue;
    ++n;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    auto r = run(ss.str());
    ASSERT_TRUE(r->sim) << e.path();
    EXPECT_EQ(r->status, sim::RunStatus::Finished) << e.path() << ": " << r->errorText();
    EXPECT_GT(r->time(), r->sim->state().endTime()) << e.path();
    std::string id = chooseSemantics(*r->model, nullptr).info().id;
    if (id == "traditional") continue;
    ++own;
    auto d = run(ss.str(), id);
    ASSERT_TRUE(d->sim) << e.path();
    EXPECT_EQ(d->status, sim::RunStatus::Finished)
        << e.path() << " " << id << ": " << d->errorText();
    EXPECT_GE(d->time(), d->sim->state().endTime()) << e.path() << " " << id;
  }
  EXPECT_GE(n, 10u);
  EXPECT_GE(own, 3u);  // the 2015 examples run under reference-2015
}

TEST(Examples, BouncingBallLosesEnergyAtEveryImpact) {
  auto r = run(readExample("bouncing_ball.acm"));
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  const sim::Trace& t = r->trace;
  int p = column(t, "(#0.1.0 : mass_1d).p"), v = column(t, "(#0.1.0 : mass_1d).p'");
  const double m = 10, g = 9.81;
  auto energy = [&](size_t row) {
    double pv = at(t, row, v);
    return 0.5 * m * pv * pv + m * g * at(t, row, p);
  };
  int impacts = 0;
  for (size_t row = 1; row < t.rowCount(); ++row) {
    if (t.resultType(row) != ResultType::Discrete) continue;
    if (!(at(t, row - 1, v) < 0 && at(t, row, v) > 0)) continue;
    ++impacts;
    EXPECT_LT(energy(row), energy(row - 1)) << "impact at " << t.time(row);
    // 90 % of the speed is kept: 19 % of the kinetic energy goes.
    EXPECT_NEAR(at(t, row, v), -0.9 * at(t, row - 1, v), 1e-12);
  }
  EXPECT_GE(impacts, 4);
  // Between impacts the semi-implicit Euler keeps the energy within a few per mille.
  EXPECT_NEAR(energy(1), m * g * 3, 0.01 * m * g * 3);
  // The bars: kinetic, potential and their sum (computed after the two, in the same step).
  size_t last = t.rowCount() - 1;
  int bk = column(t, "(#0.1.1 : display_bar).v"), bp = column(t, "(#0.1.2 : display_bar).v"),
      bt = column(t, "(#0.1.3 : display_bar).v");
  EXPECT_EQ(at(t, last, bt), at(t, last, bk) + at(t, last, bp));
  EXPECT_GE(at(t, last, bk), 0.0);
}

TEST(Examples, Example3ThreeMassesOnTwoSprings) {
  auto r = run(readExample("example_3.acm"));
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  const sim::Trace& t = r->trace;
  int v1 = column(t, "(#0.1.0 : mass).p'"), v2 = column(t, "(#0.1.1 : mass).p'"),
      v3 = column(t, "(#0.1.2 : mass).p'");
  int p1 = column(t, "(#0.1.0 : mass).p");
  double maxMomentum = 0, minZ = 1e9, maxZ = -1e9;
  int reversals = 0;
  for (size_t row = 1; row < t.rowCount(); ++row) {
    // The spring forces are internal: the total momentum stays zero (up to rounding).
    double mom = 15 * at(t, row, v1, 2) + 5 * at(t, row, v2, 2) + 1 * at(t, row, v3, 2);
    maxMomentum = std::max(maxMomentum, std::fabs(mom));
    double z = at(t, row, p1, 2);
    minZ = std::min(minZ, z);
    maxZ = std::max(maxZ, z);
    if (at(t, row - 1, v1, 2) * at(t, row, v1, 2) < 0) ++reversals;
  }
  EXPECT_LT(maxMomentum, 1e-9);
  EXPECT_GE(reversals, 2);      // the heavy mass oscillates
  EXPECT_LT(maxZ - minZ, 2.0);  // and stays bounded
}

TEST(Examples, PidBringsTheErrorUnderOnePercent) {
  sim::SimulationOptions o;
  o.endTime = 120;
  auto r = run(readExample("force_controller_pid.acm"), "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  const sim::Trace& t = r->trace;
  int g = column(t, "(#0.1.5 : force_controller_pid).g"),
      v = column(t, "(#0.1.5 : force_controller_pid).v");
  // Settling time: the last time the relative error is 1 % or more.
  double settle = 0;
  for (size_t row = 1; row < t.rowCount(); ++row) {
    double goal = at(t, row, g, 2), val = at(t, row, v, 2);
    if (std::fabs(goal - val) >= 0.01 * std::fabs(goal)) settle = t.time(row);
  }
  EXPECT_GT(settle, 1.0);
  EXPECT_LT(settle, 100.0);  // within the run, and it stays under 1 % afterwards
}

TEST(Examples, QuadcopterHoverHoldsItsHeight) {
  sim::SimulationOptions o;
  o.endTime = 30;
  auto r = run(readExample("quadcopter.acm"), "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  const sim::Trace& t = r->trace;
  int P = column(t, "(#0.1.0 : QuadCopter).P"), phi = column(t, "(#0.1.0 : QuadCopter).phi");
  for (size_t row = 0; row < t.rowCount(); ++row) {
    EXPECT_EQ(at(t, row, phi), 0.0);
    if (t.time(row) > 20) {
      EXPECT_NEAR(at(t, row, P, 2), 1.5, 0.015) << t.time(row);
    }
  }
}

// Every example under every semantics (1 s of each), with the kernel report (the one
// `acumen-cli run --stats` prints): the table of lanes and of objects the interpreter ran is
// printed for the record; the classes listed below run with no fallback in the steady state
// (at most 1 % of their lanes: the first evaluation, while an initial `x'' := 0` is still an
// integer), and the semantics that keep kernels off report nothing. The rest fall back today
// (`_3D` bodies, `lagrange` expansions, integers written by equations, `create`, ...).
TEST(Examples, KernelFallbacksUnderEverySemantics) {
  namespace fs = std::filesystem;
  struct Expect {
    const char *file, *cls;
  };
  const Expect steady[] = {{"double_pendulum.acm", "double_pendulum"},
                           {"display_bar.acm", "Main"},
                           {"mass_1d.acm", "Main"},
                           {"example_1bb.acm", "mass_1d"},
                           {"example_3.acm", "mass"},
                           {"force_controller_pid.acm", "mass"}};
  const std::regex line(R"((\S+) (discrete|continuous|derivatives): (\d+) lanes, (\d+) run by)");
  const std::regex off(R"((\S+) (discrete|continuous|derivatives): not compiled, (\d+) run by)");
  // Objects run while kernels were off for a whole traversal (guard sampling, the semantics
  // that use the tree walk only).
  const std::regex kernelsOffLine(R"(kernels off(?:, |: )(\d+))");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(std::string(ACUMEN_SOURCE_DIR) + "/examples"))
    if (e.path().extension() == ".acm") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  size_t checked = 0;
  for (const fs::path& path : files) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string file = path.filename().string();
    for (const auto& sem : sim::registry().all()) {
      const std::string id = sem->info().id;
      sim::SimulationOptions o;
      o.endTime = 1.0;
      auto r = run(ss.str(), id, o);
      if (!r->sim) continue;
      const std::string report = r->sim->state().machine.kernelReport();
      uint64_t lanes = 0, fallback = 0, offLanes = 0;
      std::string offClasses;
      std::istringstream rs(report);
      for (std::string l; std::getline(rs, l);) {
        std::smatch m;
        if (std::regex_search(l, m, kernelsOffLine)) offLanes += std::stoull(m[1]);
        if (std::regex_search(l, m, line)) {
          const uint64_t run = std::stoull(m[3]), failed = std::stoull(m[4]);
          lanes += run;
          fallback += failed;
          for (const Expect& e : steady) {
            if (file != e.file || m[1] != e.cls || m[2] == "discrete") continue;
            EXPECT_GT(run, 0u) << file << " " << id << "\n" << report;
            // (the first steps: integer start values, and one recompilation with the kinds seen)
            EXPECT_LE(failed * 50, run) << file << " " << id << "\n" << report;
            ++checked;
          }
        } else if (std::regex_search(l, m, off)) {
          fallback += std::stoull(m[3]);
          offClasses += " " + m[1].str() + "/" + m[2].str();
        }
      }
      const bool kernelsOff = id == "forward-euler" || id == "sequential-2012" ||
                              id == "reference-2014" || id == "reference-2015";
      if (kernelsOff) {  // every object by the tree walk, reported as such
        EXPECT_EQ(lanes + fallback, 0u) << file << " " << id << "\n" << report;
        EXPECT_GT(offLanes, 0u) << file << " " << id << "\n" << report;
      }
      std::printf(
          "%-34s %-16s %s lanes %8llu, run by the interpreter %8llu, kernels off %8llu%s%s\n",
          file.c_str(), id.c_str(), r->status == sim::RunStatus::Finished ? "ok   " : "error",
          static_cast<unsigned long long>(lanes), static_cast<unsigned long long>(fallback),
          static_cast<unsigned long long>(offLanes),
          offClasses.empty() ? "" : "; not compiled:", offClasses.c_str());
    }
  }
  EXPECT_EQ(checked, 6u * 4u);  // every listed class under the four kernel semantics
}
