// acumen-cli sweep FILE: run one model over many parameter values (core/sim/sweep.h), in
// parallel on every core; rows to CSV / JSON lines, a summary on stdout, progress on stderr.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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
    "  --plot F.png|F.pdf    the summary chart the IDE's Sweep dialog draws: the first measure\n"
    "                        (or --plot-measure NAME, or 'pass') against the parameter varied,\n"
    "                        or pass/fail over two; --plot-size WxH (default 1000x700)\n"
    "\n"
    "Running:\n"
    "  --threads N           worker threads (default: every core)\n"
    "\n"
    "Clusters (the rows and summary are the same as a local sweep's):\n"
    "  --slurm [--partition P] [--chunks K] [--plan DIR]\n"
    "                        write the plan to DIR (default sweep-plan), submit one Slurm job\n"
    "                        array of K tasks (default 16) with sbatch\n"
    "  --plan DIR            without --slurm: only write the plan\n"
    "  --plan DIR --chunk I  run chunk I of a plan (what each array task does)\n"
    "  --collect DIR         merge the chunks' rows: --out, the summary, the exit status\n"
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

// The command line, parsed. `planArgs` are the arguments that define the sweep (the model,
// parameters, measures, engine options): a plan directory stores them, and each chunk and the
// collection rebuild the same sweep from them.
struct Args {
  std::string file, semanticsId = "traditional";
  std::vector<std::string> sets, measures, requireTexts, outs;
  std::vector<std::string> planArgs;
  sim::PlanOptions plan;
  sim::SweepRunOptions run;
  bool list = false, quiet = false, slurm = false;
  std::string planDir, collectDir, partition;
  std::string plotPath, plotMeasure, plotSize;  // --plot F.png|F.pdf, --plot-measure, --plot-size
  long chunk = -1;
  size_t chunks = 0;
};

// 0 when parsed; otherwise the exit status (help printed, or a usage error).
int parseArgs(const std::vector<std::string>& args, Args& out, bool& done) {
  done = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    std::string v;
    auto value = [&](std::string& o) {
      if (i + 1 >= args.size()) return false;
      o = args[++i];
      return true;
    };
    auto keep = [&](size_t n) {  // a plan argument, with its n values
      for (size_t k = i - n; k <= i; ++k) out.planArgs.push_back(args[k]);
    };
    double d = 0;
    if (a == "--help" || a == "-h") {
      std::cout << kSweepHelp;
      done = true;
      return 0;
    } else if (a == "--set" || a == "--measure" || a == "--require" || a == "--out") {
      if (!value(v)) return usageError("sweep: " + a + " needs an argument");
      (a == "--set"       ? out.sets
       : a == "--measure" ? out.measures
       : a == "--require" ? out.requireTexts
                          : out.outs)
          .push_back(v);
      if (a != "--out") keep(1);
    } else if (a == "--zip" || a == "--yes" || a == "--no-kernels" || a == "--no-native") {
      if (a == "--zip") out.plan.zip = true;
      if (a == "--yes") out.plan.allowLarge = true;
      using E = EngineOptions::Engine;
      if (a == "--no-kernels") out.run.simulation.engine.engine = E::Reference;
      if (a == "--no-native" && out.run.simulation.engine.engine == E::Native)
        out.run.simulation.engine.engine = E::Kernels;
      keep(0);
    } else if (a == "--list") {
      out.list = true;
    } else if (a == "--quiet") {
      out.quiet = true;
    } else if (a == "--slurm") {
      out.slurm = true;
    } else if (a == "--plot" || a == "--plot-measure" || a == "--plot-size") {
      if (!value(v) || v.empty()) return usageError("sweep: " + a + " needs an argument");
      if (a == "--plot" && !endsWith(v, ".png") && !endsWith(v, ".pdf"))
        return usageError("sweep: --plot writes a .png or .pdf file, not " + v);
      int w = 0, h = 0;
      char tail = 0;
      if (a == "--plot-size" && (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 100 ||
                                 h < 100 || w > 10000 || h > 10000))
        return usageError("sweep: --plot-size needs WxH from 100x100 to 10000x10000, not " + v);
      (a == "--plot" ? out.plotPath : a == "--plot-measure" ? out.plotMeasure : out.plotSize) = v;
    } else if (a == "--plan" || a == "--collect" || a == "--partition") {
      if (!value(v)) return usageError("sweep: " + a + " needs an argument");
      (a == "--plan" ? out.planDir : a == "--collect" ? out.collectDir : out.partition) = v;
    } else if (a == "--samples" || a == "--seed" || a == "--threads" || a == "--chunk" ||
               a == "--chunks") {
      bool zeroOk = a == "--seed" || a == "--chunk";
      if (!value(v) || !parseNumber(v, d) || d < (zeroOk ? 0 : 1) || d != std::floor(d))
        return usageError("sweep: " + a + " needs a " + (zeroOk ? "non-negative" : "positive") +
                          " integer");
      if (a == "--samples") out.plan.samples = static_cast<size_t>(d);
      if (a == "--seed") out.plan.seed = static_cast<uint64_t>(d);
      if (a == "--threads") out.run.threads = static_cast<unsigned>(d);
      if (a == "--chunk") out.chunk = static_cast<long>(d);
      if (a == "--chunks") out.chunks = static_cast<size_t>(d);
      if (a == "--samples" || a == "--seed") keep(1);
    } else if (a == "--semantics" || a == "-i") {
      if (!value(out.semanticsId)) return usageError("sweep: " + a + " needs a semantics id");
      keep(1);
    } else if (a == "--end-time" || a == "--time-step") {
      if (!value(v) || !parseNumber(v, d)) return usageError("sweep: " + a + " needs a number");
      if (a == "--end-time")
        out.run.simulation.endTime = d;
      else if (!(d > 0))
        return usageError("sweep: --time-step must be positive");
      else
        out.run.simulation.timeStep = d;
      keep(1);
    } else if (a.size() > 1 && a[0] == '-') {
      return usageError("sweep: unknown option '" + a + "'");
    } else if (out.file.empty()) {
      out.file = a;
    } else {
      return usageError("sweep: more than one model file");
    }
  }
  return 0;
}

