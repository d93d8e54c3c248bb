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

TEST(Compile, EachClassesSlotTableIsSizedByItsOwnFields) {
  // 20 000 classes of one field each (600 kB): every class kept a name -> slot table as large
  // as all the names of the model (40 s and 1.6 GB). Now each table holds the class's own
  // names, and a name of another class looks up kNoSlot.
  constexpr int kClasses = 20000;
  std::string text;
  for (int i = 0; i < kClasses; ++i)
    text += "class C" + std::to_string(i) + "() private f" + std::to_string(i) +
            " := " + std::to_string(i) + " end end\n";
  text += "class Main(simulator) private c := create C0() end end\n";
  auto r = compileOnly(text);
  ASSERT_TRUE(r->model) << r->diagText().substr(0, 2000);
  const CompiledModel& m = *r->model;
  ASSERT_GE(m.names.size(), static_cast<size_t>(kClasses));
  const int32_t f0 = m.nameId(Name{"f0", 0}), last = m.nameId(Name{"f19999", 0});
  ASSERT_GE(f0, 0);
  ASSERT_GE(last, 0);
  for (const ClassInfo& c : m.classes) {
    EXPECT_LE(c.slotByName.capacity(), std::max<size_t>(8, 2 * (c.fields.size() + 3)) * 2)
        << c.name;
    EXPECT_EQ(c.slotByName[static_cast<size_t>(m.nameId(Name{"className", 0}))], kSlotClassName);
  }
  const ClassInfo& c0 = m.classes[static_cast<size_t>(m.classIndex("C0"))];
  const ClassInfo& cLast = m.classes[static_cast<size_t>(m.classIndex("C19999"))];
  EXPECT_EQ(c0.slotByName[static_cast<size_t>(f0)], 0);
  EXPECT_EQ(c0.slotByName[static_cast<size_t>(last)], kNoSlot);
  EXPECT_EQ(cLast.slotByName[static_cast<size_t>(last)], 0);
  EXPECT_EQ(cLast.slotByName[static_cast<size_t>(f0)], kNoSlot);
  EXPECT_EQ(c0.slotByName[m.names.size() + 5], kNoSlot);
}
