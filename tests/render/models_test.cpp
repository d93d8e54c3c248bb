// Golden images of the paper's visual models (examples/), rendered the way the IDE does: run
// the model into a Trace, turn the row at a time into a Scene (FrameBuilder), draw it
// offscreen. Each test also checks what the picture must contain, from the model's text.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "core/scene/frames.h"
#include "core/sim/pipeline.h"
#include "core/sim/simulation.h"
#include "core/sim/trace.h"
#include "tests/render/render_test_util.h"

namespace acumen::render {
namespace {

using scene::ShapeKind;

struct ModelRun {
  SourceFile source;
  std::optional<CompiledModel> model;
  sim::Trace trace;
  std::string error;
};

// Simulates examples/<name>.acm with Traditional to its end time.
std::unique_ptr<ModelRun> simulate(const std::string& name) {
  auto r = std::make_unique<ModelRun>();
  const std::string path = std::string(ACUMEN_SOURCE_DIR) + "/examples/" + name + ".acm";
  if (!SourceFile::load(path, r->source, &r->error)) return r;
  Diagnostics d;
  r->model = compile(r->source, d);
  if (!r->model) {
    r->error = renderDiagnostics(r->source, d.all());
    return r;
  }
  const sim::Semantics* sem = sim::registry().find("traditional");
  if (!sem) {
    r->error = "no traditional semantics";
    return r;
  }
  sim::Simulation s(*r->model, *sem);
  s.addListener(&r->trace);
  if (s.run() != sim::RunStatus::Finished)
    r->error = s.error() ? renderDiagnostic(r->source, *s.error()) : "run did not finish";
  return r;
}

// The row a frame at t shows (the rule acumen-cli render and the IDE use).
size_t rowAt(const sim::Trace& tr, double t) {
  return scene::nearestRow(tr.rowCount(), t, [&](size_t k) { return tr.time(k); });
}

class Models : public ::testing::Test {
 protected:
  static constexpr int kW = 320, kH = 240;
  OffscreenRenderer renderer{kW, kH};
  SceneGraph graph;

