// sweep_bench: 200 runs of the quadcopter (10 s simulated each, the PID gain k_p varied) as one
// sweep against 200 separate `acumen-cli run` processes (the shell loop a user would write, one
// model file per gain), and the sweep's speed-up from one thread to two. Targets (issue 13):
// the sweep >= 3x faster than the processes; >= 1.8x from one to two threads.
//
// Checks, exit status 1 otherwise: the rows of the one- and two-thread sweeps are identical,
// and the final height of every sweep run equals, bit for bit, the one its process printed.
//
// Usage: sweep_bench [RUNS]   (default 200)
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/sim/model.h"
#include "core/sim/sweep.h"

extern char** environ;

namespace {

using namespace acumen;
namespace fs = std::filesystem;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

double gain(size_t i) {
  return 2.0 + 0.02 * static_cast<double>(i);  // the range 2:0.02:... of the sweep
}

// Starts `acumen-cli run FILE --final-json` with stdout to `out`.
pid_t spawnRun(const fs::path& model, const fs::path& out) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string cli = ACUMEN_CLI, cmd = "run", file = model.string(), flag = "--final-json";
  char* argv[] = {cli.data(), cmd.data(), file.data(), flag.data(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, cli.c_str(), &fa, nullptr, argv, environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// Runs every model as its own process, `parallel` at a time; false when one fails.
bool runProcesses(const std::vector<fs::path>& models, const fs::path& dir, size_t parallel) {
  std::vector<pid_t> live;
  bool ok = true;
  auto reap = [&] {
    int status = 0;
    pid_t p = wait(&status);
    if (p > 0 && (!WIFEXITED(status) || WEXITSTATUS(status) != 0)) ok = false;
    std::erase(live, p);
  };
  for (size_t i = 0; i < models.size(); ++i) {
    while (live.size() >= parallel) reap();
    pid_t p = spawnRun(models[i], dir / ("out" + std::to_string(i) + ".json"));
    if (p < 0) return false;
    live.push_back(p);
  }
  while (!live.empty()) reap();
  return ok;
}

double finalHeight(const fs::path& json) {
  nlohmann::json doc = nlohmann::json::parse(readFile(json), nullptr, false);
  if (doc.is_discarded()) return NAN;
  for (const auto& o : doc["objects"])
    if (o["class"] == "QuadCopter") return o["fields"]["P"][2].get<double>();
  return NAN;
}

}  // namespace

int main(int argc, char** argv) {
  size_t runs = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 200;
  const fs::path modelPath = fs::path(ACUMEN_SOURCE_DIR) / "examples" / "quadcopter.acm";
  const std::string text = readFile(modelPath);
  const std::string pid = "create force_controller_pid(4, 0.5, 3)";
  if (text.find(pid) == std::string::npos) {
    std::fprintf(stderr, "sweep_bench: %s does not create its PID as expected\n",
                 modelPath.c_str());
    return 1;
  }
  const fs::path dir =
      fs::temp_directory_path() / ("acumen_sweep_bench_" + std::to_string(getpid()));
  fs::create_directories(dir);

  // The processes: one model file per gain (what a shell loop over sed would produce).
  std::vector<fs::path> models;
  for (size_t i = 0; i < runs; ++i) {
    std::string t = text;
    char g[64];
    std::snprintf(g, sizeof g, "%.17g", gain(i));
    t.replace(t.find(pid), pid.size(),
              std::string("create force_controller_pid(") + g + ", 0.5, 3)");
    models.push_back(dir / ("quad" + std::to_string(i) + ".acm"));
    std::ofstream(models.back(), std::ios::binary) << t;
  }
  double t0 = now();
  bool procOk = runProcesses(models, dir, 1);
  double procSeq = now() - t0;
  t0 = now();
  procOk = runProcesses(models, dir, 2) && procOk;
  double procPar = now() - t0;

  // The sweep, in process: compiled once, runs on 1 and 2 threads.
  SourceFile source;
  std::string err;
  if (!SourceFile::load(modelPath.string(), source, &err)) return 1;
  Diagnostics diags;
  std::optional<CompiledModel> model = compile(source, diags);
  if (!model) return 1;
  std::vector<sim::SweepParam> known;
  sim::ParamSpec spec;
  sim::SweepPlan plan;
  sim::Measure z;
  char range[64];
  std::snprintf(range, sizeof range, "q.pid.k_p=%s:0.02:%.17g", "2", gain(runs - 1) + 0.001);
  if (!sim::sweepParameters(*model, known, err) || !sim::parseParamSpec(range, spec, err) ||
      !sim::makePlan(known, {spec}, {}, plan, err) ||
      !sim::parseMeasure("z=final(q.quad.P(2))", false, *model, z, err) ||
      plan.runs.size() != runs) {
    std::fprintf(stderr, "sweep_bench: %s\n", err.c_str());
    return 1;
  }
  sim::Sweep sweep(*model, std::move(plan), {z}, {});
  auto timed = [&](unsigned threads, std::string& rows, double& cpu) {
    sim::SweepRunOptions o;
    o.threads = threads;
    rows.clear();
    o.onResult = [&](const sim::RunResult& r) {
      std::string line = sim::csvRow(sweep, r);
      rows += line.substr(0, line.rfind(',')) + "\n";  // without the wall time
    };
    std::clock_t c0 = std::clock();
    double w0 = now();
    std::vector<sim::RunResult> rs = sweep.run(o);
    cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    return std::make_pair(now() - w0, rs);
  };
  std::string rows1, rows2;
  double cpu1 = 0, cpu2 = 0;
  auto [wall1, rs1] = timed(1, rows1, cpu1);
  auto [wall2, rs2] = timed(2, rows2, cpu2);

  // The sweep as one acumen-cli process (start-up and compile included), 2 threads.
  std::string cmd = std::string("'") + ACUMEN_CLI + "' sweep '" + modelPath.string() + "' --set '" +
                    range + "' --threads 2 --quiet --out '" + (dir / "sweep.csv").string() + "'";
  t0 = now();
  int cliStatus = std::system(cmd.c_str());
  double cliWall = now() - t0;

  size_t same = 0;
  for (size_t i = 0; i < runs; ++i) {
    double h = finalHeight(dir / ("out" + std::to_string(i) + ".json"));
    const auto& m = rs2[i].measures[0];
    if (m && m->isNumber() && m->asDouble() == h) ++same;
  }
  std::printf(
      "sweep_bench: %zu runs of examples/quadcopter.acm, 10 s simulated each, k_p from 2 to %g\n",
      runs, gain(runs - 1));
  std::printf("  %zu acumen-cli run processes, one after another: %7.3f s\n", runs, procSeq);
  std::printf("  %zu acumen-cli run processes, two at a time:     %7.3f s\n", runs, procPar);
  std::printf("  acumen-cli sweep, one process, 2 threads:        %7.3f s\n", cliWall);
  std::printf("  in-process sweep, 1 thread:                      %7.3f s (CPU %.3f s)\n", wall1,
              cpu1);
  std::printf("  in-process sweep, 2 threads:                     %7.3f s (CPU %.3f s)\n", wall2,
              cpu2);
  std::printf("ratio processes (one after another) / acumen-cli sweep: %.2f (target >= 3)\n",
              procSeq / cliWall);
  std::printf("ratio processes (two at a time) / acumen-cli sweep:     %.2f\n", procPar / cliWall);
  std::printf("speed-up from 1 to 2 threads (wall time):               %.2f (target >= 1.8)\n",
              wall1 / wall2);
  bool identical = rows1 == rows2;
  std::printf("rows of 1 and 2 threads identical: %s\n", identical ? "yes" : "NO");
  std::printf("final heights equal to the processes' bit for bit: %zu of %zu\n", same, runs);
  fs::remove_all(dir);
  return identical && same == runs && procOk && cliStatus == 0 ? 0 : 1;
}
