// Regression tests for the "slow without bound" and scene findings of issue 17 (item 3),
// through the real acumen-cli binary: large models either finish in time linear in their size
// or stop at a documented limit whose message names it; `run` checks `_3D` as `render` does.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/cli/cli_support.h"
#include "tests/sanitizers.h"

namespace fs = std::filesystem;

namespace {

using cli_test::Result;

// The debug preset builds with AddressSanitizer: everything runs a few times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kSlowdown = 5;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kSlowdown = 5;
#else
constexpr double kSlowdown = 1;
#endif
#else
constexpr double kSlowdown = 1;
#endif

const fs::path kTmp = cli_test::tmpDir("scale");

std::string write(const std::string& name, const std::string& text) {
  fs::path p = kTmp / name;
  std::ofstream(p, std::ios::binary) << text;
  return "'" + p.string() + "'";
}

// acumen-cli ARGS stopped after `limitSeconds` (a hang fails with 124), with its wall time.
Result cli(const std::string& args, double limitSeconds, double* seconds = nullptr) {
  fs::path out = kTmp / "stdout.txt", err = kTmp / "stderr.txt";
  const std::string cmd = "timeout " + std::to_string(static_cast<int>(limitSeconds)) + " '" +
                          ACUMEN_CLI + "' " + args + " >'" + out.string() + "' 2>'" + err.string() +
                          "'";
  auto t0 = std::chrono::steady_clock::now();
  int status = std::system(cmd.c_str());
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = cli_test::slurp(out);
  r.err = cli_test::slurp(err);
  return r;
}

// --- one class with 10^5 fields ------------------------------------------------------------

TEST(Scale, RunTimeIsLinearInTheFieldCountOfAClass) {
  // Before: every field looked up its derivative and every reference its slot by a linear
  // search, and the JSON writers searched the keys written so far: 100 000 fields took 29 s
  // (170 s with --final-json on a loaded machine). Now about a second.
  std::string model = "class Main(simulator)\n  private ";
  for (int i = 0; i < 100000; ++i)
    model += (i ? "; f" : "f") + std::to_string(i) + " := " + std::to_string(i);
  model += " end\n  f99999 = f1 + f2;\n  simulator.endTime := 0.02\nend\n";
  std::string p = write("fields.acm", model);
  double s = 0;
  Result r = cli("run " + p + " --final-json", 120 * kSlowdown, &s);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"f99999\": 3"), std::string::npos);  // the equation ran
  EXPECT_NE(r.out.find("\"f0\": 0"), std::string::npos);
  EXPECT_LT(s, 25 * kSlowdown);
  Result j = cli("run " + p + " --trace '" + (kTmp / "fields.json").string() + "' --format json",
                 120 * kSlowdown, &s);
  ASSERT_EQ(j.code, 0) << j.err;
  EXPECT_LT(s, 25 * kSlowdown);
  fs::remove(kTmp / "fields.json");
}

// --- 10^5 literal `_3D` entries ----------------------------------------------------------------

