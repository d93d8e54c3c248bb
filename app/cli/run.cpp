// acumen-cli run FILE: compile and simulate a model with a semantics of the registry, streaming
// the output rows (spec 8.11) to a CSV or JSON-lines trace and/or printing the final store as
// JSON. Errors in the model exit 1 as file:line:col: error: ... (at time t, object ..., field
// ...); the rows produced so far stay in the trace file. SIGINT and SIGTERM stop the run
// cleanly: the trace keeps every complete row.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "app/cli/compare.h"
#include "app/engine_environment.h"
#include "core/scene/frames.h"
#include "core/sim/hypotheses.h"
#include "core/sim/limits.h"
#include "core/sim/pipeline.h"
#include "core/sim/semantics_reference.h"
#include "core/sim/simulation.h"
#include "core/sim/snapshots.h"
#include "core/sim/trace.h"

namespace acumen::cli {
namespace {

constexpr const char* kRunHelp =
    "Usage: acumen-cli run FILE [OPTIONS]\n"
    "\n"
    "Simulates an Acumen model (spec 8) and reports its output rows (spec 8.11).\n"
    "\n"
    "Options:\n"
    "  --semantics ID        the semantics (see 'acumen-cli semantics'); default: the file's\n"
    "                        #semantics line, else traditional (2013 files) or reference-2015\n"
    "  --compare ID,ID...    run the model under each of two or more semantics, one after the\n"
    "                        other; with --trace, one file with a column group per semantics\n"
    "                        (CSV: 'ID:time' and 'ID:(#0.1 : Ball).x' ...; the rows aligned at\n"
    "                        the union of the output times: a row takes each run's next row\n"
    "                        within 1e-9 relative of its time, the other runs' cells stay\n"
    "                        empty; JSON: each run's rows in turn with \"semantics\": ID).\n"
    "                        A run that fails ends its columns at the error (the message names\n"
    "                        the semantics and the time), the others go on; exit 1 if any\n"
    "                        failed. Not with --semantics, --final-json or --snapshots\n"
    "  --end-time T          override simulator.endTime (the model's assignments to it are "
    "ignored)\n"
    "  --time-step H         override simulator.timeStep (likewise)\n"
    "  --set NAME=VALUE      a value the model sets at creation, replaced (repeatable; the names\n"
    "                        of 'acumen-cli sweep FILE --list': one run of a sweep)\n"
    "  --trace FILE          stream the output rows to FILE\n"
    "  --format csv|json     trace format: CSV (default) or JSON lines\n"
    "  --final-json          print the final store as one JSON document on standard output\n"
    "  --snapshots           with --final-json: also the step counter and the first four\n"
    "                        discrete fixed points, as the real Acumen recorded them\n"
    "  --max-discrete-steps N  bound on discrete steps at one instant (default 100000, FIX-13)\n"
    "  --max-objects N       bound on live objects (default 10000000)\n"
    "  --max-object-depth N  bound on the depth of the object tree (default 1000)\n"
    "  --max-vector-length N values in one vector built by the model, nested vectors'\n"
    "                        values included (default 1000000)\n"
    "  --max-time-steps N    bound on continuous steps of the run (default 100000000); a run\n"
    "                        whose timeStep cannot reach endTime within it stops before it\n"
    "                        starts\n" ACUMEN_CLI_FRONT_END_LIMITS_HELP
    "  --engine E            reference (the interpreter alone), kernels (compiled kernels) or\n"
    "                        native (kernels and native code; the default). Same results bit for\n"
    "                        bit; for comparing and timing\n"
    "  --check-3d warn|error|off  check every row's _3D and _3DView as 'render' would draw\n"
    "                        them: warn (the default) reports the first invalid value and\n"
    "                        runs on, error stops the run there (exit 1), off skips it\n"
    "  --stats               print the kernel report on stderr: per class and phase, the\n"
    "                        objects each path ran (batch, threaded, native) and those the\n"
    "                        interpreter ran, with the reason\n"
    "  --no-kernels          the same as --engine reference\n"
    "  --no-native           the same as --engine kernels (no native code; same results)\n"
    "  --help                show this help\n"
    "\n"
    "Exit status: 0 the run reached its end time, 1 error in the model, 2 usage error,\n"
    "130 interrupted (SIGINT), 143 terminated (SIGTERM); on either signal the trace keeps\n"
    "every complete row. A trace that cannot be written (full disk) fails the run (exit 1).\n";

std::atomic<bool> gInterrupted{false};
volatile std::sig_atomic_t gSignal = 0;

// SIGINT and SIGTERM alike: stop at the next check, close the trace after its last complete
// row, exit 128 + the signal's number.
extern "C" void onSignal(int sig) {
  gSignal = sig;
  gInterrupted.store(true);
}

// Forwards rows to the trace writer and stops the run (through the cancel flag) as soon as a
// write fails: a full disk ends the run with an error, not with a truncated trace and exit 0.
template <class Writer>
class CheckedTrace : public sim::RowListener {
 public:
  explicit CheckedTrace(std::unique_ptr<Writer> w) : w_(std::move(w)) {}
  bool ok() const { return w_->ok(); }
  const std::string& errorMessage() const { return w_->errorMessage(); }
  void onRow(const sim::RowView& row) override {
    w_->onRow(row);
    if (!w_->ok()) gInterrupted.store(true);
  }
  void onEnd() override { w_->onEnd(); }