// The model compiled and the sweep built from Args.
struct Loaded {
  SourceFile source;
  std::optional<CompiledModel> model;
  std::vector<sim::SweepParam> known;
  std::unique_ptr<sim::Sweep> sweep;
};

int load(Args& a, Loaded& l, bool paramsOnly = false) {
  if (a.file.empty()) return usageError("sweep: no model file");
  a.run.semantics = sim::registry().find(a.semanticsId);
  if (!a.run.semantics)
    return usageError("sweep: unknown semantics '" + a.semanticsId +
                      "' (see 'acumen-cli semantics')");
  std::string err;
  if (!SourceFile::load(a.file, l.source, &err)) {
    std::cerr << "acumen-cli: error: " << err << "\n";
    return 2;
  }
  Diagnostics diags;
  l.model = compile(l.source, diags);
  if (!diags.all().empty()) std::cerr << renderDiagnostics(l.source, diags.all());
  if (!l.model) return 1;
  if (!sim::sweepParameters(*l.model, l.known, err)) {
    std::cerr << "acumen-cli: error: " << a.file << ": " << err << "\n";
    return 1;
  }
  if (paramsOnly) return 0;
  std::vector<sim::ParamSpec> specs;
  for (const std::string& s : a.sets) {
    sim::ParamSpec p;
    if (!sim::parseParamSpec(s, p, err)) return usageError("sweep: " + err);
    specs.push_back(std::move(p));
  }
  sim::SweepPlan plan;
  if (!sim::makePlan(l.known, specs, a.plan, plan, err)) return usageError("sweep: " + err);
  std::vector<sim::Measure> ms, reqs;
  for (const std::string& s : a.measures) {
    sim::Measure m;
    if (!sim::parseMeasure(s, false, *l.model, m, err)) return usageError("sweep: " + err);
    for (const sim::Measure& o : ms)
      if (o.name == m.name) return usageError("sweep: two measures are named " + m.name);
    ms.push_back(std::move(m));
  }
  for (const std::string& s : a.requireTexts) {
    sim::Measure m;
    if (!sim::parseMeasure(s, true, *l.model, m, err)) return usageError("sweep: " + err);
    reqs.push_back(std::move(m));
  }
  if (!a.plotMeasure.empty() && a.plotMeasure != "pass" &&
      std::none_of(ms.begin(), ms.end(),
                   [&](const sim::Measure& m) { return m.name == a.plotMeasure; }))
    return usageError("sweep: --plot-measure " + a.plotMeasure + ": no --measure has that name");
  l.sweep = std::make_unique<sim::Sweep>(*l.model, std::move(plan), std::move(ms), std::move(reqs));
  return 0;
}

