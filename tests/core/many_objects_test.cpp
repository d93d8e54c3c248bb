// 10^6 objects (issue 16, item 5): a million bouncing balls are admitted by the default
// live-object limit, keep their ids and order, and end where the physics puts them; objects
// created by doubling at one instant get the ids and order of spec 7.2.
#include <gtest/gtest.h>

#include <cstring>

#include "tests/core/sim_helpers.h"

namespace acumen {
namespace {

std::string ballsModel(int n, int steps) {
  return "class Ball(x)\n"
         "  private x' := 0; x'' := 0 end\n"
         "  x'' = -9.81;\n"
         "  if x < 0 && x' < 0  x' := -0.9*x'  end\n"
         "end\n"
         "class Main(simulator)\n"
         "  private made := false end\n"
         "  simulator.timeStep := 0.125;\n"
         "  simulator.endTime := " +
         std::to_string(steps) +
         " * 0.125;\n"
         "  if not(made)\n"
         "    for i = 0:" +
         std::to_string(n - 1) + "  create Ball(i/" + std::to_string(n) +
         ")  end;\n"
         "    made := true\n"
         "  end\n"
         "end\n";
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Spec 8 by hand for one ball, as many_balls_bench's hand loop: until the time passes the end
// time, the discrete phase (the bounce) and then x'' := -9.81; x' := x' + x''*h;
// x := x + x'*h, time := time + h.
struct Ball {
  double x, xd = 0, xdd = 0;
  int bounces = 0;
};
Ball byHand(double x0, int steps) {
  Ball b{x0};
  const double h = 0.125, end = steps * 0.125;
  for (double t = 0; !(t > end); t = t + h) {
    if (b.x < 0 && b.xd < 0) {
      b.xd = -0.9 * b.xd;
      ++b.bounces;
    }
    b.xdd = -9.81;
    b.xd = b.xd + b.xdd * h;
    b.x = b.x + b.xd * h;
  }
  return b;
}

void expectBallsEndByHand(int n, int steps) {
  auto r = testing::compileOnly(ballsModel(n, steps));
  ASSERT_TRUE(r->model) << r->diagText();
  sim::Simulation simulation(*r->model, *sim::registry().find("traditional"));
  ASSERT_EQ(simulation.run(), sim::RunStatus::Finished)
      << (simulation.error() ? simulation.error()->message : "");
  const Store& st = simulation.state().store();
  ASSERT_EQ(st.liveCount, static_cast<uint32_t>(n) + 2);  // Main and the simulator
  const int32_t cls = r->model->classIndex("Ball");
  const ClassInfo& c = r->model->classes[static_cast<size_t>(cls)];
  int32_t sx = -1, sxd = -1;
  for (size_t k = 0; k < c.fields.size(); ++k) {
    if (c.fields[k].str() == "x") sx = static_cast<int32_t>(k);
    if (c.fields[k].str() == "x'") sxd = static_cast<int32_t>(k);
  }
  const std::vector<uint32_t>& balls = st.children(Store::kMain);
  ASSERT_EQ(balls.size(), static_cast<size_t>(n) + 1);
  int wrong = 0, bounced = 0;
  for (int i = 0; i < n; ++i) {
    uint32_t o = balls[static_cast<size_t>(i) + 1];
    ASSERT_EQ(st.objects[o].cls, cls);
    Ball b = byHand(static_cast<double>(i) / n, steps);
    if (b.bounces > 0) ++bounced;
    if (!sameBits(st.slot(o, sx).asDouble(), b.x) || !sameBits(st.slot(o, sxd).asDouble(), b.xd))
      ++wrong;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(bounced, n / 2);  // most balls have bounced: the discrete branch ran too
  EXPECT_EQ(st.idText(balls.back()), "#0." + std::to_string(n));
}

TEST(ManyObjects, DefaultLimitAdmitsTenMillion) {
  EXPECT_GE(sim::RunLimits{}.maxLiveObjects, 10'000'000u);
}

TEST(ManyObjects, AMillionBallsEndWhereThePhysicsPutsThem) {
  expectBallsEndByHand(1'000'000, 12);
}

TEST(ManyObjects, ASmallRunEndsTheSame) {
  expectBallsEndByHand(1000, 12);
}

// A binary tree created at one instant, breadth first (store order is not id order): every
// node's children are in id order, and the live objects listed in id order are a pre-order
// walk of the tree.
TEST(ManyObjects, TreeCreatedAtOneInstantKeepsIdOrder) {
  auto r = testing::compileOnly(
      "class Node(depth)\n"
      "  private made := false end\n"
      "  if not(made) && depth < 12  create Node(depth + 1); create Node(depth + 1); made := true"
      "  end\n"
      "end\n"
      "class Main(simulator)\n"
      "  private root := create Node(1) end\n"
      "  simulator.endTime := 0.01\n"
      "end\n");
  ASSERT_TRUE(r->model) << r->diagText();
  sim::Simulation simulation(*r->model, *sim::registry().find("traditional"));
  ASSERT_EQ(simulation.run(), sim::RunStatus::Finished);
  const Store& st = simulation.state().store();
  EXPECT_EQ(st.liveCount, (1u << 12) - 1 + 2);
  std::vector<uint32_t> order;
  st.liveInIdOrder(order);
  std::vector<uint32_t> walk, stack{Store::kMain};
  while (!stack.empty()) {
    uint32_t o = stack.back();
    stack.pop_back();
    walk.push_back(o);
    const std::vector<uint32_t>& kids = st.children(o);
    for (size_t i = kids.size(); i-- > 0;) stack.push_back(kids[i]);
  }
  EXPECT_EQ(order, walk);
  // The last node in id order is the right-most leaf: #0.1.1.1 ... (11 ones after the root).
  std::string last = "#0.1";
  for (int d = 1; d < 12; ++d) last += ".1";
  EXPECT_EQ(st.idText(order.back()), last);
}

}  // namespace
}  // namespace acumen