// The peak resident memory of `acumen-cli ARGS...` in bytes (wait4 reports the child's own).
long peakBytes(const std::vector<std::string>& args, int& exitCode) {
  pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(ACUMEN_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!std::freopen("/dev/null", "w", stdout)) _exit(126);
    execv(ACUMEN_CLI, argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  wait4(pid, &status, 0, &ru);
  exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return ru.ru_maxrss * 1024L;
}

TEST(Scale, ALargeLiteral3DIsCheckedInLittleMemoryPerEntry) {
  // Before: the resolver copied the parse tree of a literal, each node took 160 bytes, and the
  // file header was read by lexing the whole file into a vector while the tree was alive:
  // 5.7 KB per entry (568 MB for 10^5). Now the literal is held once, in 144-byte nodes, and
  // the header is read from the first tokens.
  ACUMEN_SKIP_TIMED_UNDER_SANITIZERS();  // ASan's shadow memory and quarantine inflate the RSS
  const int n = 100000;
  std::string model = "class Main(simulator)\n  private _3D := [";
  for (int i = 0; i < n; ++i)
    model += (i ? ", " : "") + std::string("[\"Sphere\", [") + std::to_string(i) +
             ", 0, 0], 0.1, [1, 0, 0], [0, 0, 0]]";
  model += "] end\n  simulator.endTime := 0.1\nend\n";
  const fs::path p = kTmp / "literal3d.acm";
  std::ofstream(p, std::ios::binary) << model;
  int code = -1;
  const long bytes = peakBytes({"check", p.string()}, code);
  ASSERT_EQ(code, 0);
  const double perEntry = static_cast<double>(bytes) / n;
  std::printf("check: %.0f bytes per literal _3D entry (%ld MB peak)\n", perEntry, bytes >> 20);
  EXPECT_LT(perEntry, 4000);  // 3350 measured (10^5 entries: 335 MB)
  // And it runs: the one value is the scene of every row.
  EXPECT_EQ(peakBytes({"run", p.string(), "--max-vector-length", "10000000"}, code) > 0, true);
  EXPECT_EQ(code, 0);
}

// --- render of 10^5 shapes -------------------------------------------------------------------

// `objects` objects of a class whose literal `_3D` holds 1000 shapes of the four unit kinds.
std::string manyShapes(int objects) {
  static const char* kinds[] = {"Sphere", "Box", "Cylinder", "Cone"};
  std::string m = "class Row(j)\n  private _3D := [";
  for (int i = 0; i < 1000; ++i) {
    const std::string k = kinds[i % 4];
    m += (i ? ",\n    [\"" : "[\"") + k + "\", [" + std::to_string(i) + ", j, 0], " +
         (k == "Sphere" ? "0.4"
          : k == "Box"  ? "[0.6, 0.6, 0.6]"
                        : "[0.3, 0.6]") +
         ", [" + std::to_string((i % 10) / 10.0) + ", 0.3, 0.5], [0, 0, 0]]";
  }
  m += "] end\nend\nclass Main(simulator)\n  private ";
  for (int r = 0; r < objects; ++r)
    m += "r" + std::to_string(r) + " := create Row(" + std::to_string(r) + "); ";
  m += "\n  end\n  simulator.endTime := 0.01; simulator.timeStep := 0.01\nend\n";
  return m;
}

TEST(Scale, RenderOfManyShapesTakesLittleMemoryPerShape) {
  // Before (issue 17): a MatrixTransform, StateSet and Material per shape; render of 10^6
  // shapes took 37 s CPU and 2.4 GB, 10^5 shapes 2.3 KB each above a small model. Now unit
  // shapes are drawn in batches (render/shape_batch.h): 10^6 in 5 s CPU, 0.77 GB.
  if (!ACUMEN_HAS_RENDER) GTEST_SKIP() << "built without the render layer";
  ACUMEN_SKIP_TIMED_UNDER_SANITIZERS();  // ASan's shadow memory inflates the RSS
  const fs::path small = kTmp / "shapes1k.acm", large = kTmp / "shapes100k.acm";
  std::ofstream(small, std::ios::binary) << manyShapes(1);
  std::ofstream(large, std::ios::binary) << manyShapes(100);
  const std::string png = (kTmp / "shapes.png").string();
  int code = -1;
  const long base =
      peakBytes({"render", small.string(), "--at", "0", "--size", "64x48", "--out", png}, code);
  ASSERT_EQ(code, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const long bytes =
      peakBytes({"render", large.string(), "--at", "0", "--size", "64x48", "--out", png}, code);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(code, 0);
  ASSERT_TRUE(fs::exists(png));
  const double perShape = static_cast<double>(bytes - base) / 99000;
  std::printf("render: %.0f bytes per shape above 10^3 shapes (%ld MB peak), %.1f s\n", perShape,
              bytes >> 20, secs);
  EXPECT_LT(perShape, 1500);  // 1040 measured; one node per shape: 2520
  EXPECT_LT(secs, 60);        // 1.6 s on a loaded 2-core machine (nodes: 5.8 s)
}

// --- `_3D` checked during run ------------------------------------------------------------------

const std::string kBad3D =
    "class Main(simulator)\n"
    "  private x := 0; x' := 1; _3D := [] end\n"
    "  x' = 1;\n"
    "  if x > 0.5 _3D := [\"Sphere\", [0, 0], 0.1, [1, 0, 0], [0, 0, 0]] end;\n"
    "  simulator.endTime := 1\n"
    "end\n";

TEST(Scale, RunWarnsAboutAnInvalid3DByDefault) {
  std::string p = write("bad3d.acm", kBad3D);
  Result r = cli("run " + p + " --final-json", 60);
  EXPECT_EQ(r.code, 0) << r.err;  // the simulation itself is fine and reaches its end
  EXPECT_NE(r.err.find("bad3d.acm:4:14: warning: position, colour and angles must be vectors of "
                       "three numbers; the position is [0, 0]"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("at time 0.5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--check-3d error"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("\"time\": 1.0"), std::string::npos);
}

TEST(Scale, RunStopsAtAnInvalid3DWithCheck3DError) {
  std::string p = write("bad3d.acm", kBad3D);
  Result r =
      cli("run " + p + " --check-3d error --trace '" + (kTmp / "bad3d.csv").string() + "'", 60);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("bad3d.acm:4:14: error: position, colour and angles"), std::string::npos)
      << r.err;
  Result off = cli("run " + p + " --check-3d off", 60);
  EXPECT_EQ(off.code, 0);
  EXPECT_EQ(off.err, "");
  Result bad = cli("run " + p + " --check-3d maybe", 60);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--check-3d must be warn, error or off"), std::string::npos) << bad.err;
}

TEST(Scale, AValid3DGivesNoWarning) {
  std::string p = write("good3d.acm",
                        "class Main(simulator)\n"
                        "  private x := 0; x' := 1;\n"
                        "    _3D := [\"Sphere\", [0, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]] end\n"
                        "  x' = 1;\n"
                        "  _3D = [\"Sphere\", [x, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]];\n"
                        "  simulator.endTime := 1\nend\n");
  Result r = cli("run " + p, 60);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

}  // namespace
