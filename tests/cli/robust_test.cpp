// Regression tests for the robustness findings of issue 17 (item 3) and the run limits of
// item 4, through the real acumen-cli binary: every case ends with a clear message and the
// documented exit status, never a crash, a hang or a silent success.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "tests/cli/cli_support.h"
#include "tests/sanitizers.h"

namespace fs = std::filesystem;

namespace {

using cli_test::Result;

using acumen_test::kSanitized;

const fs::path kTmp = cli_test::tmpDir("robust");

// Runs a shell command line, stdout and stderr apart.
Result sh(const std::string& cmd) {
  fs::path out = kTmp / "stdout.txt", err = kTmp / "stderr.txt";
  int status =
      std::system(("(" + cmd + ") >'" + out.string() + "' 2>'" + err.string() + "'").c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = cli_test::slurp(out);
  r.err = cli_test::slurp(err);
  return r;
}

// acumen-cli ARGS, stopped after 60 s (a hang fails the test with 124 instead of blocking).
Result cli(const std::string& args) {
  return sh("timeout 60 '" + std::string(ACUMEN_CLI) + "' " + args);
}

std::string write(const std::string& name, const std::string& text) {
  fs::path p = kTmp / name;
  std::ofstream(p, std::ios::binary) << text;
  return "'" + p.string() + "'";
}

const std::string kOk =
    "class Main(simulator)\n  private x := 0; x' := 1 end\n  x' = 1;\n"
    "  simulator.endTime := 1\nend\n";

// --- files ---------------------------------------------------------------------------------

TEST(Robust, UnopenablePathsNameTheReason) {
  Result r = cli("check '" + (kTmp / "missing.acm").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such file or directory"), std::string::npos) << r.err;

  Result d = cli("run '" + kTmp.string() + "'");  // a directory is not read as an empty file
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("is a directory"), std::string::npos) << d.err;

  fs::path loop = kTmp / "loop.acm";
  fs::remove(loop);
  fs::create_symlink(loop, loop);
  Result l = cli("check '" + loop.string() + "'");
  EXPECT_EQ(l.code, 2);
  EXPECT_NE(l.err.find("too many levels of symbolic links"), std::string::npos) << l.err;

  if (geteuid() != 0) {  // root reads every file
    std::string p = write("noread.acm", kOk);
    chmod((kTmp / "noread.acm").c_str(), 0);
    Result n = cli("check " + p);
    EXPECT_EQ(n.code, 2);
    EXPECT_NE(n.err.find("permission denied"), std::string::npos) << n.err;
  }
}

TEST(Robust, DevicesAreRefusedBeforeReading) {
  for (const char* dev : {"/dev/zero", "/dev/urandom"}) {
    for (const char* cmd : {"check", "run", "pretty"}) {
      Result r = cli(std::string(cmd) + " " + dev);
      EXPECT_EQ(r.code, 1) << cmd << " " << dev << "\n" << r.err;
      EXPECT_NE(r.err.find("a character device, not a model file"), std::string::npos) << r.err;
    }
  }
}

TEST(Robust, FilesAboveTheSizeLimitAreRefused) {
  fs::path big = kTmp / "big.acm";
  {
    std::ofstream o(big, std::ios::binary);
    std::string line(1 << 20, ' ');
    for (int i = 0; i < 17; ++i) o << line;  // 17 MiB > the 16 MiB limit
  }
  Result r = cli("check '" + big.string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("larger than 16 MiB"), std::string::npos) << r.err;
  fs::remove(big);
}

TEST(Robust, CheckChecksEveryFileAfterOneThatCannotBeOpened) {
  std::string good = write("good.acm", kOk);
  std::string bad = write("bad.acm", "class Main(simulator) private x := end end\n");
  Result r = cli("check '" + (kTmp / "nope.acm").string() + "' " + good + " " + bad);
  EXPECT_EQ(r.code, 2);  // the worst: a file that cannot be opened
  EXPECT_NE(r.err.find("no such file or directory"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("good.acm: ok"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("bad.acm:1:"), std::string::npos) << r.err;
}

// --- times ---------------------------------------------------------------------------------

TEST(Robust, ModelTimeStepsThatCannotEndAreErrorsAtTheirAssignment) {
  // Every semantics, each bad value: exit 1, positioned at `simulator.timeStep := ...` (line 3).
  for (const char* h : {"0", "-0.01", "1.0e-300", "5.0e-324"}) {
    std::string p = write("h.acm", std::string("class Main(simulator)\n  private x := 0; x' := 1 "
                                               "end\n  simulator.timeStep := ") +
                                       h + ";\n  x' = 1\nend\n");
    for (const char* sem :
         {"traditional", "forward-euler", "sequential-2012", "rk4", "dopri45", "bdf"}) {
      Result r = cli("run " + p + " --semantics " + sem);
      EXPECT_EQ(r.code, 1) << sem << " h=" << h << "\n" << r.err;
      EXPECT_NE(r.err.find("h.acm:3:3: error:"), std::string::npos) << sem << " h=" << h << "\n"
                                                                    << r.err;
    }
  }
}

TEST(Robust, TimeStepThatNoLongerAdvancesTimeIsAnError) {
  // At time 1e6, 1e-12 is lost in the addition: time + timeStep == time.
  std::string p = write("stuck.acm",
                        "class Main(simulator)\n  private x := 0 end\n"
                        "  if simulator.time > 0.5 simulator.timeStep := 1.0e-20 end;\n"
                        "  simulator.endTime := 2\nend\n");
  Result r = cli("run " + p);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("does not advance simulator.time"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stuck.acm:3:"), std::string::npos) << r.err;
}

TEST(Robust, ATimeStepShrunkForAWhileMidRunIsNotRefused) {
  // Models that shrink the step near an event (Achilles and the tortoise) take few small steps;
  // projecting the whole remaining run at the small step would refuse them for steps never taken.
  std::string p =
      write("shrink.acm",
            "class Main(simulator)\n  private n := 0 end\n"
            "  if n == 0 && simulator.time > 0.5 simulator.timeStep := 1.0e-9; n := 1 end;\n"
            "  if n == 1 && simulator.time > 0.5 + 5.0e-9 simulator.timeStep := 0.01; n := 2 end;\n"
            "  simulator.endTime := 2\nend\n");
  Result r = cli("run " + p + " --final-json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"n\": 2"), std::string::npos) << r.out.substr(0, 400);
}

TEST(Robust, TimeMovingBackwardsIsAnError) {
  std::string p =
      write("back.acm",
            "class Main(simulator)\n  private n := 0 end\n"
            "  if simulator.time > 0.5 && n == 0 simulator.time := 0; n := 1 end\nend\n");
  Result r = cli("run " + p);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("simulator.time moved backwards"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("back.acm:3:"), std::string::npos) << r.err;
}

TEST(Robust, AbsurdTimesOnTheCommandLineAreUsageErrors) {
  std::string p = write("ok.acm", kOk);
  for (const char* a : {"--end-time nan", "--end-time inf", "--end-time -inf", "--time-step nan",
                        "--time-step inf", "--end-time 1e308", "--time-step 1e-300",
                        "--time-step 5e-324", "--time-step 0", "--time-step -1"}) {
    Result r = cli("run " + p + " " + a);
    EXPECT_EQ(r.code, 2) << a << "\n" << r.err;
    EXPECT_NE(r.err.find("acumen-cli: error: run:"), std::string::npos) << a << "\n" << r.err;
  }
  Result steps = cli("run " + p + " --time-step 1e-9");  // 10^9 steps: beyond the default limit
  EXPECT_EQ(steps.code, 2) << steps.err;
  EXPECT_NE(steps.err.find("max-time-steps"), std::string::npos) << steps.err;
}

TEST(Robust, EndTimeOverridesAContinuousEquationToo) {
  std::string p = write("eq.acm",
                        "class Main(simulator)\n  private x := 0; x' := 1 end\n  x' = 1;\n"
                        "  simulator.endTime = 100\nend\n");
  Result r = cli("run " + p + " --end-time 0.5 --final-json");
  ASSERT_EQ(r.code, 0) << r.err;
  size_t at = r.out.find("\"time\": ");
  ASSERT_NE(at, std::string::npos) << r.out.substr(0, 400);
  double t = std::stod(r.out.substr(at + 8));
  EXPECT_GE(t, 0.5);  // before: the model's endTime = 100 won
  EXPECT_LT(t, 0.52);
}

// --- limits --------------------------------------------------------------------------------

TEST(Robust, LimitFlagsRefuseNonNumbersAndAbsurdValues) {
  std::string p = write("ok.acm", kOk);
  for (const char* a :
       {"--max-discrete-steps inf", "--max-discrete-steps 1e30", "--max-discrete-steps nan",
        "--max-discrete-steps 0", "--max-discrete-steps 2.5", "--max-objects nan",
        "--max-objects 1e30", "--max-time-steps -1", "--max-object-depth inf"}) {
    Result r = cli("run " + p + " " + a);
    EXPECT_EQ(r.code, 2) << a << "\n" << r.err;
    EXPECT_NE(r.err.find("needs a whole number"), std::string::npos) << a << "\n" << r.err;
  }
  EXPECT_EQ(cli("run " + p + " --max-discrete-steps 1e6 --max-objects 1000").code, 0);
}

TEST(Robust, ObjectChainCreatingAtOneInstantStopsAtTheDepthLimit) {
  // Each A creates the next at the same instant: ids grow with the depth (memory with its
  // square). Before: 2.6 GB after 9 s, then std::bad_alloc (exit 134).
  std::string p = write("chain.acm",
                        "class A() private c := 0 end if c == 0 create A(); c := 1 end end\n"
                        "class Main(simulator) private a := create A() end end\n");
  auto t0 = std::chrono::steady_clock::now();
  Result r = cli("run " + p);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("objects nested more than 1000 deep (limit max-object-depth: "
                       "--max-object-depth, or Model > Limits... in the IDE)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("chain.acm:1:"), std::string::npos) << r.err;
  EXPECT_LT(s, 30.0);
  Result deeper = cli("run " + p + " --max-object-depth 50");
  EXPECT_NE(deeper.err.find("nested more than 50 deep"), std::string::npos) << deeper.err;
}

TEST(Robust, LiveObjectLimitNamesItsOption) {
  std::string p = write("many.acm",
                        "class B() end\n"
                        "class Main(simulator) private end create B() end\n");
  Result r = cli("run " + p + " --max-objects 50");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("limit max-objects: --max-objects, or Model > Limits... in the IDE"),
            std::string::npos)
      << r.err;
}

// --- trace output --------------------------------------------------------------------------

TEST(Robust, TraceWriteErrorsFailTheRun) {
  std::string p = write("ok.acm", kOk);
  for (const char* fmt : {"csv", "json"}) {
    Result r = cli("run " + p + " --trace /dev/full --format " + fmt);
    EXPECT_EQ(r.code, 1) << fmt << "\n" << r.err;
    EXPECT_NE(r.err.find("space left on device"), std::string::npos) << fmt << "\n" << r.err;
  }
}

TEST(Robust, SigtermKeepsEveryCompleteRow) {
  std::string p = write("long.acm",
                        "class Main(simulator)\n  private x := 0; x' := 1 end\n  x' = 1;\n"
                        "  simulator.endTime := 5.0e5; simulator.timeStep := 0.01\nend\n");
  fs::path trace = kTmp / "term.csv";
  std::string cmd = std::string("'") + ACUMEN_CLI + "' run " + p + " --trace '" + trace.string() +
                    "' 2>'" + (kTmp / "term.err").string() + "' & echo $! > '" +
                    (kTmp / "pid").string() + "'; wait $!; echo $? > '" + (kTmp / "rc").string() +
                    "'";
  std::thread runner([&] { std::system(cmd.c_str()); });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  pid_t pid = std::stoi(cli_test::slurp(kTmp / "pid"));
  kill(pid, SIGTERM);
  runner.join();
  EXPECT_EQ(std::stoi(cli_test::slurp(kTmp / "rc")), 143);
  EXPECT_NE(cli_test::slurp(kTmp / "term.err").find("terminated at time"), std::string::npos);
  std::string csv = cli_test::slurp(trace);
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');  // the last row is complete
  size_t header = std::count(csv.begin(), csv.begin() + csv.find('\n'), ',');
  size_t lastStart = csv.rfind('\n', csv.size() - 2) + 1;
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin() + lastStart, csv.end(), ',')), header);
}

// --- memory and vectors --------------------------------------------------------------------

TEST(Robust, DoublingVectorStopsAtTheVectorLimit) {
  // Before: `v := [v, v]` ran without end (each discrete step compares 2^n values) and
  // `v = [v, v]` grew until std::bad_alloc.
  for (const char* op : {":=", "="}) {
    std::string p = write("dbl.acm", std::string("class Main(simulator) private v := [1] end v ") +
                                         op + " [v, v] end\n");
    Result r = cli("run " + p);
    EXPECT_EQ(r.code, 1) << op << "\n" << r.err;
    EXPECT_NE(r.err.find("vector with more than 1000000 values"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("limit max-vector-length: --max-vector-length, or Model > Limits..."),
              std::string::npos)
        << r.err;
    Result small = cli("run " + p + " --max-vector-length 64");
    EXPECT_NE(small.err.find("more than 64 values"), std::string::npos) << small.err;
  }
}

TEST(Robust, MemoryExhaustionIsReportedNotAnAbort) {
  if (kSanitized)  // ASan reserves terabytes of shadow memory: no `ulimit -v` cap can hold it
    GTEST_SKIP() << "an address-space cap cannot run under AddressSanitizer (debug preset); "
                    "the release build runs this case";
  // With the vector limit lifted, writing the doubling vector to the trace exhausts a 400 MB
  // address space: an error with exit 1, not std::bad_alloc and exit 134.
  std::string p = write("dblm.acm", "class Main(simulator) private v := [1] end v = [v, v] end\n");
  Result r = sh("ulimit -v 400000; exec timeout 100 '" + std::string(ACUMEN_CLI) + "' run " + p +
                " --max-vector-length 1e12 --trace '" + (kTmp / "dbl.csv").string() + "'");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("out of memory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << r.err;
  fs::remove(kTmp / "dbl.csv");
}

}  // namespace

namespace {

// --- NaN -------------------------------------------------------------------------------------

TEST(Robust, NaNInAStateVariableBlamesTheEquationThatMadeIt) {
  // Before: the error pointed at the declaration `x' := 0` (traditional), at 1:1 (dopri45),
  // or rk4 ran to the end with NaN and exit 0; bdf crept towards the NaN with 10^7 steps that
  // no longer advanced time (over a minute).
  std::string p = write("nan.acm",
                        "class Main(simulator)\n  private x := 1; x' := 0 end\n"
                        "  x' = sqrt(1 - simulator.time * 10);\n  simulator.endTime := 1\nend\n");
  for (const char* sem : {"traditional", "forward-euler", "rk4", "dopri45", "bdf"}) {
    Result r = cli("run " + p + " --semantics " + sem);
    EXPECT_EQ(r.code, 1) << sem << "\n" << r.err;
    EXPECT_NE(r.err.find("nan.acm:3:3: error:"), std::string::npos) << sem << "\n" << r.err;
    EXPECT_NE(r.err.find("object #0 : Main, field x"), std::string::npos) << sem << "\n" << r.err;
  }
  Result b = cli("run " + p + " --semantics bdf");
  EXPECT_NE(b.err.find("bdf: the derivative is not finite at t = 0.1"), std::string::npos) << b.err;
  Result t = cli("run " + p);
  EXPECT_NE(t.err.find("NaN or infinity reached the state variable x of #0 : Main: this "
                       "equation made its derivative NaN (at time 0.1"),
            std::string::npos)
      << t.err;
}

}  // namespace
