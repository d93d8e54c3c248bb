// The camera that frames the run (issue 14, item 2): every example with a `_3D` scene is run,
// the bounds of all its frames are gathered (core/scene/bounds.h, as the IDE does), and the
// frames at three times are drawn offscreen. What OSG itself computes for each shape's node
// must project inside the image, and the scene must fill a good part of it (framed, not lost
// in a corner). Models with `_3DView` keep their own camera; they must frame themselves too.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <osg/ComputeBoundsVisitor>

#include "core/scene/bounds.h"
#include "core/scene/frames.h"
#include "core/sim/model.h"
#include "core/sim/simulation.h"
#include "core/sim/trace.h"
#include "tests/render/render_test_util.h"

namespace acumen::render {
namespace {

namespace fs = std::filesystem;

struct ModelRun {
  SourceFile source;
  std::optional<CompiledModel> model;
  sim::Trace trace;
  std::string error;
};

void simulate(const fs::path& path, ModelRun& r) {
  if (!SourceFile::load(path.string(), r.source, &r.error)) return;
  Diagnostics d;
  r.model = compile(r.source, d);
  if (!r.model) {
    r.error = renderDiagnostics(r.source, d.all());
    return;
  }
  sim::Simulation s(*r.model, *sim::registry().find("traditional"));
  s.addListener(&r.trace);
  if (s.run() != sim::RunStatus::Finished)
    r.error = s.error() ? renderDiagnostic(r.source, *s.error()) : "run did not finish";
}

bool hasScene(const sim::Trace& t) {
  for (const auto& o : t.objects())
    if (o.column3D >= 0) return true;
  return false;
}

// Pixel-space box of what OSG draws for `node`.
struct Box2 {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(double x, double y) {
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  }
};

Box2 projected(const osg::Node& node, const osg::Matrixd& vpw) {
  osg::ComputeBoundsVisitor cbv;
  const_cast<osg::Node&>(node).accept(cbv);
  const osg::BoundingBox& bb = cbv.getBoundingBox();
  Box2 b;
  for (int k = 0; k < 8; ++k) {
    osg::Vec3d p = osg::Vec3d(bb.corner(k)) * vpw;
    b.add(p.x(), p.y());
  }
  return b;
}

class EveryExample : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryExample, IsFramedAtThreeTimes) {
  const fs::path path = fs::path(ACUMEN_SOURCE_DIR) / "examples" / (GetParam() + ".acm");
  ModelRun run;
  simulate(path, run);
  ASSERT_TRUE(run.error.empty()) << run.error;
  if (!hasScene(run.trace)) GTEST_SKIP() << "no _3D";
  const std::string objDir = (path.parent_path() / "_3D").string();
  scene::FrameBuilder fb(*run.model, objDir);
  scene::Bounds all;
  scene::Scene s;
  Diagnostic d;
  for (size_t row = 0; row < run.trace.rowCount(); ++row) {
    ASSERT_TRUE(fb.build(run.trace, row, s, d)) << d.message;
    scene::addScene(s, all);
  }
  const scene::Framing fit = scene::framingOf(all);
  ASSERT_TRUE(fit.ok) << fit.why;

  // A 4:3 frame (the goldens' and the CLI's) and a wide one like the IDE's 3D pane.
  for (auto [kW, kH] : {std::pair{320, 240}, std::pair{480, 200}}) {
    OffscreenRenderer renderer(kW, kH);
    ASSERT_TRUE(renderer.ok()) << renderer.error();
    SceneGraph graph;
    const double end = run.trace.time(run.trace.rowCount() - 1);
    for (double t : {0.0, end / 2, end}) {
      const size_t row =
          scene::nearestRow(run.trace.rowCount(), t, [&](size_t k) { return run.trace.time(k); });
      ASSERT_TRUE(fb.build(run.trace, row, s, d)) << d.message;
      s.showAxes = false;
      renderer.render(graph, s, &fit);
      const osg::Matrixd vpw =
          viewMatrix(s.camera, &fit, double(kW) / kH) * projectionMatrix(double(kW) / kH) *
          osg::Matrixd::translate(1, 1, 0) * osg::Matrixd::scale(kW / 2.0, kH / 2.0, 1);
      for (const scene::Shape& sh : s.shapes) {
        const osg::MatrixTransform* node = graph.nodeOf(sh.id);
        ASSERT_NE(node, nullptr);
        Box2 b = projected(*node, vpw);
        if (!(b.x0 <= b.x1)) continue;  // nothing drawn (an empty text)
        const std::string where = GetParam() + " " + std::to_string(kW) + "x" + std::to_string(kH) +
                                  " t=" + std::to_string(t) + ": " + shapeKindName(sh.kind) + " #" +
                                  std::to_string(sh.id.object) + "." + std::to_string(sh.id.index);
        EXPECT_GE(b.x0, -0.5) << where << " leaves on the left";
        EXPECT_LE(b.x1, kW + 0.5) << where << " leaves right";
        EXPECT_GE(b.y0, -0.5) << where << " leaves below";
        EXPECT_LE(b.y1, kH + 0.5) << where << " leaves above";
      }
    }
  }
  constexpr int kW = 320, kH = 240;
  SceneGraph graph;
  // Framed, not lost in a corner: what the run shows over time (every row, as OSG draws it)
  // spans a good part of the image. (A model whose scene spikes at one instant, as example_3's
  // energy bar does, is framed for that instant too: the fit covers the whole run.)
  Box2 whole;
  bool custom = false;
  for (size_t row = 0; row < run.trace.rowCount(); ++row) {
    ASSERT_TRUE(fb.build(run.trace, row, s, d)) << d.message;
    custom = custom || s.camera.custom;
    graph.update(s);
    const osg::Matrixd vpw = viewMatrix(s.camera, &fit, double(kW) / kH) *
                             projectionMatrix(double(kW) / kH) * osg::Matrixd::translate(1, 1, 0) *
                             osg::Matrixd::scale(kW / 2.0, kH / 2.0, 1);
    for (const scene::Shape& sh : s.shapes) {
      Box2 b = projected(*graph.nodeOf(sh.id), vpw);
      if (b.x0 <= b.x1) whole.add(b.x0, b.y0), whole.add(b.x1, b.y1);
    }
  }
  if (custom) return;  // `_3DView`: the model's own choice of distance
  EXPECT_GT(std::max((whole.x1 - whole.x0) / kW, (whole.y1 - whole.y0) / kH), 0.45)
      << GetParam() << " is lost in the frame: " << whole.x0 << ".." << whole.x1 << " x "
      << whole.y0 << ".." << whole.y1;
}

std::vector<std::string> examples() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(ACUMEN_SOURCE_DIR) / "examples"))
    if (e.path().extension() == ".acm") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

