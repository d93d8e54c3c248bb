// acumen-cli run FILE: compile and simulate a model with a semantics of the registry, streaming
// the output rows (spec 8.11) to a CSV or JSON-lines trace and/or printing the final store as
// JSON. Errors in the model exit 1 as file:line:col: error: ... (at time t, object ..., field
// ...); the rows produced so far stay in the trace file. SIGINT stops the run cleanly: the
// trace keeps every complete row.
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "core/sim/hypotheses.h"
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
    "  --semantics ID        the semantics (see 'acumen-cli semantics'); default traditional\n"
    "  --end-time T          override simulator.endTime (the model's assignments to it are "
    "ignored)\n"
    "  --time-step H         override simulator.timeStep (likewise)\n"
    "  --trace FILE          stream the output rows to FILE\n"
    "  --format csv|json     trace format: CSV (default) or JSON lines\n"
    "  --final-json          print the final store as one JSON document on standard output\n"
    "  --snapshots           with --final-json: also the step counter and the first four\n"
    "                        discrete fixed points, as the real Acumen recorded them\n"
    "  --max-discrete-steps N  bound on discrete steps at one instant (default 100000, FIX-13)\n"
    "  --max-objects N       bound on live objects (default 1000000)\n"
    "  --no-kernels          run every class body through the interpreter (the compiled kernels\n"
    "                        give the same results bit for bit; for comparing, and timing)\n"
    "  --no-native           keep the kernels interpreted (no native code; same results)\n"
    "  --help                show this help\n"
    "\n"
    "Exit status: 0 the run reached its end time, 1 error in the model, 2 usage error,\n"
    "130 interrupted (SIGINT).\n";

std::atomic<bool> gInterrupted{false};

extern "C" void onSigint(int) {
  gInterrupted.store(true);
}

bool parseNumber(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

int runRun(const std::vector<std::string>& args) {
  std::string file, semanticsId, tracePath, format = "csv";
  bool finalJson = false, snapshots = false, kernels = true, native = true;
  sim::SimulationOptions opts;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) return false;
      out = args[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::cout << kRunHelp;
      return 0;
    } else if (a == "--semantics" || a == "-i") {
      if (!value(semanticsId)) return usageError("run: " + a + " needs a semantics id");
    } else if (a == "--end-time" || a == "--time-step") {
      double d;
      if (!value(v) || !parseNumber(v, d)) return usageError("run: " + a + " needs a number");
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
    } else if (a == "--final-json") {
      finalJson = true;
    } else if (a == "--snapshots") {
      snapshots = finalJson = true;
    } else if (a == "--no-kernels") {
      kernels = false;
    } else if (a == "--no-native") {
      native = false;
    } else if (a == "--max-discrete-steps" || a == "--max-objects") {
      double d;
      if (!value(v) || !parseNumber(v, d) || d < 1)
        return usageError("run: " + a + " needs a positive number");
      if (a == "--max-objects")
        opts.limits.maxLiveObjects = static_cast<size_t>(d);
      else
        opts.limits.maxDiscreteSteps = static_cast<uint64_t>(d);
    } else if (a.size() > 1 && a[0] == '-') {
      return usageError("run: unknown option '" + a + "'");
    } else if (file.empty()) {
      file = a;
    } else {
      return usageError("run: more than one model file");
    }
  }
  if (file.empty()) return usageError("run: no model file");
  // No --semantics: the model's own choice or the default (chooseSemantics, pipeline.h).
  const sim::Semantics* requested =
      semanticsId.empty() ? nullptr : sim::registry().find(semanticsId);
  if (!semanticsId.empty() && !requested)
    return usageError("run: unknown semantics '" + semanticsId + "' (see 'acumen-cli semantics')");

  auto loadedSource = std::make_shared<SourceFile>();
  std::string err;
  if (!SourceFile::load(file, *loadedSource, &err)) {
    std::cerr << "acumen-cli: error: " << err << "\n";
    return 2;
  }
  RunRequest request;
  request.semantics = requested;
  request.simulation = opts;
  LoadedModel loaded = load(loadedSource, request);
  if (!loaded.diags.all().empty()) std::cerr << loaded.rendered();
  if (!loaded) return 1;
  const SourceFile& source = *loaded.file;
  const CompiledModel* model = loaded.model.get();
  sim::Simulation& simulation = *loaded.simulation;
  const sim::Semantics* semantics = &simulation.semantics();

  std::unique_ptr<sim::RowListener> writer;
  if (!tracePath.empty()) {
    if (format == "json") {
      auto w = std::make_unique<sim::JsonLinesTraceWriter>(tracePath);
      if (!w->ok()) {
        std::cerr << "acumen-cli: error: " << w->errorMessage() << "\n";
        return 2;
      }
      writer = std::move(w);
    } else {
      auto w = std::make_unique<sim::CsvTraceWriter>(tracePath);
      if (!w->ok()) {
        std::cerr << "acumen-cli: error: " << w->errorMessage() << "\n";
        return 2;
      }
      writer = std::move(w);
    }
  }

  if (!kernels) simulation.state().machine.useKernels = false;
  if (!native) simulation.state().machine.jitThreshold = Machine::kNoJit;
  if (writer) simulation.addListener(writer.get());
  std::unique_ptr<sim::SnapshotRecorder> recorder;
  if (snapshots) {
    recorder = std::make_unique<sim::SnapshotRecorder>(*model, semantics->legacySnapshots(),
                                                       semantics->typeField());
    simulation.setStepObserver([&](const sim::State& s) { recorder->onStep(s); });
  }
  gInterrupted.store(false);
  simulation.setCancelFlag(&gInterrupted);
  auto previous = std::signal(SIGINT, onSigint);
  sim::RunStatus status = simulation.run();
  if (std::getenv("ACUMEN_KERNEL_STATS"))  // which classes ran as kernels (core/eval/README.md)
    std::cerr << simulation.state().machine.kernelReport();
  std::signal(SIGINT, previous);

  switch (status) {
    case sim::RunStatus::Error:
      std::cerr << renderDiagnostic(source, *simulation.error());
      return 1;
    case sim::RunStatus::Cancelled:
      std::cerr << "acumen-cli: interrupted at time " << formatDouble(simulation.time())
                << " after " << simulation.rowCount() << " rows\n";
      return 130;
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
    {"run", "run FILE [--semantics ID] [--end-time T] [--trace FILE] ...  simulate a model",
     runRun}};

}  // namespace
}  // namespace acumen::cli
