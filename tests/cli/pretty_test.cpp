// `acumen-cli pretty --dialect 2013|2015` (issue 12 item 6): every example translated into the
// other dialect parses, prints back to itself, and simulates to the same final state as the
// original under the same semantics; constructs the other dialect cannot write are positioned
// errors with nothing printed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/lang/parser.h"
#include "core/support/source.h"
#include "tests/cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using cli_test::Result;

const fs::path kTmp = cli_test::tmpDir("pretty");

Result cli(const std::string& args) {
  return cli_test::runCli(kTmp, args);
}

std::string q(const fs::path& p) {
  return cli_test::quoted(p);
}

fs::path write(const std::string& name, const std::string& text) {
  return cli_test::writeFile(kTmp, name, text);
}

// The final store without the `_3D` fields when `drop3D` (a 2013 entry has five elements, the
// 2015 shape seven: the same scene, not the same value).
nlohmann::json finalState(const std::string& out, bool drop3D) {
  nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  if (drop3D && j.contains("objects"))
    for (auto& o : j["objects"])
      if (o.contains("fields")) o["fields"].erase("_3D");
  return j;
}

struct Example {
  fs::path path;
  acumen::Dialect dialect;
  std::string semantics;  // what the original runs with
};

std::vector<Example> examples() {
  std::vector<Example> out;
  for (const auto& e : fs::directory_iterator(fs::path(ACUMEN_SOURCE_DIR) / "examples")) {
    if (e.path().extension() != ".acm") continue;
    acumen::SourceFile src;
    std::string error;
    EXPECT_TRUE(acumen::SourceFile::load(e.path().string(), src, &error)) << error;
    acumen::FileHeader h = acumen::readFileHeader(src);
    out.push_back({e.path(), h.dialect, acumen::defaultSemanticsId(h)});
  }
  std::sort(out.begin(), out.end(),
            [](const Example& a, const Example& b) { return a.path < b.path; });
  return out;
}

}  // namespace

TEST(CliPretty, EveryExampleTranslatesBothWaysWithTheSameResults) {
  std::vector<Example> all = examples();
  ASSERT_GE(all.size(), 20u);
  size_t from2013 = 0, from2015 = 0;
  for (const Example& ex : all) {
    SCOPED_TRACE(ex.path.filename().string());
    bool is2013 = ex.dialect == acumen::Dialect::Acumen2013;
    (is2013 ? from2013 : from2015)++;
    const std::string target = is2013 ? "2015" : "2013";
    Result t = cli("pretty --dialect " + target + " " + q(ex.path));
    ASSERT_EQ(t.code, 0) << t.err;
    fs::path translated = write(ex.path.stem().string() + "." + target + ".acm", t.out);
    // A 2013 model moved to 2015 keeps its semantics by its #semantics line.
    if (is2013) {
      EXPECT_EQ(t.out.rfind("#semantics \"reference2013\"\n", 0), 0u);
    }

    // The translation is canonical in its new dialect: printing it again changes nothing.
    Result again = cli("pretty " + q(translated));
    ASSERT_EQ(again.code, 0) << again.err;
    EXPECT_EQ(again.out, t.out);

    // Same semantics, same final state (bit for bit: the JSON prints shortest round trips).
    std::string run = " --end-time 1 --final-json --semantics " + ex.semantics;
    Result a = cli("run " + q(ex.path) + run);
    Result b = cli("run " + q(translated) + run);
    ASSERT_EQ(a.code, 0) << a.err;
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_EQ(finalState(a.out, is2013), finalState(b.out, is2013));
  }
  EXPECT_GE(from2013, 15u);
  EXPECT_GE(from2015, 3u);
}

TEST(CliPretty, WhatTheOtherDialectCannotWriteIsAPositionedError) {
  auto m2013 = write("no2015.acm", R"(class Main(simulator)
  private v := [1]; then := 0; b := true; _3D := [] end
  b = b & true;
  _3D = v
end
)");
  Result r = cli("pretty --dialect 2015 " + q(m2013));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "");
  for (const char* want :
       {"no2015.acm:2:16: error: a vector of one element has no spelling in the 2015 dialect",
        "no2015.acm:2:21: error: the name 'then' (a reserved word there) has no spelling",
        "no2015.acm:3:7: error: the operator '&' (QUIRK-14) has no spelling",
        "no2015.acm:4:9: error: a _3D value that is not a literal list of shapes has no spelling"})
    EXPECT_NE(r.err.find(want), std::string::npos) << want << "\n" << r.err;

  auto m2015 = write("no2013.acm", R"(model Main(simulator) =
initially
  x = 1, p = create A()
always
  hypothesis "small" x < 2,
  claim x > 0,
  if p?x then x+ = 2 noelse
model A() = initially x = 0
)");
  r = cli("pretty --dialect 2013 " + q(m2015));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(r.out, "");
  for (const char* want : {"no2013.acm:5:3: error: 'hypothesis' has no spelling in the 2013",
                           "no2013.acm:6:3: error: the statement 'claim' has no spelling",
                           "no2013.acm:7:6: error: the field test '?' has no spelling"})
    EXPECT_NE(r.err.find(want), std::string::npos) << want << "\n" << r.err;

  EXPECT_EQ(cli("pretty --dialect 2014 " + q(m2015)).code, 2);

  // An undirected equation (DIALECT-2015 6.2) has no 2013 assignment: said at its left side.
  auto undirected = write("undirected.acm", R"(model Main(simulator) =
initially
  x = 1, x' = 0, x'' = 0, k = 4
always
  k = 4,
  x'' + k*x = 0
)");
  r = cli("pretty --dialect 2013 " + q(undirected));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.err.find("undirected.acm:6:3: error: an equation whose left side is not a variable "
                       "has no spelling in the 2013 dialect"),
            std::string::npos)
      << r.err;
}

// The shapes of the 2015 _3D syntax from the 2013 vectors: a cylinder's stored (radius,
// length) as named attributes (a literal `size` would be reversed, QUIRK-19), "transparent" as
// transparency 0.9, and the defaults left out.
TEST(CliPretty, ThreeDVectorsBecomeShapes) {
  auto m = write("shapes.acm", R"(class Main(simulator)
  private _3D := [] end
  _3D = [["Cylinder", [0, 0, 1], [0.1, 2], [1, 0, 0], [0, 0, 0]],
         ["Box", [0, 0, 0], [1, 1, 1], [0, 1, 0], [0, 0, 0], "transparent"],
         ["Text", [1, 2, 3], 0.5, [1, 1, 1], [0, 0, 0], "hi"]]
end
)");
  Result r = cli("pretty --dialect 2015 " + q(m));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Cylinder center = (0, 0, 1) radius = 0.1 length = 2 color = (1, 0, 0)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Box center = (0, 0, 0) size = (1, 1, 1) color = (0, 1, 0) rotation = (0, "
                       "0, 0) transparency = 0.9"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Text center = (1, 2, 3) size = 0.5 color = (1, 1, 1) rotation = (0, 0, "
                       "0) content = \"hi\""),
            std::string::npos)
      << r.out;
  // Back in 2013, the cylinder is the same vector again.
  fs::path t = write("shapes.2015.acm", r.out);
  Result back = cli("pretty --dialect 2013 " + q(t));
  ASSERT_EQ(back.code, 0) << back.err;
  EXPECT_NE(back.out.find("[\"Cylinder\", [0, 0, 1], [0.1, 2], [1, 0, 0], [0, 0, 0], \"Global\", "
                          "-1.0]"),
            std::string::npos)
      << back.out;
}