int openOutputs(const std::vector<std::string>& paths, const sim::Sweep& sweep,
                std::vector<std::unique_ptr<Output>>& outputs) {
  for (const std::string& path : paths) {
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
  return 0;
}

void writeRow(std::vector<std::unique_ptr<Output>>& outputs, const sim::Sweep& sweep,
              const sim::RunResult& r) {
  for (auto& o : outputs)  // one whole row at a time, flushed: an interruption keeps it
    o->file << (o->json ? sim::jsonRow(sweep, r) : sim::csvRow(sweep, r)) << std::flush;
}

// --plot: the rows go to a temporary JSON lines file that the helper acumen-cli-plot (Qt
// Charts, the IDE's chart code: app/plot/sweep_charts.h) draws, so acumen-cli itself never
// loads Qt. 0, or 1 with the reason on stderr.
int drawPlot(const Args& a, const sim::Sweep& sweep, const std::vector<sim::RunResult>& results) {
  std::string looked;
  std::string helper = findHelper("acumen-cli-plot", &looked);
  if (helper.empty()) {
    std::cerr << "acumen-cli: error: --plot: the plotter acumen-cli-plot is not installed (looked "
                 "at "
              << looked << ")\n";
    return 1;
  }
  char rows[] = "/tmp/acumen-sweep-plot-XXXXXX.jsonl";
  int fd = mkstemps(rows, 6);
  if (fd < 0) {
    std::cerr << "acumen-cli: error: --plot: cannot write a temporary file: "
              << std::strerror(errno) << "\n";
    return 1;
  }
  {
    std::string text;
    for (const sim::RunResult& r : results)
      if (r.status != sim::RunResult::Status::Cancelled) text += sim::jsonRow(sweep, r);
    bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    ::close(fd);
    if (!ok) {
      std::cerr << "acumen-cli: error: --plot: cannot write " << rows << "\n";
      ::unlink(rows);
      return 1;
    }
  }
  std::vector<std::string> args{helper, "--rows", rows, "--out", a.plotPath};
  if (!a.plotMeasure.empty()) args.insert(args.end(), {"--measure", a.plotMeasure});
  if (!a.plotSize.empty()) args.insert(args.end(), {"--size", a.plotSize});
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::cout.flush();
  pid_t pid = 0;
  int status = 0;
  int err = posix_spawn(&pid, helper.c_str(), nullptr, nullptr, argv.data(), environ);
  if (err == 0) waitpid(pid, &status, 0);
  ::unlink(rows);
  if (err != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "acumen-cli: error: --plot: " << a.plotPath << " was not drawn"
              << (err ? std::string(": ") + std::strerror(err) : std::string()) << "\n";
    return 1;
  }
  return 0;
}

// The exit status of a finished sweep (and the summary, the message on stderr).
int finish(const Args& a, const sim::Sweep& sweep, const std::vector<sim::RunResult>& results) {
  if (!a.quiet) std::cout << sim::summaryText(sweep, results);
  const int plotted = a.plotPath.empty() || results.empty() ? 0 : drawPlot(a, sweep, results);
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
  return plotted;
}

// Runs `indices` (all when empty) with rows to `outputs`, progress when stderr is a terminal.
std::vector<sim::RunResult> runRuns(Args& a, const sim::Sweep& sweep,
                                    std::vector<std::unique_ptr<Output>>& outputs,
                                    const std::vector<size_t>& indices) {
  const bool progress = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  size_t failed = 0;
  a.run.onResult = [&](const sim::RunResult& r) {
    writeRow(outputs, sweep, r);
    if (r.status != sim::RunResult::Status::Pass) ++failed;
  };
  if (progress)
    a.run.onProgress = [&](size_t done, size_t total) {
      double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      double eta = done ? el / static_cast<double>(done) * static_cast<double>(total - done) : 0;
      std::fprintf(stderr, "\r[%zu/%zu] %3.0f%%  %.0f s elapsed, ETA %.0f s, %zu failed   ", done,
                   total, 100.0 * static_cast<double>(done) / static_cast<double>(total), el, eta,
                   failed);
      if (done == total) std::fputc('\n', stderr);
    };
  gStop.store(false);
  a.run.cancel = &gStop;
  auto previous = std::signal(SIGINT, onSweepSigint);
  std::vector<sim::RunResult> results = sweep.run(a.run, indices);
  std::signal(SIGINT, previous);
  return results;
}

// --- plan directories (Slurm and other schedulers) ------------------------------------------

namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Reads DIR/plan.json into `a` (the stored plan arguments) and checks the model is the version
// the plan was made for. 0 or an exit status.
int readPlan(const std::string& dir, Args& a, nlohmann::json& plan) {
  plan = nlohmann::json::parse(readText(fs::path(dir) / "plan.json"), nullptr, false);
  if (plan.is_discarded() || !plan.contains("args") || !plan.contains("fingerprint")) {
    std::cerr << "acumen-cli: error: " << dir << " holds no sweep plan (plan.json)\n";
    return 2;
  }
  std::vector<std::string> args = plan["args"].get<std::vector<std::string>>();
  Args stored;
  bool done = false;
  if (int rc = parseArgs(args, stored, done)) return rc;
  stored.quiet = a.quiet;
  stored.outs = a.outs;
  stored.run.threads = a.run.threads;
  a = std::move(stored);
  std::string text = readText(a.file);
  std::string now = sim::modelFingerprint(text);
  if (text.empty() || now != plan["fingerprint"].get<std::string>()) {
    std::cerr << "acumen-cli: error: " << dir << " was planned for another version of " << a.file
              << " (fingerprint " << plan["fingerprint"].get<std::string>() << ", the file now "
              << (text.empty() ? std::string("cannot be read") : "has " + now)
              << "); plan the sweep again\n";
    return 1;
  }
  return 0;
}

int writePlan(const Args& a, const Loaded& l, const std::string& dir, size_t chunks) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (fs::exists(fs::path(dir) / "plan.json")) {
    std::cerr << "acumen-cli: error: " << dir << " already holds a plan\n";
    return 2;
  }
  std::vector<std::string> args = {fs::absolute(a.file).string()};
  args.insert(args.end(), a.planArgs.begin(), a.planArgs.end());
  nlohmann::ordered_json plan;
  plan["model"] = args[0];
  plan["fingerprint"] = sim::modelFingerprint(l.source.text());
  plan["runs"] = l.sweep->runCount();
  plan["chunks"] = chunks;
  plan["args"] = args;
  std::ofstream out(fs::path(dir) / "plan.json", std::ios::binary);
  out << plan.dump(2) << "\n";
  if (!out) {
    std::cerr << "acumen-cli: error: cannot write " << dir << "/plan.json\n";
    return 2;
  }
  return 0;
}

