// Runs the real acumen-cli binary: `sweep` rows, summary, exit statuses and bad input.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tests/cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using cli_test::Result;
using cli_test::slurp;

const fs::path kTmp = cli_test::tmpDir("sweep");

Result run(const std::string& args) {
  return cli_test::runCli(kTmp, args);
}

fs::path write(const std::string& name, const std::string& text) {
  return cli_test::writeFile(kTmp, name, text);
}

std::string q(const fs::path& p) {
  return cli_test::quoted(p);
}

const std::string kBall = R"(class Ball(h0)
  private h := h0; h' := 0; h'' := 0; e := 0.9 end
  h'' = -9.81;
  if h < 0 && h' < 0  h' := -e * h'  end
end
class Main(simulator)
  private b := create Ball(2); v := [1, 2, 3]; n := 0 end
  simulator.endTime := 2
end
)";

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(CliSweep, RowsSummaryAndJson) {
  auto m = write("ball.acm", kBall);
  fs::path csv = kTmp / "runs.csv", json = kTmp / "runs.jsonl";
  Result r = run("sweep " + q(m) + " --set b.h0=1,2 --set b.e=0.5,0.9 --measure peak='max(b.h)'" +
                 " --measure bounces=\"count(b.h' > 0.5)\" --out " + q(csv) + " --out " + q(json) +
                 " --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  auto rows = lines(slurp(csv));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], "run,b.h0,b.e,peak,bounces,status,message,end_time,wall_s");
  EXPECT_EQ(rows[1].rfind("0,1,0.5,1,", 0), 0u) << rows[1];  // the peak is the drop height
  EXPECT_EQ(rows[4].rfind("3,2,0.9,2,", 0), 0u) << rows[4];
  EXPECT_NE(rows[1].find(",pass,,"), std::string::npos);
  auto js = lines(slurp(json));
  ASSERT_EQ(js.size(), 4u);
  EXPECT_EQ(
      js[3].rfind("{\"run\":3,\"params\":{\"b.h0\":2,\"b.e\":0.9},\"measures\":{\"peak\":2", 0), 0u)
      << js[3];
  EXPECT_NE(r.out.find("runs: 4 of 4, passed 4, failed 0, errors 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("peak (max(b.h)): max 2 (run 2: b.h0=2, b.e=0.5)"), std::string::npos)
      << r.out;
  // --list names what --set accepts.
  r = run("sweep " + q(m) + " --list");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("b.h0 = 2  (create argument, line 7)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("b.e = 0.9  (initial value, line 2)"), std::string::npos) << r.out;
}

TEST(CliSweep, FailedRunsSetTheExitStatus) {
  auto m = write("fails.acm", kBall);
  fs::path csv = kTmp / "fails.csv";
  // Index 3 of a vector of three: a run-time error for n = 3 only.
  Result r = run("sweep " + q(m) + " --set Main.n=0:1:3 --measure x='v(n)' --require 'b.h < 3'" +
                 " --out " + q(csv));
  EXPECT_EQ(r.code, 64 + 1) << r.err;
  EXPECT_NE(r.err.find("1 of 4 runs failed"), std::string::npos) << r.err;
  auto rows = lines(slurp(csv));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_NE(rows[3].find(",pass,"), std::string::npos) << rows[3];
  EXPECT_NE(rows[4].find(",error,measure x ('v(n)') does not evaluate: index 3 out of bounds"),
            std::string::npos)
      << rows[4];
  r = run("sweep " + q(m) + " --set Main.n=0:1:2 --require 'b.h > 5'");
  EXPECT_EQ(r.code, 64 + 3);
  EXPECT_NE(r.out.find("--require 'b.h > 5' is false"), std::string::npos) << r.out;
}

TEST(CliSweep, BadInputIsAUsageError) {
  auto m = write("bad.acm", kBall);
  struct Case {
    std::string args, message;
  } cases[] = {
      {"--set b.mass=1", "the model sets no such value at creation; it can set:\n  b.h0 = 2"},
      {"--set Main.v=3", "the model gives it a vector of 3 ([1, 2, 3]), not a number (3)"},
      {"--set b.e=1:0:2", "the step of '1:0:2' is zero"},
      {"--set b.e=3:1:1", "the range '3:1:1' is empty"},
      {"--set b.e=0:1:1000 --set b.h0=0:1:1000", "more than 10^6; add --yes"},
      {"--set 'b.e=uniform(0,1)'", "a distribution needs --samples N"},
      {"--measure p='max(b.hh)'", "measure p ('max(b.hh)'): #0.1 : Ball has no field hh"},
      {"--measure 'max(b.h)'", "--measure needs NAME=EXPR"},
      {"--threads 0", "--threads needs a positive integer"},
      {"--plot runs.txt", "--plot writes a .png or .pdf file, not runs.txt"},
      {"--plot a.png --plot-size 10x10", "--plot-size needs WxH from 100x100"},
      {"--plot a.png --plot-measure nope", "--plot-measure nope: no --measure has that name"},
      {"--frobnicate", "unknown option '--frobnicate'"},
  };
  for (const Case& c : cases) {
    Result r = run("sweep " + q(m) + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  Result r = run("sweep " + q(write("broken.acm", "class Main(simulator) x = end")));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("broken.acm:1:"), std::string::npos) << r.err;
}

// `run --set` is one run of a sweep: the same final store, bit for bit, as the model written
// with the other values; a value that is not one value, or a name the model does not set, is
// a usage error naming it.
TEST(CliSweep, RunSetIsOneRunOfTheSweep) {
  auto m = write("one.acm", kBall);
  std::string edited = kBall;
  edited.replace(edited.find("create Ball(2)"), 14, "create Ball(1.25)");
  edited.replace(edited.find("e := 0.9"), 8, "e := 0.5");
  auto w = write("one_written.acm", edited);
  Result set = run("run " + q(m) + " --set b.h0=1.25 --set b.e=0.5 --final-json");
  Result written = run("run " + q(w) + " --final-json");
  ASSERT_EQ(set.code, 0) << set.err;
  ASSERT_EQ(written.code, 0) << written.err;
  EXPECT_EQ(set.out, written.out);
  Result plain = run("run " + q(m) + " --final-json");
  EXPECT_NE(plain.out, set.out);  // the values did change the run

  Result range = run("run " + q(m) + " --set b.e=0.1,0.2");
  EXPECT_EQ(range.code, 2);
  EXPECT_NE(range.err.find("b.e: one run takes one value, not '0.1,0.2'"), std::string::npos)
      << range.err;
  Result unknown = run("run " + q(m) + " --set b.mass=1");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("it can set:\n  b.h0 = 2"), std::string::npos) << unknown.err;
}

// Ctrl-C: the rows of the runs finished so far are in the file, each complete.
TEST(CliSweep, InterruptKeepsCompleteRows) {
  auto m = write("long.acm", R"(class Main(simulator)
  private x := 0; x' := 0; x'' := 0; k := 1 end
  x'' = -k * x;
  simulator.endTime := 20
end
)");
  fs::path csv = kTmp / "long.csv";
  std::string cmd = std::string("exec '") + ACUMEN_CLI + "' sweep " + q(m) +
                    " --set Main.k=1:1:100000 --threads 2 --no-native --out " + q(csv) +
                    " >/dev/null 2>" + q(kTmp / "long.err");
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for some rows, then interrupt.
  for (int i = 0; i < 200 && lines(slurp(csv)).size() < 5; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::string text = slurp(csv);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  auto rows = lines(text);
  ASSERT_GE(rows.size(), 5u);
  EXPECT_LT(rows.size(), 100001u);
  long last = -1;
  for (size_t i = 1; i < rows.size(); ++i) {
    long run = std::stol(rows[i]);
    EXPECT_GT(run, last) << rows[i];  // in run order
    last = run;
    EXPECT_NE(rows[i].find(",pass,,20."), std::string::npos) << rows[i];  // whole rows
    EXPECT_EQ(std::count(rows[i].begin(), rows[i].end(), ','), 5) << rows[i];
  }
  EXPECT_NE(slurp(kTmp / "long.err").find("interrupted after"), std::string::npos);
}

// A plan directory run chunk by chunk and collected gives the local sweep's rows, bit for bit;
// a plan for another version of the model is refused.
TEST(CliSweep, PlanChunksAndCollectEqualTheLocalSweep) {
  auto m = write("plan.acm", kBall);
  const std::string sweepArgs = " --set b.h0=1:0.5:3 --set b.e=0.5,0.9 --measure peak='max(b.h)'" +
                                std::string(" --measure n=\"count(b.h' > 0.5)\"");
  fs::path dir = kTmp / "plan";
  fs::remove_all(dir);
  Result r = run("sweep " + q(m) + sweepArgs + " --plan " + q(dir) + " --chunks 3");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("sweep --collect " + q(dir));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("3 of 3 chunks have not finished"), std::string::npos) << r.err;
  for (int i = 0; i < 3; ++i) {
    r = run("sweep --plan " + q(dir) + " --chunk " + std::to_string(i));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  r = run("sweep --plan " + q(dir) + " --chunk 3");
  EXPECT_EQ(r.code, 2);
  fs::path merged = kTmp / "merged.csv", local = kTmp / "local.csv";
  r = run("sweep --collect " + q(dir) + " --out " + q(merged));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("runs: 10 of 10"), std::string::npos) << r.out;
  ASSERT_EQ(run("sweep " + q(m) + sweepArgs + " --quiet --out " + q(local)).code, 0);
  auto a = lines(slurp(merged)), b = lines(slurp(local));
  ASSERT_EQ(a.size(), 11u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)  // all but the wall time
    EXPECT_EQ(a[i].substr(0, a[i].rfind(',')), b[i].substr(0, b[i].rfind(',')));
  std::ofstream(m, std::ios::app) << "// edited\n";
  r = run("sweep --plan " + q(dir) + " --chunk 0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("was planned for another version of"), std::string::npos) << r.err;
  r = run("sweep --collect " + q(dir));
  EXPECT_EQ(r.code, 1);
}

TEST(CliSweep, SlurmNotInstalledSubmitsNothing) {
  auto m = write("slurm.acm", kBall);
  fs::path dir = kTmp / "slurm-plan";
  fs::remove_all(dir);
  std::string cmd = "env PATH=/nonexistent '" + std::string(ACUMEN_CLI) + "' sweep " + q(m) +
                    " --set b.e=0.5,0.9 --slurm --plan " + q(dir) + " 2>" + q(kTmp / "s.err");
  int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(slurp(kTmp / "s.err").find("Slurm is not installed"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir));  // nothing written, nothing submitted
}

// The README's "Virtual testing" commands, and what physics says of their results.
TEST(CliSweep, ReadmeExamples) {
  const std::string ex = std::string(ACUMEN_SOURCE_DIR) + "/examples/";
  fs::path csv = kTmp / "bounces.csv";
  Result r = run("sweep '" + ex + "bouncing_ball_restitution.acm' --set b.e=0.5:0.05:0.95" +
                 " --measure bounces=\"count(b.h' > 0.5)\" --measure rebound='max(b.apex)'" +
                 " --require 'max(b.h) <= 2' --out " + q(csv));
  ASSERT_EQ(r.code, 0) << r.err;
  auto rows = lines(slurp(csv));
  ASSERT_EQ(rows.size(), 11u);
  for (size_t i = 1; i < rows.size(); ++i) {
    double e = std::stod(rows[i].substr(rows[i].find(',') + 1));
    std::vector<std::string> cells;
    std::istringstream in(rows[i]);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    // The first rebound of a drop from 2 m reaches 2 e^2 (a little less: the apex is sampled
    // every 10 ms and the impact is seen a step late).
    double rebound = std::stod(cells[3]);
    EXPECT_GT(rebound, 0.85 * 2 * e * e) << rows[i];
    EXPECT_LT(rebound, 2 * e * e) << rows[i];
    EXPECT_GE(std::stoi(cells[2]), 3) << rows[i];
  }
  fs::path pid = kTmp / "pid.csv";
  r = run("sweep '" + ex + "quadcopter.acm' --set q.pid.k_p=2:1:6 --set q.pid.k_d=1:1:4" +
          " --measure overshoot='max(q.quad.P(2)) - 1.5'" +
          " --measure settling='last(abs(q.quad.P(2) - 1.5) > 0.03)' --out " + q(pid));
  ASSERT_EQ(r.code, 0) << r.err;
  rows = lines(slurp(pid));
  ASSERT_EQ(rows.size(), 21u);
  EXPECT_NE(r.out.find("overshoot (max(q.quad.P(2)) - 1.5): max "), std::string::npos) << r.out;
}
