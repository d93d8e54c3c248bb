// acumen-cli run --compare: one model under several semantics, one trace with a column group
// per semantics, aligned at the union of the output times (app/cli/compare.h).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"

namespace {

using namespace cli_test;

// A ball dropped from 1 m; `e` integrates sqrt(x + 0.01), which is NaN once the ball is more
// than 1 cm inside the floor. Traditional notices the impact a step late (the ball is ~1.5 cm
// deep at t = 0.45), dopri45 locates it (~5e-11 deep).
constexpr const char* kBall = R"(class Main(simulator)
  private x := 1; x' := 0; x'' := 0; e := 0; e' := 0 end
  x'' = -9.81;
  e' = sqrt(x + 0.01);
  if (x < 0 && x' < 0) x' := -0.9 * x' end;
  simulator.endTime := 2
end
)";

// The same without the square root: every semantics reaches the end.
constexpr const char* kPlainBall = R"(class Main(simulator)
  private x := 1; x' := 0; x'' := 0 end
  x'' = -9.81;
  if (x < 0 && x' < 0) x' := -0.9 * x' end;
  simulator.endTime := 2
end
)";

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool q = false;
  for (char c : line) {
    if (c == '"') q = !q;
    if (c == ',' && !q) {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Csv readCsv(const fs::path& p) {
  Csv csv;
  std::istringstream in(slurp(p));
  std::string line;
  std::getline(in, line);
  csv.header = splitCsvLine(line);
  while (std::getline(in, line)) csv.rows.push_back(splitCsvLine(line));
  return csv;
}

TEST(CliCompare, ColumnGroupPerSemanticsAlignedAtTheUnionOfTimes) {
  fs::path dir = tmpDir("compare");
  fs::path model = writeFile(dir, "ball.acm", kPlainBall);
  fs::path trace = dir / "diff.csv";
  Result r = runCli(
      dir, "run " + quoted(model) + " --compare traditional,dopri45 --trace " + quoted(trace));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("traditional: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dopri45: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(trace.string() + ".traditional.part"));  // the parts are removed
  Csv csv = readCsv(trace);
  ASSERT_GT(csv.rows.size(), 200u);
  EXPECT_EQ(csv.header[0], "time");
  EXPECT_EQ(csv.header[1], "traditional:time");
  int tt = csv.col("traditional:time"), dt = csv.col("dopri45:time");
  int tx = csv.col("traditional:(#0 : Main).x"), dx = csv.col("dopri45:(#0 : Main).x");
  EXPECT_LT(tx, dt);  // the traditional group first, as listed
  double minT = 1, minD = 1;
  size_t both = 0, onlyDopri = 0;
  double prev = -1;
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.header.size());
    double t = std::stod(row[0]);
    EXPECT_GE(t, prev);  // sorted by time
    prev = t;
    bool hasT = !row[static_cast<size_t>(tt)].empty(), hasD = !row[static_cast<size_t>(dt)].empty();
    ASSERT_TRUE(hasT || hasD);
    if (hasT) {
      // An aligned row's times agree within 1e-9 (traditional's accumulate rounding).
      EXPECT_NEAR(std::stod(row[static_cast<size_t>(tt)]), t, 1e-9);
      minT = std::min(minT, std::stod(row[static_cast<size_t>(tx)]));
    }
    if (hasD) {
      EXPECT_NEAR(std::stod(row[static_cast<size_t>(dt)]), t, 1e-9);
      minD = std::min(minD, std::stod(row[static_cast<size_t>(dx)]));
    }
    both += hasT && hasD;
    onlyDopri += hasD && !hasT;
  }
  // Both runs output every 0.01 s; the located impacts are dopri45's own rows.
  EXPECT_GT(both, 190u);
  EXPECT_GE(onlyDopri, 2u);
  EXPECT_LT(minT, -0.01);  // traditional sinks centimetres into the floor
  EXPECT_GT(minD, -1e-6);  // dopri45 a fraction of a micrometre
}

TEST(CliCompare, AFailingSemanticsEndsItsColumnsAtTheErrorAndTheOthersGoOn) {
  fs::path dir = tmpDir("compare");
  fs::path model = writeFile(dir, "sink.acm", kBall);
  fs::path trace = dir / "fail.csv";
  Result r = runCli(
      dir, "run " + quoted(model) + " --compare traditional,dopri45 --trace " + quoted(trace));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("traditional: the run stopped at time 0.45"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("field e"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dopri45: "), std::string::npos) << r.err;
  Csv csv = readCsv(trace);
  int tt = csv.col("traditional:time"), dt = csv.col("dopri45:time");
  double lastT = 0, lastD = 0;
  for (const auto& row : csv.rows) {
    if (!row[static_cast<size_t>(tt)].empty()) lastT = std::stod(row[static_cast<size_t>(tt)]);
    if (!row[static_cast<size_t>(dt)].empty()) lastD = std::stod(row[static_cast<size_t>(dt)]);
  }
  EXPECT_NEAR(lastT, 0.45, 1e-9);
  EXPECT_DOUBLE_EQ(lastD, 2.0);
  EXPECT_DOUBLE_EQ(std::stod(csv.rows.back()[0]), 2.0);
}

TEST(CliCompare, JsonLinesArePerRunRowsTaggedWithTheSemantics) {
  fs::path dir = tmpDir("compare");
  fs::path model = writeFile(dir, "ball.acm", kPlainBall);
  fs::path trace = dir / "diff.jsonl";
  Result r = runCli(dir, "run " + quoted(model) + " --compare rk4,traditional --format json " +
                             "--trace " + quoted(trace));
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(slurp(trace));
  std::string line, last;
  std::map<std::string, int> rows;
  std::vector<std::string> order;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    std::string s = j.at("semantics");
    if (order.empty() || order.back() != s) order.push_back(s);
    ++rows[s];
    EXPECT_TRUE(j.contains("time"));
  }
  EXPECT_EQ(order, (std::vector<std::string>{"rk4", "traditional"}));
  EXPECT_GT(rows["rk4"], 190);
  EXPECT_GT(rows["traditional"], 190);
}

TEST(CliCompare, UsageErrors) {
  fs::path dir = tmpDir("compare");
  fs::path model = writeFile(dir, "ball.acm", kPlainBall);
  for (const char* args :
       {"--compare traditional", "--compare traditional,nosuch", "--compare rk4,rk4",
        "--compare rk4,traditional --semantics rk4", "--compare rk4,traditional --final-json"}) {
    Result r = runCli(dir, "run " + quoted(model) + " " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("--compare"), std::string::npos) << args << "\n" << r.err;
  }
}

TEST(CliCompare, FrontEndErrorsAreShownOnce) {
  fs::path dir = tmpDir("compare");
  fs::path model = writeFile(dir, "bad.acm", "class Main(simulator)\n  x = ;\nend\n");
  Result r = runCli(dir, "run " + quoted(model) + " --compare traditional,dopri45");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.acm:2:"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("bad.acm:2:"), r.err.rfind("bad.acm:2:")) << r.err;
  EXPECT_NE(r.err.find("dopri45: the model cannot run under this semantics (the same errors)"),
            std::string::npos)
      << r.err;
}

}  // namespace