int runChunk(Args& a) {
  nlohmann::json plan;
  size_t chunk = static_cast<size_t>(a.chunk);
  std::string dir = a.planDir;
  if (int rc = readPlan(dir, a, plan)) return rc;
  Loaded l;
  if (int rc = load(a, l)) return rc;
  size_t chunks = plan.value("chunks", size_t{1});
  if (l.sweep->runCount() != plan.value("runs", size_t{0}) || chunk >= chunks) {
    std::cerr << "acumen-cli: error: " << dir << ": chunk " << chunk << " is not in the plan ("
              << chunks << " chunks of " << l.sweep->runCount() << " runs)\n";
    return 2;
  }
  std::vector<std::unique_ptr<Output>> outputs;
  const fs::path base = fs::path(dir) / ("chunk-" + std::to_string(chunk));
  const std::string part = base.string() + ".part.jsonl", whole = base.string() + ".jsonl";
  std::vector<std::string> paths = a.outs;
  paths.push_back(part);
  if (int rc = openOutputs(paths, *l.sweep, outputs)) return rc;
  std::vector<size_t> idx = sim::chunkIndices(l.sweep->runCount(), chunks, chunk);
  std::vector<sim::RunResult> results;
  if (!idx.empty()) results = runRuns(a, *l.sweep, outputs, idx);
  outputs.clear();
  if (!gStop.load()) fs::rename(part, whole);  // complete chunks only
  a.quiet = true;
  int rc = finish(a, *l.sweep, results);
  return rc == 130 ? 130 : 0;  // failed runs are rows, not a failed chunk
}