  // Builds the frame at time t, checks it against the golden model_<name>_t<t>.png.
  scene::Scene frame(ModelRun& run, const std::string& name, double t, bool golden = true) {
    scene::FrameBuilder fb(*run.model, std::string(ACUMEN_SOURCE_DIR) + "/examples/_3D");
    scene::Scene s;
    Diagnostic d;
    const size_t row = rowAt(run.trace, t);
    EXPECT_TRUE(fb.build(run.trace, row, s, d)) << d.message;
    const Image& img = renderer.render(graph, s);
    if (golden) {
      char tag[32];
      std::snprintf(tag, sizeof tag, "_t%g", t);
      EXPECT_TRUE(testing::matchesGolden(img, "model_" + name + tag));
    }
    return s;
  }
  static std::map<ShapeKind, int> kinds(const scene::Scene& s) {
    std::map<ShapeKind, int> m;
    for (const auto& sh : s.shapes) ++m[sh.kind];
    return m;
  }
  // The value of field `f` of the first object of class `cls` in `row`.
  static const Value* field(const sim::Trace& tr, size_t row, const std::string& cls,
                            const std::string& f) {
    for (size_t c = 0; c < tr.columnCount(); ++c) {
      const auto& col = tr.column(c);
      if (col.field == f && tr.objects()[col.object].className == cls) return tr.value(row, c);
    }
    return nullptr;
  }
};

#define SIMULATE(name)                           \
  auto run = simulate(name);                     \
  ASSERT_TRUE(run->error.empty()) << run->error; \
  ASSERT_TRUE(renderer.ok()) << renderer.error()

TEST_F(Models, Sphere) {
  SIMULATE("sphere");
  scene::Scene s = frame(*run, "sphere", 0.5);
  EXPECT_GE(kinds(s)[ShapeKind::Sphere], 1);
  for (const auto& sh : s.shapes)
    for (double c : sh.colour) EXPECT_TRUE(c >= 0 && c <= 1);  // colours up to 3 are clamped
}

TEST_F(Models, MovingSphereAtThreeTimes) {
  SIMULATE("moving_sphere");
  scene::Vec3 last{1e9, 1e9, 1e9};
  for (double t : {0.5, 1.5, 3.0}) {
    scene::Scene s = frame(*run, "moving_sphere", t);
    ASSERT_GE(s.shapes.size(), 1u);
    EXPECT_NE(s.shapes[0].position, last);  // it moves
    last = s.shapes[0].position;
  }
}

TEST_F(Models, DisplayBar) {
  SIMULATE("display_bar");
  scene::Scene s = frame(*run, "display_bar", 2);
  EXPECT_GE(kinds(s)[ShapeKind::Cylinder], 1);
  for (const auto& sh : s.shapes) EXPECT_GE(sh.size[1], 0);  // negative lengths: absolute
}

// The paper's cylinder between two points: its two ends, computed with the rotation of 10.5
// (QUIRK-11 included), are exactly p and q of the model.
TEST_F(Models, CylinderBetweenTwoPoints) {
  SIMULATE("cylinder");
  for (double t : {1.0, 3.0}) {
    scene::Scene s = frame(*run, "cylinder", t);
    ASSERT_EQ(s.shapes.size(), 1u);
    const scene::Shape& c = s.shapes[0];
    ASSERT_EQ(c.kind, ShapeKind::Cylinder);
    const size_t row = rowAt(run->trace, t);
    const Value* p = field(run->trace, row, "cylinder", "p");
    const Value* q = field(run->trace, row, "cylinder", "q");
    ASSERT_TRUE(p && q);
    const double half = c.size[1] / 2;
    const scene::Vec3 a = scene::toWorld(c, {0, half, 0}), b = scene::toWorld(c, {0, -half, 0});
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(a[i], p->elems()[i].asDouble(), 1e-9) << "t=" << t << " i=" << i;
      EXPECT_NEAR(b[i], q->elems()[i].asDouble(), 1e-9) << "t=" << t << " i=" << i;
    }
  }
}

// The bouncing ball beside its kinetic, potential and total energy bars, at four times.
TEST_F(Models, BouncingBallWithEnergyBarsAtFourTimes) {
  SIMULATE("bouncing_ball");
  for (double t : {0.3, 1.0, 2.0, 4.0}) {
    scene::Scene s = frame(*run, "bouncing_ball", t);
    auto k = kinds(s);
    EXPECT_EQ(k[ShapeKind::Sphere], 1) << t;
    EXPECT_EQ(k[ShapeKind::Cylinder], 3) << t;
  }
}

TEST_F(Models, Example3) {
  SIMULATE("example_3");
  scene::Scene s = frame(*run, "example_3", 2);
  EXPECT_GE(kinds(s)[ShapeKind::Sphere], 3);  // three masses
}

// Body, four rotors and four thrust arrows, seen through the model's `_3DView`.
TEST_F(Models, Quadcopter) {
  SIMULATE("quadcopter");
  scene::Scene s = frame(*run, "quadcopter", 3);
  EXPECT_TRUE(s.camera.custom);
  auto k = kinds(s);
  EXPECT_GE(k[ShapeKind::Box], 1);
  EXPECT_GE(k[ShapeKind::Cylinder], 8);  // rotors + arrow shafts
  EXPECT_GE(k[ShapeKind::Cone], 4);      // arrow heads
}

TEST_F(Models, Pendulum) {
  SIMULATE("pendulum");
  scene::Scene s = frame(*run, "pendulum", 1);
  EXPECT_GE(kinds(s)[ShapeKind::Sphere], 1);
}

TEST_F(Models, DoublePendulum) {
  SIMULATE("double_pendulum");
  scene::Scene s = frame(*run, "double_pendulum", 1);
  EXPECT_GE(kinds(s)[ShapeKind::Sphere], 2);
}

TEST_F(Models, Rod) {
  SIMULATE("rod");
  scene::Scene s = frame(*run, "rod", 2);
  EXPECT_GE(s.shapes.size(), 2u);
}

// Every example with `_3D` turns every one of its rows into a valid frame.
TEST_F(Models, EveryRowOfEveryExampleIsAValidFrame) {
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(ACUMEN_SOURCE_DIR) + "/examples")) {
    if (e.path().extension() != ".acm") continue;
    const std::string name = e.path().stem().string();
    auto run = simulate(name);
    if (!run->error.empty()) {
      ADD_FAILURE() << name << ": " << run->error;
      continue;
    }
    scene::FrameBuilder fb(*run->model, std::string(ACUMEN_SOURCE_DIR) + "/examples/_3D");
    scene::Scene s;
    Diagnostic d;
    for (size_t row = 0; row < run->trace.rowCount(); ++row)
      if (!fb.build(run->trace, row, s, d)) {
        ADD_FAILURE() << name << " row " << row << ": " << renderDiagnostic(run->source, d);
        break;
      }
  }
}

// Objects created mid-run appear, terminated ones disappear (10.9), through the whole path.
TEST_F(Models, ObjectsAppearAndDisappear) {
  auto run = std::make_unique<ModelRun>();
  ASSERT_TRUE(
      SourceFile::load(std::string(ACUMEN_SOURCE_DIR) + "/tests/data/golden/models/appear.acm",
                       run->source, &run->error));
  Diagnostics d;
  run->model = compile(run->source, d);
  ASSERT_TRUE(run->model);
  sim::Simulation sim(*run->model, *sim::registry().find("traditional"));
  sim.addListener(&run->trace);
  ASSERT_EQ(sim.run(), sim::RunStatus::Finished);
  scene::Scene a = frame(*run, "appear", 0.25, false);
  EXPECT_EQ(graph.shapeCount(), 1u);
  scene::Scene b = frame(*run, "appear", 0.75, false);
  EXPECT_EQ(graph.shapeCount(), 2u);
  const osg::MatrixTransform* second = graph.nodeOf(b.shapes[1].id);
  scene::Scene c = frame(*run, "appear", 1.25, false);
  ASSERT_EQ(graph.shapeCount(), 1u);
  EXPECT_EQ(c.shapes[0].position[0], 1.0);          // the one created later is left
  EXPECT_EQ(graph.nodeOf(c.shapes[0].id), second);  // and its node was reused
}

}  // namespace
}  // namespace acumen::render