 private:
  std::unique_ptr<Writer> w_;
};

// `_3D` and `_3DView` validated on every output row with the renderer's own rules
// (scene::FrameBuilder::check: a value unchanged since it last passed is not checked again),
// so `run` does not pass a scene that `render` rejects. The first invalid value is kept; in
// error mode it also stops the run.
class SceneCheck : public sim::RowListener {
 public:
  SceneCheck(const CompiledModel& m, std::string objDir, bool stop)
      : builder_(m, std::move(objDir)), stop_(stop) {}
  static bool modelHasScene(const CompiledModel& m) {
    return m.nameId(Name{"_3D", 0}) >= 0 || m.nameId(Name{"_3DView", 0}) >= 0;
  }
  void onRow(const sim::RowView& row) override {
    if (failed_) return;
    if (builder_.check(row, diag_)) return;
    failed_ = true;
    if (stop_) gInterrupted.store(true);
  }
  bool failed() const { return failed_; }
  const Diagnostic& diagnostic() const { return diag_; }

 private:
  scene::FrameBuilder builder_;
  Diagnostic diag_;
  bool stop_;
  bool failed_ = false;
};

struct TraceSink {
  std::unique_ptr<sim::RowListener> listener;
  std::function<bool()> ok;
  std::function<std::string()> error;
};

template <class Writer>
TraceSink makeTrace(const std::string& path) {
  auto t = std::make_unique<CheckedTrace<Writer>>(std::make_unique<Writer>(path));
  auto* raw = t.get();
  return {std::move(t), [raw] { return raw->ok(); }, [raw] { return raw->errorMessage(); }};
}

bool parseNumber(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

// The semantics of --compare ID,ID...: known, distinct, at least two.
bool compareList(const std::string& spec, std::vector<const sim::Semantics*>& out,
                 std::string& error) {
  size_t start = 0;
  for (;;) {
    size_t comma = spec.find(',', start);
    std::string id = spec.substr(start, comma == std::string::npos ? comma : comma - start);
    const sim::Semantics* s = sim::registry().find(id);
    if (!s) {
      error = "unknown semantics '" + id + "' (see 'acumen-cli semantics')";
      return false;
    }
    if (std::find(out.begin(), out.end(), s) != out.end()) {
      error = "semantics '" + id + "' named twice";
      return false;
    }
    out.push_back(s);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() < 2) error = "needs two or more semantics, separated by commas";
  return out.size() >= 2;
}

// --compare: the model under each semantics in turn, each through the one pipeline (load) with
// the same request but its semantics. Each run streams its own trace to a part file beside the
// output; the parts are joined at the end (compare.h) and removed. A run that cannot start or
// fails is reported with its semantics and time, and the next run goes on.
int runCompare(const std::string& file, const std::vector<const sim::Semantics*>& list,
               const RunRequest& base, const std::string& tracePath, const std::string& format) {
  auto source = std::make_shared<SourceFile>();
  if (int rc = loadModelFile(file, *source)) return rc;
  std::vector<ComparePart> parts;
  bool failed = false, warned = false;
  int signalled = 0;
  std::string lastErrors;
  gInterrupted.store(false);
  gSignal = 0;
  auto previousInt = std::signal(SIGINT, onSignal);
  auto previousTerm = std::signal(SIGTERM, onSignal);
  for (const sim::Semantics* semantics : list) {
    const std::string id(semantics->info().id);
    ComparePart part{id, tracePath.empty() ? std::string() : tracePath + "." + id + ".part"};
    RunRequest request = base;
    request.semantics = semantics;
    LoadedModel loaded = load(source, request);
    if (!loaded.requestError.empty()) return usageError("run: --set " + loaded.requestError);
    if (!loaded) {
      // Errors of the front end are the same for every semantics: shown once.
      std::string rendered = loaded.rendered();
      std::cerr << "acumen-cli: " << id << ": the model cannot run under this semantics"
                << (rendered == lastErrors ? " (the same errors)\n" : ":\n" + rendered);
      lastErrors = rendered;
      failed = true;
      parts.push_back(part);
      continue;
    }
    if (!warned && !loaded.diags.all().empty()) std::cerr << loaded.rendered();
    warned = true;
    sim::Simulation& simulation = *loaded.simulation;
    TraceSink trace;
    if (!part.path.empty()) {
      trace = format == "json" ? makeTrace<sim::JsonLinesTraceWriter>(part.path)
                               : makeTrace<sim::CsvTraceWriter>(part.path);
      if (!trace.ok()) {
        std::cerr << "acumen-cli: error: " << trace.error() << "\n";
        return 2;
      }
      simulation.addListener(trace.listener.get());
    }
    simulation.setCancelFlag(&gInterrupted);
    sim::RunStatus status = simulation.run();
    parts.push_back(part);
    if (trace.listener && !trace.ok()) {
      std::cerr << "acumen-cli: error: " << trace.error() << " (the trace is incomplete)\n";
      failed = true;
      break;
    }
    if (status == sim::RunStatus::Cancelled) {
      signalled = gSignal ? static_cast<int>(gSignal) : SIGINT;
      std::cerr << "acumen-cli: " << id << ": "
                << (signalled == SIGTERM ? "terminated" : "interrupted") << " at time "
                << formatDouble(simulation.time()) << " after " << simulation.rowCount()
                << " rows\n";
      break;
    }
    if (status == sim::RunStatus::Error) {
      std::cerr << "acumen-cli: " << id << ": the run stopped at time "
                << formatDouble(simulation.state().errorTime) << " after " << simulation.rowCount()
                << " rows (its columns end there; the other runs go on):\n"
                << renderDiagnostic(*source, *simulation.error());
      failed = true;
      continue;
    }
    std::cerr << "acumen-cli: " << id << ": " << simulation.rowCount() << " rows to time "
              << formatDouble(simulation.time()) << "\n";
  }
  std::signal(SIGINT, previousInt);
  std::signal(SIGTERM, previousTerm);
  if (!tracePath.empty()) {
    std::string error;
    bool ok = format == "json" ? joinJsonTraces(parts, tracePath, error)
                               : joinCsvTraces(parts, tracePath, error);
    for (const ComparePart& p : parts)
      if (!p.path.empty()) std::remove(p.path.c_str());
    if (!ok) {
      std::cerr << "acumen-cli: error: " << error << "\n";
      return 1;
    }
  }
  if (signalled) return 128 + signalled;
  return failed ? 1 : 0;
}

int runRun(const std::vector<std::string>& args) {
  std::string file, semanticsId, compareSpec, tracePath, format = "csv", check3d = "warn";
  bool finalJson = false, snapshots = false;
  std::vector<std::string> initialValues;
  sim::SimulationOptions opts;
  // The environment first (app/engine_environment.h), the flags over it.
  opts.engine = app::engineOptionsFromEnvironment();
  // `print` writes to stderr, so --final-json and traces on stdout stay machine-readable.
  opts.engine.print = [](const std::string& text) {
    std::fputs(text.c_str(), stderr);
    std::fputc('\n', stderr);
  };
  bool stats = app::kernelStatsFromEnvironment();
  FrontEndOptions frontEnd;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) return false;
      out = args[++i];
      return true;
    };
    std::string v;
    if (int rc = frontEndLimitOption(args, i, "run", frontEnd); rc >= 0) {
      if (rc) return rc;
    } else if (a == "--help" || a == "-h") {
      std::cout << kRunHelp;
      return 0;
    } else if (a == "--semantics" || a == "-i") {
      if (!value(semanticsId)) return usageError("run: " + a + " needs a semantics id");
    } else if (a == "--compare") {
      if (!value(compareSpec)) return usageError("run: --compare needs ID,ID...");
    } else if (a == "--set") {
      if (!value(v)) return usageError("run: --set needs NAME=VALUE");
      initialValues.push_back(v);
    } else if (a == "--end-time" || a == "--time-step") {
      double d;
      if (!value(v) || !parseNumber(v, d)) return usageError("run: " + a + " needs a number");
      if (!std::isfinite(d)) return usageError("run: " + a + " must be finite, not " + v);
      if (a == "--end-time")
        opts.endTime = d;
      else if (!(d > 0))
        return usageError("run: --time-step must be positive");
      else
        opts.timeStep = d;
    } else if (a == "--trace") {
      if (!value(tracePath)) return usageError("run: --trace needs a file name");
    } else if (a == "--format") {
      if (!value(format) || (format != "csv" && format != "json"))
        return usageError("run: --format must be csv or json");
    } else if (a == "--check-3d") {
      if (!value(check3d) || (check3d != "warn" && check3d != "error" && check3d != "off"))
        return usageError("run: --check-3d must be warn, error or off");
    } else if (a == "--final-json") {
      finalJson = true;
    } else if (a == "--snapshots") {
      snapshots = finalJson = true;
    } else if (a == "--engine") {
      using E = EngineOptions::Engine;
      if (!value(v) || (v != "reference" && v != "kernels" && v != "native"))
        return usageError("run: --engine must be reference, kernels or native");
      opts.engine.engine = v == "reference" ? E::Reference
                           : v == "kernels" ? E::Kernels
                                            : E::Native;
    } else if (a == "--no-kernels") {
      opts.engine.engine = EngineOptions::Engine::Reference;
    } else if (a == "--no-native") {
      if (opts.engine.engine == EngineOptions::Engine::Native)
        opts.engine.engine = EngineOptions::Engine::Kernels;
    } else if (a == "--stats") {
      stats = true;
    } else if (const sim::LimitInfo* limit = runLimitFlag(a)) {
      // The run limits of core/sim/limits.h (the front end's were read above).
      uint64_t n;
      if (!value(v) || !parseCount(v, static_cast<double>(limit->max), n))
        return usageError("run: " + a + " needs a whole number from 1 to " +
                          limitMaxText(limit->max) + (v.empty() ? std::string() : ", not " + v));
      FrontEndOptions unused;
      limit->set(unused, opts.limits, n);
    } else if (a.size() > 1 && a[0] == '-') {
      return usageError("run: unknown option '" + a + "'");
    } else if (file.empty()) {
      file = a;
    } else {
      return usageError("run: more than one model file");
    }
  }
  if (file.empty()) return usageError("run: no model file");
  if (!compareSpec.empty()) {
    if (!semanticsId.empty() || finalJson)
      return usageError(
          "run: --compare is not combined with --semantics, --final-json or "
          "--snapshots");
    std::vector<const sim::Semantics*> list;
    std::string error;
    if (!compareList(compareSpec, list, error)) return usageError("run: --compare: " + error);
    RunRequest request;
    request.frontEnd = frontEnd;
    request.simulation = opts;
    request.initialValues = initialValues;
    return runCompare(file, list, request, tracePath, format);
  }
  // No --semantics: the model's own choice or the default (chooseSemantics, pipeline.h).
  const sim::Semantics* requested =
      semanticsId.empty() ? nullptr : sim::registry().find(semanticsId);
  if (!semanticsId.empty() && !requested)
    return usageError("run: unknown semantics '" + semanticsId + "' (see 'acumen-cli semantics')");

