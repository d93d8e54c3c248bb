// acumen-cli sweep FILE: run one model over many parameter values (core/sim/sweep.h), in
// parallel on every core; rows to CSV / JSON lines, a summary on stdout, progress on stderr.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "core/sim/model.h"
#include "core/sim/sweep.h"

namespace acumen::cli {
namespace {

constexpr const char* kSweepHelp =
    "Usage: acumen-cli sweep FILE [OPTIONS]\n"
    "\n"
    "Runs the model once per combination of parameter values, in parallel, and checks and\n"
    "measures every run.\n"
    "\n"
    "Parameters (what the model sets at creation):\n"
    "  --set NAME=SPEC       vary a create argument or private initial value; NAME is the path of\n"
    "                        fields from Main: q.height, q.pid.k_p, Main.kp (--list shows them).\n"
    "                        SPEC: a value (1.5, [0,0,1], \"on\"), a list a,b,c, a range\n"
    "                        a:step:b, uniform(a,b) or normal(mu,sigma); repeatable\n"
    "  --zip                 the lists side by side instead of their product\n"
    "  --samples N           draws of the distributions;  --seed S  their seed (default 1)\n"
    "  --list                list the names --set accepts, with the model's values\n"
    "  --yes                 run a sweep of more than 10^6 runs\n"
    "\n"
    "Checks and measures (Acumen expressions over the fields, read from Main: q.quad.P(2)):\n"
    "  --measure NAME=EXPR   EXPR on the final state, or over the output rows with max(E),\n"
    "                        min(E), final(E), at(t, E); repeatable\n"
    "  --require EXPR        a run passes only when EXPR is true (also "
    "simulator.expects/observes)\n"
    "\n"
    "Output:\n"
    "  --out FILE            one row per run: CSV, or JSON lines when FILE ends in .jsonl or\n"
    "                        .json; repeatable. A summary goes to standard output\n"
    "  --quiet               no summary\n"
    "\n"
    "Running:\n"
    "  --threads N           worker threads (default: every core)\n"
    "  --semantics ID  --end-time T  --time-step H  --no-kernels  --no-native   as for 'run'\n"
    "\n"
    "Exit status: 0 every run passed, 1 error in the model, 2 usage error, 130 interrupted\n"
    "(the rows of finished runs are kept), 64+N when N runs failed (N capped at 60).\n";

std::atomic<bool> gStop{false};
extern "C" void onSweepSigint(int) {
  gStop.store(true);
}

bool parseNumber(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

struct Output {
  std::string path;
  bool json = false;
  std::ofstream file;
};

int runSweep(const std::vector<std::string>& args) {
  std::string file, semanticsId = "traditional";
  std::vector<std::string> sets, measures, requireTexts, outs;
  sim::PlanOptions plan;
  sim::SweepRunOptions run;
  bool list = false, quiet = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    std::string v;
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) return false;
      out = args[++i];
      return true;
    };
    double d = 0;
    if (a == "--help" || a == "-h") {
      std::cout << kSweepHelp;
      return 0;
    } else if (a == "--set" || a == "--measure" || a == "--require" || a == "--out") {
      if (!value(v)) return usageError("sweep: " + a + " needs an argument");
      (a == "--set"       ? sets
       : a == "--measure" ? measures
       : a == "--require" ? requireTexts
                          : outs)
          .push_back(v);
    } else if (a == "--zip") {
      plan.zip = true;
    } else if (a == "--yes") {
      plan.allowLarge = true;
    } else if (a == "--list") {
      list = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--samples" || a == "--seed" || a == "--threads") {
      if (!value(v) || !parseNumber(v, d) || d < (a == "--seed" ? 0 : 1) || d != std::floor(d))
        return usageError("sweep: " + a + " needs a " +
                          (a == "--seed" ? "non-negative" : "positive") + " integer");
      if (a == "--samples")
        plan.samples = static_cast<size_t>(d);
      else if (a == "--seed")
        plan.seed = static_cast<uint64_t>(d);
      else
        run.threads = static_cast<unsigned>(d);
    } else if (a == "--semantics" || a == "-i") {
      if (!value(semanticsId)) return usageError("sweep: " + a + " needs a semantics id");
    } else if (a == "--end-time" || a == "--time-step") {
      if (!value(v) || !parseNumber(v, d)) return usageError("sweep: " + a + " needs a number");
      if (a == "--end-time")
        run.simulation.endTime = d;
      else if (!(d > 0))
        return usageError("sweep: --time-step must be positive");
      else
        run.simulation.timeStep = d;
    } else if (a == "--no-kernels") {
      run.kernels = false;
    } else if (a == "--no-native") {
      run.native = false;
    } else if (a.size() > 1 && a[0] == '-') {
      return usageError("sweep: unknown option '" + a + "'");
    } else if (file.empty()) {
      file = a;
    } else {
      return usageError("sweep: more than one model file");
    }
  }
  if (file.empty()) return usageError("sweep: no model file");
  run.semantics = sim::registry().find(semanticsId);
  if (!run.semantics)
    return usageError("sweep: unknown semantics '" + semanticsId +
                      "' (see 'acumen-cli semantics')");

