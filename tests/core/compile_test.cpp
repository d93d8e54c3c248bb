// The compiler: slots, appended integration, fast-path flags, row fields.
#include "core/eval/program.h"
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

TEST(Compile, SlotsIntegrationAndRowFields) {
  auto r = compileOnly(
      "class Main(simulator)\n  private x := 0; x' := 1; s := \"a\"; _3D := [] end\n"
      "  if x < 0 && x' < 0  x' := -0.9*x'  end\nend\n");
  ASSERT_TRUE(r->model) << r->diagText();
  const CompiledModel& m = *r->model;
  const ClassInfo& c = m.classes[static_cast<size_t>(m.mainClass)];
  ASSERT_EQ(c.fields.size(), 5u);
  EXPECT_EQ(c.fields[0].str(), "simulator");
  ASSERT_EQ(c.integrations.size(), 1u);
  EXPECT_EQ(c.integrations[0].target, 1);
  EXPECT_EQ(c.integrations[0].source, 2);
  std::vector<std::string> row;
  for (const RowField& f : c.rowFields) row.push_back(m.nameStrings[static_cast<size_t>(f.name)]);
  EXPECT_EQ(row, (std::vector<std::string>{"_3D", "className", "s", "simulator", "x", "x'"}));
  EXPECT_TRUE(c.hasDerivative[1]);
  EXPECT_FALSE(c.hasDerivative[2]);
  // The guard compiles to unboxed boolean code over numeric comparisons.
  ASSERT_EQ(c.body.size(), 1u);
  const Node& guard = m.nodes[static_cast<size_t>(c.body[0].expr)];
  EXPECT_EQ(guard.op, NodeOp::And);
  EXPECT_TRUE(guard.flags & kNodeCond);
  EXPECT_EQ(m.guardAtomCount, 4u);  // two atoms, in each of the two body variants (4.4 and 2012)
  std::string listing = disassemble(m, m.mainClass);
  EXPECT_NE(listing.find("integrate slot 1 += slot 2 * h"), std::string::npos) << listing;
  const ClassInfo& sim = m.classes[static_cast<size_t>(m.simulatorClass)];
  row.clear();
  for (const RowField& f : sim.rowFields) row.push_back(m.nameStrings[static_cast<size_t>(f.name)]);
  EXPECT_EQ(row, (std::vector<std::string>{"className", "endTime", "expects", "observes",
                                           "resultType", "time"}));
}