  auto loadedSource = std::make_shared<SourceFile>();
  if (int rc = loadModelFile(file, *loadedSource)) return rc;
  RunRequest request;
  request.frontEnd = frontEnd;
  request.semantics = requested;
  request.simulation = opts;
  request.initialValues = initialValues;
  LoadedModel loaded = load(loadedSource, request);
  if (!loaded.diags.all().empty()) std::cerr << loaded.rendered();
  if (!loaded.requestError.empty()) return usageError("run: --set " + loaded.requestError);
  if (!loaded) return 1;
  const SourceFile& source = *loaded.file;
  const CompiledModel* model = loaded.model.get();
  sim::Simulation& simulation = *loaded.simulation;
  const sim::Semantics* semantics = &simulation.semantics();

  TraceSink trace;
  if (!tracePath.empty()) {
    trace = format == "json" ? makeTrace<sim::JsonLinesTraceWriter>(tracePath)
                             : makeTrace<sim::CsvTraceWriter>(tracePath);
    if (!trace.ok()) {
      std::cerr << "acumen-cli: error: " << trace.error() << "\n";
      return 2;
    }
  }

  if (trace.listener) simulation.addListener(trace.listener.get());
  std::unique_ptr<SceneCheck> sceneCheck;
  if (check3d != "off" && SceneCheck::modelHasScene(*model)) {
    // OBJ files live in the `_3D` folder beside the model (10.4), as for render.
    sceneCheck = std::make_unique<SceneCheck>(
        *model, (std::filesystem::path(file).parent_path() / "_3D").lexically_normal().string(),
        check3d == "error");
    simulation.addListener(sceneCheck.get());
  }
  std::unique_ptr<sim::SnapshotRecorder> recorder;
  if (snapshots) {
    recorder = std::make_unique<sim::SnapshotRecorder>(*model, semantics->legacySnapshots(),
                                                       semantics->typeField());
    simulation.setStepObserver([&](const sim::State& s) { recorder->onStep(s); });
  }
  gInterrupted.store(false);
  gSignal = 0;
  simulation.setCancelFlag(&gInterrupted);
  auto previousInt = std::signal(SIGINT, onSignal);
  auto previousTerm = std::signal(SIGTERM, onSignal);
  sim::RunStatus status = simulation.run();
  if (stats)  // which classes ran as kernels (core/eval/README.md)
    std::cerr << simulation.state().machine.kernelReport();
  std::signal(SIGINT, previousInt);
  std::signal(SIGTERM, previousTerm);