int collect(Args& a) {
  nlohmann::json plan;
  std::string dir = a.collectDir;
  if (int rc = readPlan(dir, a, plan)) return rc;
  Loaded l;
  if (int rc = load(a, l)) return rc;
  size_t chunks = plan.value("chunks", size_t{1});
  std::vector<sim::RunResult> results(l.sweep->runCount());
  std::vector<char> have(results.size(), 0);
  std::vector<size_t> missing;
  for (size_t c = 0; c < chunks; ++c) {
    std::ifstream in(fs::path(dir) / ("chunk-" + std::to_string(c) + ".jsonl"));
    if (!in) {
      missing.push_back(c);
      continue;
    }
    std::string err;
    for (std::string line; std::getline(in, line);) {
      sim::RunResult r;
      if (!sim::parseJsonRow(line, *l.sweep, r, err)) {
        std::cerr << "acumen-cli: error: " << dir << "/chunk-" << c << ".jsonl: " << err << "\n";
        return 1;
      }
      have[r.index] = 1;
      results[r.index] = std::move(r);
    }
  }
  if (!missing.empty()) {
    std::cerr << "acumen-cli: error: " << dir << ": " << missing.size() << " of " << chunks
              << " chunks have not finished (chunk " << missing[0]
              << (missing.size() > 1 ? ", ..." : "") << ")\n";
    return 1;
  }
  for (size_t i = 0; i < results.size(); ++i)
    if (!have[i]) {
      std::cerr << "acumen-cli: error: " << dir << ": no row for run " << i << "\n";
      return 1;
    }
  std::vector<std::unique_ptr<Output>> outputs;
  if (int rc = openOutputs(a.outs, *l.sweep, outputs)) return rc;
  for (const sim::RunResult& r : results) writeRow(outputs, *l.sweep, r);
  gStop.store(false);
  return finish(a, *l.sweep, results);
}

// Finds `tool` in PATH.
std::string which(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "";
  for (size_t b = 0; b <= p.size();) {
    size_t e = p.find(':', b);
    if (e == std::string::npos) e = p.size();
    fs::path cand = fs::path(p.substr(b, e - b)) / tool;
    if (e > b && access(cand.c_str(), X_OK) == 0) return cand.string();
    b = e + 1;
  }
  return "";
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a command, its standard output returned; the exit status in `status`.
std::string capture(const std::string& cmd, int& status) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) {
    status = -1;
    return out;
  }
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.append(buf, n);
  int rc = pclose(f);
  status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

