// acumen-cli run and semantics, through the real binary.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

namespace {

struct Result {
  int status;
  std::string out;
};

Result sh(const std::string& cmd) {
  Result r{0, {}};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string tmp(const std::string& name) {
  return std::string(ACUMEN_BINARY_DIR) + "/cli_run_" + name;
}

std::string write(const std::string& name, const std::string& text) {
  std::string path = tmp(name);
  std::ofstream(path) << text;
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kCli = ACUMEN_CLI;

const char* kBall =
    "class Ball(x)\n  private x' := 0; x'' := 0; mode := \"Fly\"; p := [0, 0, 1]; s := 0; c := 0 "
    "end\n"
    "  x'' = -9.81;\n  if x < 0 && x' < 0  x' := -0.9*x'  end\nend\n"
    "class Main(simulator)\n  private b := create Ball(1) end\n  b.s := b;  b.c := type(Ball);\n"
    "  simulator.endTime := 1\nend\n";

}  // namespace

TEST(CliRun, SemanticsListsTheRegistry) {
  Result r = sh(kCli + " semantics");
  EXPECT_EQ(r.status, 0);
  for (const char* id :
       {"traditional", "forward-euler", "sequential-2012", "reference", "experimental", "original"})
    EXPECT_NE(r.out.find(id), std::string::npos) << id << "\n" << r.out;
}

TEST(CliRun, FinalJsonContract) {
  std::string f = write("ball.acm", kBall);
  Result r = sh(kCli + " run " + f + " --final-json 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["time"].get<double>(), 1.0000000000000007);
  ASSERT_EQ(j["objects"].size(), 3u);
  EXPECT_EQ(j["objects"][1]["id"], "#0.0");
  EXPECT_TRUE(j["objects"][1]["fields"]["time"].is_number_float());
  const auto& ball = j["objects"][2];
  EXPECT_EQ(ball["id"], "#0.1");
  EXPECT_EQ(ball["class"], "Ball");
  EXPECT_EQ(ball["fields"]["mode"], "Fly");
  EXPECT_EQ(ball["fields"]["p"], nlohmann::json::parse("[0, 0, 1]"));
  EXPECT_TRUE(ball["fields"]["p"][0].is_number_integer());
  EXPECT_EQ(ball["fields"]["s"]["ref"], "#0.1");
  EXPECT_EQ(ball["fields"]["c"]["class"], "Ball");
  EXPECT_TRUE(ball["fields"]["x'"].is_number_float());
}

TEST(CliRun, CsvTraceAndOverrides) {
  std::string f = write("ball2.acm", kBall);
  std::string csv = tmp("ball2.csv");
  Result r = sh(kCli + " run " + f + " --trace " + csv + " --end-time 0.1 --time-step 0.05");
  ASSERT_EQ(r.status, 0) << r.out;
  std::istringstream in(slurp(csv));
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("time,(#0 : Main).b,", 0), 0u) << header;
  EXPECT_NE(header.find("(#0.1 : Ball).x'"), std::string::npos);
  EXPECT_NE(header.find("(#0.1 : Ball).p[2]"), std::string::npos);
  std::vector<std::string> times;
  while (std::getline(in, line)) times.push_back(line.substr(0, line.find(',')));
  EXPECT_EQ(times, (std::vector<std::string>{"0.0", "0.05", "0.1", "0.15000000000000002"}));
}

// Under the reference semantics a model that writes simulator.endTime and .timeStep in every
// step (the 2015 style: `simulator.endTime+ = 5`) still stops where the command line says: the
// pinned writes are dropped and so never keep the discrete phase from its fixed point.
TEST(CliRun, OverridesHoldUnderReferenceSemantics) {
  std::string f = write("ref_override.acm",
                        "model Main(simulator) =\ninitially\n  x = 0, x' = 1\nalways\n  x' = 1,\n"
                        "  simulator.endTime+ = 5,\n  simulator.timeStep+ = 0.01\n");
  for (const char* sem : {"reference-2014", "reference-2015"}) {
    Result r = sh(kCli + " run " + f + " --semantics " + sem +
                  " --end-time 0.5 --time-step 0.125 --final-json");
    ASSERT_EQ(r.status, 0) << sem << "\n" << r.out;
    EXPECT_NE(r.out.find("\"endTime\": 0.5"), std::string::npos) << sem << "\n" << r.out;
    EXPECT_NE(r.out.find("\"timeStep\": 0.125"), std::string::npos) << sem << "\n" << r.out;
  }
}

// --no-kernels runs the tree walk alone; the kernels must not change a bit of the trace.
TEST(CliRun, NoKernelsGivesTheSameTrace) {
  std::string f = write("ball4.acm", kBall);
  std::string a = tmp("ball4a.csv"), b = tmp("ball4b.csv");
  Result r1 = sh(kCli + " run " + f + " --trace " + a + " --end-time 1");
  Result r2 = sh(kCli + " run " + f + " --trace " + b + " --end-time 1 --no-kernels");
  ASSERT_EQ(r1.status, 0) << r1.out;
  ASSERT_EQ(r2.status, 0) << r2.out;
  EXPECT_GT(slurp(a).size(), 1000u);
  EXPECT_EQ(slurp(a), slurp(b));
}

TEST(CliRun, NoNativeGivesTheSameFinalStore) {
  // Long enough (1000 steps) for the kernels to become native code by default.
  std::string f = write("ball5.acm", kBall);
  Result r1 = sh(kCli + " run " + f + " --end-time 10 --final-json");
  Result r2 = sh(kCli + " run " + f + " --end-time 10 --final-json --no-native");
  ASSERT_EQ(r1.status, 0) << r1.out;
  ASSERT_EQ(r2.status, 0) << r2.out;
  EXPECT_NE(r1.out.find("\"time\""), std::string::npos);
  EXPECT_EQ(r1.out, r2.out);
}

// --engine chooses the engine as a run option (core reads no environment variable); --stats
// prints the kernel report, so each engine is seen to run: lanes under kernels, native code
// under native, no kernel at all under reference. Every engine gives the same final store.
TEST(CliRun, EngineOptionChoosesTheEngineAndStatsShowsIt) {
  std::string f = write("ball6.acm", kBall);
  auto final = [&](const std::string& flags) {
    return sh(kCli + " run " + f + " --end-time 10 --final-json " + flags);
  };
  Result native = final("--engine native --stats");
  Result kernels = final("--engine kernels --stats");
  Result reference = final("--engine reference --stats");
  ASSERT_EQ(native.status, 0) << native.out;
  ASSERT_EQ(kernels.status, 0) << kernels.out;
  ASSERT_EQ(reference.status, 0) << reference.out;
  EXPECT_NE(native.out.find("native code"), std::string::npos) << native.out;
  EXPECT_NE(kernels.out.find(" lanes, "), std::string::npos) << kernels.out;
  EXPECT_EQ(kernels.out.find("native code"), std::string::npos) << kernels.out;
  EXPECT_EQ(reference.out.find(" lanes, "), std::string::npos) << reference.out;
  EXPECT_NE(reference.out.find("continuous: kernels off, "), std::string::npos) << reference.out;
  EXPECT_NE(reference.out.find("(engine reference "), std::string::npos) << reference.out;
  // Under kernels: which path ran each class's lanes.
  EXPECT_NE(kernels.out.find("Ball continuous: "), std::string::npos) << kernels.out;
  EXPECT_NE(kernels.out.find("(threaded "), std::string::npos) << kernels.out;  // one ball
  Result plain = final("");  // the default is native, without a report
  ASSERT_EQ(plain.status, 0) << plain.out;
  EXPECT_EQ(plain.out.find(" lanes, "), std::string::npos);
  // The reports go to stderr; the final stores are equal.
  auto store = [](const std::string& out) { return out.substr(out.find('{')); };
  EXPECT_EQ(store(native.out), store(plain.out));
  EXPECT_EQ(store(kernels.out), store(plain.out));
  EXPECT_EQ(store(reference.out), store(plain.out));
  // The old spellings stay: --no-kernels, --no-native, and the environment variables.
  EXPECT_EQ(final("--no-kernels --stats").out.find(" lanes, "), std::string::npos);
  EXPECT_EQ(final("--no-native --stats").out.find("native code"), std::string::npos);
  Result env = sh("ACUMEN_NO_KERNELS=1 ACUMEN_KERNEL_STATS=1 " + kCli + " run " + f +
                  " --end-time 10 --final-json");
  ASSERT_EQ(env.status, 0) << env.out;
  EXPECT_EQ(env.out.find(" lanes, "), std::string::npos) << env.out;
  Result envStats = sh("ACUMEN_KERNEL_STATS=1 " + kCli + " run " + f + " --end-time 10");
  EXPECT_NE(envStats.out.find("native code"), std::string::npos) << envStats.out;
  EXPECT_EQ(sh(kCli + " run " + f + " --engine fast").status, 2);
  EXPECT_EQ(sh(kCli + " run " + f + " --engine").status, 2);
}

TEST(CliRun, JsonLinesTrace) {
  std::string f = write("ball3.acm", kBall);
  std::string out = tmp("ball3.jsonl");
  Result r = sh(kCli + " run " + f + " --trace " + out + " --format json --end-time 0.02");
  ASSERT_EQ(r.status, 0) << r.out;
  std::istringstream in(slurp(out));
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    EXPECT_TRUE(j["objects"].is_array());
    ++n;
  }
  EXPECT_EQ(n, 4);  // the first fixed point and three continuous rows
}

TEST(CliRun, RunTimeErrorExitsOneAndKeepsRows) {
  std::string f = write("bad.acm",
                        "class Main(simulator)\n  private t := 0; t' := 1; y := 0 end\n"
                        "  if t > 0.5  y = [1] + \"a\"  end\nend\n");
  std::string csv = tmp("bad.csv");
  Result r = sh(kCli + " run " + f + " --trace " + csv);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(f + ":3:19: error: operator + is not defined"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(at time 0.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("object #0 : Main, field y)"), std::string::npos) << r.out;
  std::string text = slurp(csv);
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 50);
}

TEST(CliRun, StaticErrorsAndUsage) {
  std::string f = write("static.acm", "class Main(simulator)\n  x = 1\nend\n");
  Result r = sh(kCli + " run " + f);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(f + ":2:3: error: variable x not declared"), std::string::npos) << r.out;
  EXPECT_EQ(sh(kCli + " run " + f + " --semantics nope").status, 2);
  EXPECT_EQ(sh(kCli + " run").status, 2);
  EXPECT_EQ(sh(kCli + " run " + f + " --format xml").status, 2);
  EXPECT_EQ(sh(kCli + " run /nonexistent/file.acm").status, 2);
}

