// FrameBuilder::check (acumen-cli run --check-3d; issue 17): every output row's `_3D` is
// validated by the renderer's rules, but a value that has not changed since it passed is not
// validated again, so a run with many static shapes does not pay for them on every row. The
// tests count the values check() validated (the fast path ran) and that it still finds an
// invalid value that appears late, in the object and at the time it appears.
#include <gtest/gtest.h>

#include "core/scene/frames.h"
#include "core/sim/simulation.h"
#include "tests/core/sim_helpers.h"

using namespace acumen;

namespace {

// Runs `model` under Traditional with check() on every output row; returns the rows seen.
struct Checked {
  size_t rows = 0;
  size_t checked = 0;
  bool ok = true;
  Diagnostic diag;
};

class CheckListener : public sim::RowListener {
 public:
  CheckListener(const CompiledModel& m, Checked& out) : builder_(m, "_3D"), out_(out) {}
  void onRow(const sim::RowView& row) override {
    ++out_.rows;
    if (out_.ok && !builder_.check(row, out_.diag)) out_.ok = false;
    out_.checked = builder_.checkedValues();
  }

 private:
  scene::FrameBuilder builder_;
  Checked& out_;
};

Checked runChecked(const std::string& model) {
  Checked out;
  auto r = acumen::testing::compileOnly(model);
  EXPECT_TRUE(r->model) << r->diagText();
  if (!r->model) return out;
  sim::Simulation simulation(*r->model, *sim::registry().find("traditional"));
  CheckListener listener(*r->model, out);
  simulation.addListener(&listener);
  simulation.run();
  return out;
}

const char* kStatic =
    "class Ball(i)\n"
    "  private _3D := [\"Sphere\", [i, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]] end\n"
    "end\n"
    "class Main(simulator)\n"
    "  private mode := 0; _3DView := [[0, -10, 0], [0, 0, 0]] end\n"
    "  if mode == 0 for i = 1:100 create Ball(i) end; mode := 1 end;\n"
    "  simulator.endTime := 1\n"
    "end\n";

}  // namespace

TEST(SceneCheck, UnchangedValuesAreValidatedOnce) {
  Checked c = runChecked(kStatic);
  ASSERT_TRUE(c.ok) << c.diag.message;
  EXPECT_GT(c.rows, 100u);  // endTime 1 at the default step 0.01
  // 100 balls' `_3D` and Main's `_3DView`: each once, not once per row.
  EXPECT_EQ(c.checked, 101u);
}

TEST(SceneCheck, AChangingValueIsValidatedOnEveryRow) {
  Checked c = runChecked(
      "class Main(simulator)\n"
      "  private x := 0; x' := 1; _3D := [] end\n"
      "  x' = 1;\n"
      "  _3D = [\"Sphere\", [x, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]];\n"
      "  simulator.endTime := 1\n"
      "end\n");
  ASSERT_TRUE(c.ok) << c.diag.message;
  // x changes in every continuous row; the first rows may repeat a value.
  EXPECT_GE(c.checked, c.rows - 3);
}

TEST(SceneCheck, AnInvalidValueThatAppearsLateIsFound) {
  Checked c = runChecked(
      "class Ball(i)\n"
      "  private t := 0; t' := 1;\n"
      "    _3D := [\"Sphere\", [i, 0, 0], 0.1, [1, 0, 0], [0, 0, 0]] end\n"
      "  t' = 1;\n"
      "  if t > 0.5 && i == 7 _3D := [\"Sphere\", [i, 0], 0.1, [1, 0, 0], [0, 0, 0]] end\n"
      "end\n"
      "class Main(simulator)\n"
      "  private mode := 0 end\n"
      "  if mode == 0 for i = 1:10 create Ball(i) end; mode := 1 end;\n"
      "  simulator.endTime := 1\n"
      "end\n");
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.diag.message.find("the position is [7, 0]"), std::string::npos) << c.diag.message;
  EXPECT_NE(c.diag.message.find("object #0.7 : Ball"), std::string::npos) << c.diag.message;
  EXPECT_NE(c.diag.message.find("at time 0.5"), std::string::npos) << c.diag.message;
}