int submitSlurm(const Args& a, const Loaded& l) {
  std::string sbatch = which("sbatch"), sinfo = which("sinfo");
  if (sbatch.empty() || sinfo.empty()) {
    std::cerr << "acumen-cli: error: Slurm is not installed (no sbatch/sinfo in PATH); nothing "
                 "submitted\n";
    return 1;
  }
  int status = 0;
  std::string info = capture(shellQuote(sinfo) + " -h -o %P 2>&1", status);
  if (status != 0) {
    std::cerr << "acumen-cli: error: Slurm is not reachable (sinfo: " << info.substr(0, 300)
              << "); nothing submitted\n";
    return 1;
  }
  const size_t runs = l.sweep->runCount();
  const size_t chunks = std::min(a.chunks ? a.chunks : size_t{16}, runs);
  std::string dir = a.planDir.empty() ? "sweep-plan" : a.planDir;
  if (int rc = writePlan(a, l, dir, chunks)) return rc;
  fs::path absDir = fs::absolute(dir);
  char self[4096];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  std::string cli = n > 0 ? std::string(self, static_cast<size_t>(n)) : "acumen-cli";
  std::ofstream job(absDir / "job.sh", std::ios::binary);
  job << "#!/bin/sh\n"
      << "#SBATCH --job-name=acumen-sweep\n"
      << "#SBATCH --array=0-" << chunks - 1 << "\n"
      << "#SBATCH --output=" << (absDir / "slurm-%A_%a.out").string() << "\n"
      << (a.partition.empty() ? "" : "#SBATCH --partition=" + a.partition + "\n") << "exec "
      << shellQuote(cli) << " sweep --plan " << shellQuote(absDir.string())
      << " --chunk \"$SLURM_ARRAY_TASK_ID\""
      << (a.run.threads ? " --threads " + std::to_string(a.run.threads) : "") << "\n";
  job.close();
  std::string out = capture(
      shellQuote(sbatch) + " --parsable " + shellQuote((absDir / "job.sh").string()) + " 2>&1",
      status);
  if (status != 0) {
    std::cerr << "acumen-cli: error: sbatch failed: " << out << "\n";
    return 1;
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  std::cout << "submitted job " << out << ": " << runs << " runs in " << chunks
            << " array tasks; plan in " << absDir.string() << "\n"
            << "collect with: acumen-cli sweep --collect " << shellQuote(absDir.string())
            << " --out runs.csv\n";
  return 0;
}

int runSweep(const std::vector<std::string>& argv) {
  Args a;
  bool done = false;
  if (int rc = parseArgs(argv, a, done); rc || done) return rc;
  if (!a.collectDir.empty()) {
    if (!a.file.empty() || !a.sets.empty())
      return usageError("sweep: --collect DIR takes the sweep from DIR's plan");
    return collect(a);
  }
  if (a.chunk >= 0) {
    if (a.planDir.empty()) return usageError("sweep: --chunk I needs --plan DIR");
    if (!a.file.empty() || !a.sets.empty())
      return usageError("sweep: --plan DIR --chunk I takes the sweep from DIR's plan");
    return runChunk(a);
  }
  Loaded l;
  if (int rc = load(a, l, a.list)) return rc;
  if (a.list) {
    for (const sim::SweepParam& p : l.known) {
      LineCol lc = l.source.lineCol(p.range.begin);
      std::cout << p.name << " = " << formatValue(p.defaultValue) << "  ("
                << (p.isParameter ? "create argument" : "initial value") << ", line " << lc.line
                << ")\n";
    }
    return 0;
  }
  if (a.slurm) return submitSlurm(a, l);
  if (!a.planDir.empty()) {  // only the plan, for running the chunks elsewhere
    size_t chunks =
        std::min(a.chunks ? a.chunks : size_t{16}, std::max<size_t>(l.sweep->runCount(), 1));
    if (int rc = writePlan(a, l, a.planDir, chunks)) return rc;
    std::cout << "plan of " << l.sweep->runCount() << " runs in " << chunks << " chunks written to "
              << a.planDir << "; run each with: acumen-cli sweep --plan " << a.planDir
              << " --chunk I (I = 0.." << chunks - 1 << "), then --collect " << a.planDir << "\n";
    return 0;
  }
  std::vector<std::unique_ptr<Output>> outputs;
  if (int rc = openOutputs(a.outs, *l.sweep, outputs)) return rc;
  std::vector<sim::RunResult> results = runRuns(a, *l.sweep, outputs, {});
  return finish(a, *l.sweep, results);
}

const RegisterCommand reg{
    {"sweep", "sweep FILE --set NAME=SPEC ... [--measure N=E] [--out F]  run a parameter sweep",
     runSweep}};

}  // namespace
}  // namespace acumen::cli