TEST(CliRun, SigintLeavesCompleteRows) {
  std::string f =
      write("long.acm",
            "class Main(simulator)\n  private x := 0; x' := 1; b := create B() end\n"
            "  simulator.endTime := 100000.0\nend\nclass B() private v := [1, 2] end end\n");
  std::string csv = tmp("long.csv");
  pid_t pid = fork();
  if (pid == 0) {
    execl(kCli.c_str(), kCli.c_str(), "run", f.c_str(), "--trace", csv.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  std::string text = slurp(csv);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::istringstream in(text);
  std::string header, line;
  std::getline(in, header);
  auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  size_t rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(commas(line), commas(header));
    ++rows;
  }
  EXPECT_GT(rows, 10u);
}

// DIALECT-2015 4.4: --snapshots adds the step counter and the fixed-point stores; 2015 stores
// carry the `type` field.
TEST(CliRun, SnapshotsContract) {
  std::string f = write("snap_ball.acm",
                        "class Ball(x)\n  private x' := 0; x'' := 0 end\n  x'' = -9.81;\n"
                        "  if x < 0 && x' < 0  x' := -0.9*x'  end\nend\n"
                        "class Main(simulator)\n  private b := create Ball(1) end\n"
                        "  simulator.endTime := 1\nend\n");
  Result r =
      sh(kCli + " run " + f + " --final-json --snapshots --semantics reference-2015 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("step"));
  ASSERT_TRUE(j["snapshots"].is_array());
  ASSERT_FALSE(j["snapshots"].empty());
  EXPECT_LE(j["snapshots"].size(), 4u);
  EXPECT_EQ(j["snapshots"][0]["step"], 0);
  EXPECT_EQ(j["snapshots"][0]["time"].get<double>(), 0.0);
  EXPECT_EQ(j["time"].get<double>(), 1.0);  // 64 steps of 2^-6, ending at a fixed point
  EXPECT_EQ(j["objects"][2]["fields"]["type"]["class"], "Ball");
  Result t = sh(kCli + " run " + f + " --final-json --snapshots 2>/dev/null");
  ASSERT_EQ(t.status, 0) << t.out;
  auto k = nlohmann::json::parse(t.out);
  EXPECT_EQ(k["snapshots"][0]["step"], 0);  // Legacy rule: the first fixed point counts
  EXPECT_FALSE(k["objects"][2]["fields"].contains("type"));
  Result u = sh(kCli + " semantics");
  EXPECT_NE(u.out.find("reference-2014"), std::string::npos);
  EXPECT_NE(u.out.find("reference-2015"), std::string::npos);
}
