// Traces: columnar storage with lifetimes, CSV and JSON-lines writers, final-store JSON.
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {
const char* kLife =
    "class Main(simulator)\n  private n := 0; t := 0; t' := 1; b := create Ball([1, 2, 3]) end\n"
    "  if t > 0.015 && n == 0  create Ball([4, 5, 6]);  n := 1  end;\n"
    "  if t > 0.035 && n == 1  terminate b;  n := 2  end;\n"
    "  simulator.endTime := 0.05\nend\n"
    "class Ball(p) private x := 0; x' := 1; _3D := [] end\n  _3D = [\"Sphere\", p, 0.1, red, [0, "
    "0, 0]]\nend\n";
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(Trace, ColumnsLifetimesAndScene) {
  auto r = run(kLife);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  const sim::Trace& t = r->trace;
  // Columns: objects of the first row in id order, fields in name order.
  EXPECT_EQ(t.column(0).header, "(#0 : Main).b");
  EXPECT_EQ(t.column(1).header, "(#0 : Main).className");
  bool sawSimTime = false, sawBall2 = false;
  size_t ball2 = 0;
  for (size_t c = 0; c < t.columnCount(); ++c) {
    sawSimTime |= t.column(c).header == "(#0.0 : Simulator).time";
    if (t.column(c).header == "(#0.2 : Ball).x'") {
      sawBall2 = true;
      ball2 = c;
    }
    EXPECT_NE(t.column(c).header, "(#0.0 : Simulator).timeStep");
  }
  EXPECT_TRUE(sawSimTime);
  ASSERT_TRUE(sawBall2);
  EXPECT_EQ(t.value(0, ball2), nullptr);  // before #0.2 exists
  const auto& objs = t.objects();
  size_t b1 = 0;
  for (size_t i = 0; i < objs.size(); ++i)
    if (objs[i].id == "#0.1") b1 = i;
  EXPECT_LT(objs[b1].endRow, t.rowCount());  // terminated
  std::vector<sim::Trace::SceneItem> scene;
  t.sceneValues(t.rowCount() - 1, scene);
  ASSERT_EQ(scene.size(), 1u);
  EXPECT_EQ(objs[scene[0].object].id, "#0.2");
  EXPECT_EQ(formatValue(*scene[0].value),
            "[\"Sphere\", [4, 5, 6], 0.1, [1.0, 0.0, 0.0], [0, 0, 0]]");
}

TEST(Trace, CsvStreamsWithEmptyCellsAndVectorElements) {
  std::string path = std::string(ACUMEN_BINARY_DIR) + "/trace_test.csv";
  auto r = start(kLife);
  sim::CsvTraceWriter w(path);
  r->sim->addListener(&w);
  ASSERT_EQ(r->sim->run(), sim::RunStatus::Finished);
  std::string text = slurp(path);
  std::istringstream in(text);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(
      header.rfind("time,(#0 : Main).b,(#0 : Main).className,(#0 : Main).n,(#0 : Main).simulator,"
                   "(#0 : Main).t,(#0 : Main).t'",
                   0),
      0u)
      << header;
  EXPECT_NE(header.find("(#0.1 : Ball).p[2]"), std::string::npos);
  EXPECT_NE(header.find("(#0.2 : Ball).p[0]"), std::string::npos);  // added at the right end
  EXPECT_GT(header.find("(#0.2 : Ball)"), header.find("(#0.1 : Ball)"));
  EXPECT_EQ(first.rfind("0.0,#0.1,Main,", 0), 0u) << first;
  size_t cols = static_cast<size_t>(std::count(header.begin(), header.end(), ','));
  EXPECT_EQ(first.substr(first.size() - 3), ",,,");  // #0.2 does not exist yet
  size_t lines = 1;
  std::string l;
  while (std::getline(in, l)) {
    ++lines;
    bool q = false;
    size_t commas = 0;
    for (char c : l) {
      if (c == '"')
        q = !q;
      else if (c == ',' && !q)
        ++commas;
    }
    EXPECT_EQ(commas, cols) << l;
  }
  EXPECT_EQ(lines, r->trace.rowCount());
}

TEST(Trace, JsonLinesAndFinalStore) {
  std::string path = std::string(ACUMEN_BINARY_DIR) + "/trace_test.jsonl";
  auto r = start(kLife);
  sim::JsonLinesTraceWriter w(path);
  r->sim->addListener(&w);
  ASSERT_EQ(r->sim->run(), sim::RunStatus::Finished);
  w.onEnd();
  std::istringstream in(slurp(path));
  std::string l;
  size_t n = 0;
  while (std::getline(in, l)) {
    auto j = nlohmann::json::parse(l);
    EXPECT_TRUE(j.contains("time"));
    EXPECT_TRUE(j["objects"].is_array());
    ++n;
  }
  EXPECT_EQ(n, r->trace.rowCount());
  auto doc =
      nlohmann::json::parse(sim::finalStoreJson(*r->model, r->sim->state().store(), r->time()));
  EXPECT_EQ(doc["time"].get<double>(), r->time());
  EXPECT_EQ(doc["objects"][0]["id"], "#0");
  EXPECT_EQ(doc["objects"][0]["fields"]["b"]["ref"], "#0.1");
  EXPECT_TRUE(doc["objects"][0]["fields"]["n"].is_number_integer());
  EXPECT_EQ(doc["objects"][1]["class"], "Simulator");
  EXPECT_TRUE(doc["objects"][1]["fields"].contains("time"));
  EXPECT_EQ(doc["objects"][2]["id"], "#0.2");
  EXPECT_EQ(doc["objects"][2]["fields"]["p"], nlohmann::json::parse("[4, 5, 6]"));
  EXPECT_TRUE(doc["objects"][2]["fields"]["x"].is_number_float());
}