  SourceFile source;
  std::string err;
  if (!SourceFile::load(file, source, &err)) {
    std::cerr << "acumen-cli: error: " << err << "\n";
    return 2;
  }
  Diagnostics diags;
  std::optional<CompiledModel> model = compile(source, diags);
  if (!diags.all().empty()) std::cerr << renderDiagnostics(source, diags.all());
  if (!model) return 1;

  std::vector<sim::SweepParam> known;
  if (!sim::sweepParameters(*model, known, err)) {
    std::cerr << "acumen-cli: error: " << file << ": " << err << "\n";
    return 1;
  }
  if (list) {
    for (const sim::SweepParam& p : known) {
      LineCol lc = source.lineCol(p.range.begin);
      std::cout << p.name << " = " << formatValue(p.defaultValue) << "  ("
                << (p.isParameter ? "create argument" : "initial value") << ", line " << lc.line
                << ")\n";
    }
    return 0;
  }
  std::vector<sim::ParamSpec> specs;
  for (const std::string& s : sets) {
    sim::ParamSpec p;
    if (!sim::parseParamSpec(s, p, err)) return usageError("sweep: " + err);
    specs.push_back(std::move(p));
  }
  sim::SweepPlan thePlan;
  if (!sim::makePlan(known, specs, plan, thePlan, err)) return usageError("sweep: " + err);
  std::vector<sim::Measure> ms, reqs;
  for (const std::string& s : measures) {
    sim::Measure m;
    if (!sim::parseMeasure(s, false, *model, m, err)) return usageError("sweep: " + err);
    for (const sim::Measure& o : ms)
      if (o.name == m.name) return usageError("sweep: two measures are named " + m.name);
    ms.push_back(std::move(m));
  }
  for (const std::string& s : requireTexts) {
    sim::Measure m;
    if (!sim::parseMeasure(s, true, *model, m, err)) return usageError("sweep: " + err);
    reqs.push_back(std::move(m));
  }
  sim::Sweep sweep(*model, std::move(thePlan), std::move(ms), std::move(reqs));

  std::vector<std::unique_ptr<Output>> outputs;
  for (const std::string& path : outs) {
    auto o = std::make_unique<Output>();
    o->path = path;
    o->json = endsWith(path, ".jsonl") || endsWith(path, ".json");
    o->file.open(path, std::ios::binary | std::ios::trunc);
    if (!o->file) {
      std::cerr << "acumen-cli: error: cannot write " << path << "\n";
      return 2;
    }
    if (!o->json) o->file << sim::csvHeader(sweep) << std::flush;
    outputs.push_back(std::move(o));
  }

  const bool progress = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  size_t failed = 0;
  run.onResult = [&](const sim::RunResult& r) {
    for (auto& o : outputs)  // one whole row at a time, flushed: an interruption keeps it
      o->file << (o->json ? sim::jsonRow(sweep, r) : sim::csvRow(sweep, r)) << std::flush;
    if (r.status != sim::RunResult::Status::Pass) ++failed;
  };
  if (progress)
    run.onProgress = [&](size_t done, size_t total) {
      double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      double eta = done ? el / static_cast<double>(done) * static_cast<double>(total - done) : 0;
      std::fprintf(stderr, "\r[%zu/%zu] %3.0f%%  %.0f s elapsed, ETA %.0f s, %zu failed   ", done,
                   total, 100.0 * static_cast<double>(done) / static_cast<double>(total), el, eta,
                   failed);
      if (done == total) std::fputc('\n', stderr);
    };
  gStop.store(false);
  run.cancel = &gStop;
  auto previous = std::signal(SIGINT, onSweepSigint);
  std::vector<sim::RunResult> results = sweep.run(run);
  std::signal(SIGINT, previous);
  if (!quiet) std::cout << sim::summaryText(sweep, results);
  if (gStop.load()) {
    size_t finished = 0;
    for (const auto& r : results) finished += r.status != sim::RunResult::Status::Cancelled;
    std::cerr << "acumen-cli: interrupted after " << finished << " of " << results.size()
              << " runs; their rows are kept\n";
    return 130;
  }
  size_t bad = 0;
  for (const auto& r : results) bad += r.status != sim::RunResult::Status::Pass;
  if (bad) {
    std::cerr << "acumen-cli: " << bad << " of " << results.size() << " runs failed\n";
    return 64 + static_cast<int>(std::min<size_t>(bad, 60));
  }
  return 0;
}

const RegisterCommand reg{
    {"sweep", "sweep FILE --set NAME=SPEC ... [--measure N=E] [--out F]  run a parameter sweep",
     runSweep}};

}  // namespace
}  // namespace acumen::cli