  if (trace.listener && !trace.ok()) {  // a failed write fails the run, whatever else happened
    std::cerr << "acumen-cli: error: " << trace.error() << " (the trace is incomplete)\n";
    return 1;
  }
  if (sceneCheck && sceneCheck->failed()) {
    Diagnostic d = sceneCheck->diagnostic();
    if (check3d == "error") {
      std::cerr << renderDiagnostic(source, d);
      return 1;
    }
    d.severity = Severity::Warning;
    d.message +=
        "; the run went on, 'acumen-cli render' stops there (so does run --check-3d error)";
    std::cerr << renderDiagnostic(source, d);
  }
  switch (status) {
    case sim::RunStatus::Error: {
      // A time step or end time given on the command line that cannot work is a usage error.
      const RuntimeError& info = simulation.errorInfo();
      const char* flag = info.object != Store::kSimulator            ? nullptr
                         : info.field == "timeStep" && opts.timeStep ? "--time-step"
                         : info.field == "endTime" && opts.endTime   ? "--end-time"
                                                                     : nullptr;
      if (flag) return usageError("run: " + std::string(flag) + ": " + info.message);
      std::cerr << renderDiagnostic(source, *simulation.error());
      return 1;
    }
    case sim::RunStatus::Cancelled: {
      int sig = gSignal ? static_cast<int>(gSignal) : SIGINT;
      std::cerr << "acumen-cli: " << (sig == SIGTERM ? "terminated" : "interrupted") << " at time "
                << formatDouble(simulation.time()) << " after " << simulation.rowCount()
                << " rows\n";
      return 128 + sig;
    }
    default:
      break;
  }
  const sim::HypothesisLog* hyps = sim::hypothesisLog(simulation.state());
  if (hyps) std::cerr << hyps->reportText();  // the end-of-run report (DIALECT-2015 5.1)
  if (finalJson) {
    sim::FinalJsonExtras extras;
    if (hyps) extras.hypotheses = hyps->reportJson();
    extras.typeField = semantics->typeField();
    if (recorder) {
      extras.snapshots = &recorder->snapshots();
      extras.step = recorder->step();
    }
    std::cout << sim::finalStoreJson(*model, simulation.state().store(), simulation.time(), 2,
                                     &extras)
              << "\n";
  }
  return 0;
}

const RegisterCommand reg{
    {"run",
     "run FILE [--semantics ID | --compare ID,ID...] [--end-time T] [--trace FILE] ...  "
     "simulate a model",
     runRun}};

}  // namespace
}  // namespace acumen::cli