INSTANTIATE_TEST_SUITE_P(Examples, EveryExample, ::testing::ValuesIn(examples()),
                         [](const auto& p) { return p.param; });

// Bad input: nothing, NaN or infinitely large scenes fall back to the default camera.
TEST(Framing, FallsBackWithAReason) {
  scene::Bounds none;
  EXPECT_FALSE(scene::framingOf(none).ok);
  EXPECT_NE(scene::framingOf(none).why.find("no shapes"), std::string::npos);
  scene::Shape huge = testing::shape(scene::ShapeKind::Sphere, {0, 0, 0}, {1e300, 0, 0}, {1, 0, 0});
  scene::Bounds big;
  big.add(scene::shapeBounds(huge));
  EXPECT_FALSE(scene::framingOf(big).ok);
  EXPECT_NE(scene::framingOf(big).why.find("too large"), std::string::npos);
  scene::Bounds nan;
  nan.lo = {0, std::nan(""), 0};
  nan.hi = {1, 1, 1};
  EXPECT_FALSE(scene::framingOf(nan).ok);
  // A point still gets a camera.
  scene::Bounds point;
  point.add(scene::Vec3{2, 3, 4});
  scene::Framing f = scene::framingOf(point);
  ASSERT_TRUE(f.ok);
  EXPECT_GT(f.radius, 0);
  EXPECT_EQ(f.centre, (scene::Vec3{2, 3, 4}));
}

// A far-away, large scene is framed: it fills the image around its centre.
TEST(Framing, FarSceneFillsTheImage) {
  OffscreenRenderer renderer(200, 150);
  ASSERT_TRUE(renderer.ok()) << renderer.error();
  SceneGraph graph;
  scene::Scene s;
  s.showAxes = false;
  s.shapes.push_back(testing::shape(scene::ShapeKind::Sphere, {100, 50, 20}, {8, 0, 0}, {1, 0, 0}));
  scene::Bounds b;
  scene::addScene(s, b);
  scene::Framing fit = scene::framingOf(b);
  const Image& img = renderer.render(graph, s, &fit);
  testing::Blob blob = testing::blobNotBackground(img);
  // A red disc a third of the height across: the fit is the sphere around the shape's
  // axis-aligned box, sqrt(3) times the ball's own radius.
  EXPECT_GT(blob.count, 200L * 150 / 8);
  EXPECT_NEAR(blob.cx, 100, 3);
  EXPECT_NEAR(blob.cy, 75, 3);
  // Without the fit, the default camera sees nothing of it.
  const Image& plain = renderer.render(graph, s);
  EXPECT_EQ(testing::blobNotBackground(plain).count, 0);
}

// Axes reach past the scene; the grid spacing is a round number giving ~10 lines across it.
TEST(Framing, AxesAndGridScaleWithTheScene) {
  SceneGraph graph;
  scene::Framing fit;
  fit.ok = true;
  fit.centre = {0, 0, 40};
  fit.radius = 30;
  graph.setExtent(fit);
  EXPECT_NEAR(graph.axesLength(), 1.25 * 70, 1e-9);
  EXPECT_DOUBLE_EQ(graph.gridSpacing(), 5);
  EXPECT_FALSE(graph.gridVisible());  // optional: off until asked for
  graph.setGridVisible(true);
  EXPECT_TRUE(graph.gridVisible());
  fit.radius = 0.3;
  fit.centre = {0, 0, 0};
  graph.setExtent(fit);
  EXPECT_DOUBLE_EQ(graph.axesLength(), 10);  // small scenes keep the axes of 10.8
  EXPECT_NEAR(graph.gridSpacing(), 0.05, 1e-12);
  EXPECT_TRUE(graph.gridVisible());
}

}  // namespace
}  // namespace acumen::render
