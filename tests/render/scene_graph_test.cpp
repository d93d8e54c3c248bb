// The scene graph is updated in place (spec 10.9): nodes are reused, shapes appear and
// disappear with their objects, every change is shown, and large frames render.
#include "render/scene_graph.h"

#include <gtest/gtest.h>

#include <malloc.h>

#include <chrono>
#include <cmath>

#include "tests/render/render_test_util.h"

namespace acumen::render {
namespace {

using scene::ShapeKind;
using testing::blobNotBackground;
using testing::shape;

scene::Scene oneSphere(scene::Vec3 pos, uint32_t object = 1) {
  scene::Scene s;
  s.showAxes = false;
  s.shapes.push_back(shape(ShapeKind::Sphere, pos, {0.3, 0, 0}, {1, 0, 0}, {}, {}, object, 0));
  return s;
}

TEST(SceneGraph, NodesAreReusedWhenAShapeMoves) {
  SceneGraph g;
  g.update(oneSphere({0, 0, 0}));
  const osg::MatrixTransform* first = g.nodeOf({1, 0});
  ASSERT_NE(first, nullptr);
  g.update(oneSphere({1, 2, 3}));
  EXPECT_EQ(g.nodeOf({1, 0}), first);
  const osg::Vec3d t = first->getMatrix().getTrans();
  EXPECT_DOUBLE_EQ(t.x(), 1);
  EXPECT_DOUBLE_EQ(t.y(), 2);
  EXPECT_DOUBLE_EQ(t.z(), 3);
}

TEST(SceneGraph, ShapesAppearAndDisappearWithTheirObjects) {
  SceneGraph g;
  scene::Scene s = oneSphere({0, 0, 0}, 1);
  g.update(s);
  EXPECT_EQ(g.shapeCount(), 1u);
  s.shapes.push_back(shape(ShapeKind::Box, {1, 0, 0}, {1, 1, 1}, {0, 1, 0}, {}, {}, 2, 0));
  s.shapes.push_back(shape(ShapeKind::Box, {2, 0, 0}, {1, 1, 1}, {0, 1, 0}, {}, {}, 2, 1));
  g.update(s);  // object 2 created
  EXPECT_EQ(g.shapeCount(), 3u);
  const osg::MatrixTransform* keep = g.nodeOf({1, 0});
  s.shapes.erase(s.shapes.begin());  // object 1 terminated
  g.update(s);
  EXPECT_EQ(g.shapeCount(), 2u);
  EXPECT_EQ(g.nodeOf({1, 0}), nullptr);
  EXPECT_NE(g.nodeOf({2, 1}), nullptr);
  EXPECT_NE(keep, g.nodeOf({2, 0}));
  g.update(scene::Scene{});
  EXPECT_EQ(g.shapeCount(), 0u);
}

// 10.9: every change is shown exactly (2013 hid small size/colour changes; we do not).
TEST(SceneGraph, SmallChangesAreShown) {
  SceneGraph g;
  scene::Scene s = oneSphere({0, 0, 0});
  g.update(s);
  const osg::Matrixd before = g.nodeOf({1, 0})->getMatrix();
  s.shapes[0].size[0] = 0.3001;
  g.update(s);
  const osg::Matrixd after = g.nodeOf({1, 0})->getMatrix();
  EXPECT_NEAR(after(0, 0) / before(0, 0), 0.3001 / 0.3, 1e-9);
}

TEST(SceneGraph, KindAndColourChangesInPlace) {
  OffscreenRenderer r(160, 120);
  ASSERT_TRUE(r.ok()) << r.error();
  SceneGraph g;
  scene::Scene s = oneSphere({0, 0, 0});
  const Image a = r.render(g, s);
  const osg::MatrixTransform* node = g.nodeOf({1, 0});
  s.shapes[0].kind = ShapeKind::Box;
  s.shapes[0].size = {0.6, 0.6, 0.6};
  s.shapes[0].colour = {0, 0, 1};
  const Image& b = r.render(g, s);
  EXPECT_EQ(g.nodeOf({1, 0}), node);
  const uint8_t* p = b.pixel(80, 60);
  EXPECT_GT(p[2], p[0] + 50);                                         // now blue
  EXPECT_GT(blobNotBackground(b).count, blobNotBackground(a).count);  // a box covers more
}

TEST(SceneGraph, TextChangesAreShown) {
  OffscreenRenderer r(200, 100);
  SceneGraph g;
  scene::Scene s;
  s.showAxes = false;
  s.camera = {true, {0, -5, 0}, {0, 0, 0}};
  s.shapes.push_back(shape(ShapeKind::Text, {-1.5, 0, 0}, {0.5, 0, 0}, {0, 0, 0},
                           {3.14159265358979 / 2, 0, 0}, "1"));
  const long one = blobNotBackground(r.render(g, s)).count;
  s.shapes[0].text = "1000000";
  const long many = blobNotBackground(r.render(g, s)).count;
  EXPECT_GT(many, 4 * one);
}

TEST(SceneGraph, AxesToggle) {
  OffscreenRenderer r(160, 120);
  SceneGraph g;
  scene::Scene s;
  s.showAxes = true;
  EXPECT_GT(blobNotBackground(r.render(g, s), 10).count, 100);
  EXPECT_TRUE(g.axesVisible());
  s.showAxes = false;
  EXPECT_EQ(blobNotBackground(r.render(g, s), 10).count, 0);
  EXPECT_FALSE(g.axesVisible());
}

TEST(SceneGraph, TenThousandShapesInOneFrame) {
  OffscreenRenderer r(320, 240);
  ASSERT_TRUE(r.ok());
  SceneGraph g;
  scene::Scene s;
  s.showAxes = false;
  for (int k = 0; k < 10000; ++k) {
    const double x = (k % 100) / 100.0 * 4 - 2, y = (k / 100) / 100.0 * 4 - 2;
    const ShapeKind kind = k % 2 ? ShapeKind::Box : ShapeKind::Sphere;
    s.shapes.push_back(shape(kind, {x, y, 0.2 * std::sin(k)}, {0.02, 0.02, 0.02},
                             {x / 4 + 0.5, y / 4 + 0.5, 0.5}, {}, {}, 1, k));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Image& img = r.render(g, s);
  EXPECT_EQ(g.shapeCount(), 10000u);
  EXPECT_GT(blobNotBackground(img).count, 5000);
  EXPECT_TRUE(testing::matchesGolden(img, "ten_thousand_shapes"));
  for (auto& sh : s.shapes) sh.position[2] += 0.1;  // a second frame, all moved in place
  r.render(g, s);
  s.shapes.resize(10);  // 9990 shapes go at once
  r.render(g, s);
  EXPECT_EQ(g.shapeCount(), 10u);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(secs, 30.0);
}

TEST(SceneGraph, ViewMatrixOfTheDefaultCamera) {
  // The origin is 2.414/0.35 in front of the eye, on the axis.
  osg::Vec3d o = osg::Vec3d(0, 0, 0) * viewMatrix(scene::Camera{});
  EXPECT_NEAR(o.x(), 0, 1e-12);
  EXPECT_NEAR(o.y(), 0, 1e-12);
  EXPECT_NEAR(o.z(), -(1 + std::sqrt(2.0)) / 0.35, 1e-9);
  // Model +z goes up on the screen.
  osg::Vec3d up = osg::Vec3d(0, 0, 1) * viewMatrix(scene::Camera{});
  EXPECT_GT(up.y(), 0.9);
}

}  // namespace
}  // namespace acumen::render

namespace acumen::render {
namespace {

using scene::ShapeKind;
using testing::blobNotBackground;
using testing::shape;

// --- batches (issue 17: 10^6 shapes) ----------------------------------------------------------

// Every unit kind, rotated and scaled unevenly, from far below a pixel (culled) to large
// enough for the finest level of detail, on the default camera.
scene::Scene mixedScene(bool blended) {
  scene::Scene s;
  s.showAxes = true;
  uint32_t k = 0;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 24; ++j, ++k) {
      const ShapeKind kind = static_cast<ShapeKind>(k % 4);
      const double size = 0.002 + 0.3 * std::pow(std::fabs(std::sin(0.7 * k)), 3);
      scene::Shape sh = shape(kind, {i * 0.2 - 2.3, j * 0.2 - 2.3, 0.3 * std::cos(0.3 * k)},
                              {size, size * (1 + (k % 3) * 0.5), size * (1 + (k % 5) * 0.3)},
                              {(k % 7) / 6.0, (k % 11) / 10.0, (k % 13) / 12.0},
                              {0.1 * k, 0.37 * k, -0.2 * k}, {}, k / 50, k % 50);
      if (blended && k % 5 == 1) sh.transparent = true;
      if (blended && k % 7 == 2) sh.opacity = 0.45f;
      s.shapes.push_back(sh);
    }
  s.shapes.push_back(
      shape(ShapeKind::Text, {-1, -2.6, 0}, {0.4, 0, 0}, {0, 0, 0}, {}, "Ab", 99, 0));
  return s;
}

Image renderWith(size_t threshold, const scene::Scene& s, const scene::Camera* cam = nullptr) {
  OffscreenRenderer r(320, 240);
  SceneGraph g;
  g.setBatchThreshold(threshold);
  scene::Scene frame = s;
  if (cam) frame.camera = *cam;
  Image img = r.render(g, frame);
  EXPECT_EQ(g.batched(), threshold == 0);
  EXPECT_EQ(g.shapeCount(), s.shapes.size());
  return img;
}

TEST(SceneGraph, BatchedShapesLookLikeOneNodePerShape) {
  // The batch repeats OSG's culling and level of detail per shape and draws the same
  // geometry with the same matrices: opaque shapes give the node graph's pixels.
  const scene::Scene s = mixedScene(false);
  const Image nodes = renderWith(1000000, s);
  const Image batched = renderWith(0, s);
  CompareResult c = compareImages(nodes, batched, {2, 0.0});
  EXPECT_TRUE(c.match) << c.differing << " pixels differ by more than 2, at most by "
                       << c.maxChannelDelta;
  EXPECT_GT(blobNotBackground(batched).count, 10000);
  // Close up (a `_3DView` inside the grid): other levels of detail, shapes out of view.
  const scene::Camera close{true, {0, -1.2, 0.8}, {-0.5, 0, 0}};
  c = compareImages(renderWith(1000000, s, &close), renderWith(0, s, &close), {2, 0.0});
  EXPECT_TRUE(c.match) << c.differing << " pixels differ, at most by " << c.maxChannelDelta;
}

TEST(SceneGraph, BatchedBlendedShapesStayWithinTheGoldenTolerance) {
  // Blended shapes are sorted back to front within their batch; the node graph sorts them
  // together with the other translucent drawables (axes, unit cube), so a few pixels where a
  // ghost and a "transparent" shape overlap may be blended in the other order.
  const scene::Scene s = mixedScene(true);
  const CompareResult c = compareImages(renderWith(1000000, s), renderWith(0, s));
  EXPECT_TRUE(c.match) << c.differing << " of " << c.total << " pixels differ, at most by "
                       << c.maxChannelDelta;
}

TEST(SceneGraph, TheGraphSwitchesBetweenNodesAndBatches) {
  OffscreenRenderer r(160, 120);
  SceneGraph g;
  g.setBatchThreshold(100);
  scene::Scene s;
  s.showAxes = false;
  for (uint32_t k = 0; k < 150; ++k)
    s.shapes.push_back(shape(ShapeKind::Sphere, {(k % 15) * 0.3 - 2, (k / 15) * 0.3 - 1.5, 0},
                             {0.1, 0, 0}, {1, 0, 0}, {}, {}, 1, k));
  s.shapes.push_back(shape(ShapeKind::Text, {0, 0, 0}, {0.3, 0, 0}, {0, 0, 0}, {}, "t", 2, 0));
  const long batchedPixels = blobNotBackground(r.render(g, s)).count;
  EXPECT_TRUE(g.batched());
  EXPECT_EQ(g.shapeCount(), 151u);
  EXPECT_EQ(g.nodeOf({1, 0}), nullptr);  // drawn by the batch
  EXPECT_NE(g.nodeOf({2, 0}), nullptr);  // the Text keeps its node
  EXPECT_EQ(g.batchedDrawnLastFrame(), 150u);
  s.shapes.erase(s.shapes.begin() + 50, s.shapes.begin() + 150);  // 50 spheres left
  const long nodePixels = blobNotBackground(r.render(g, s)).count;
  EXPECT_FALSE(g.batched());
  EXPECT_EQ(g.shapeCount(), 51u);
  EXPECT_NE(g.nodeOf({1, 0}), nullptr);
  EXPECT_LT(nodePixels, batchedPixels);
  EXPECT_GT(nodePixels, batchedPixels / 5);
}

}  // namespace
}  // namespace acumen::render

namespace acumen::render {
namespace {

size_t heapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;  // small blocks and mmapped ones
}

TEST(SceneGraph, AMillionShapesTakeLittleMemoryAndTime) {
  // Before the batches: a MatrixTransform, StateSet, Material and slot per shape, about 2 KB,
  // and OSG culled and sorted a million state sets per frame (acumen-cli render of 10^6
  // shapes: 37 s CPU, 2.4 GB). Now a shape in the graph is its matrix, colour and bound.
  const size_t n = 1000000;
  scene::Scene s;
  s.showAxes = false;
  s.shapes.reserve(n);
  for (uint32_t k = 0; k < n; ++k)
    s.shapes.push_back(
        shape(static_cast<ShapeKind>(k % 4), {(k % 1000) * 0.01 - 5, (k / 1000) * 0.01 - 5, 0},
              {0.004, 0.004, 0.004}, {0.2, 0.5, (k % 10) / 10.0}, {}, {}, k / 1000, k % 1000));
  OffscreenRenderer r(320, 240);
  ASSERT_TRUE(r.ok()) << r.error();
  SceneGraph g;
  const size_t before = heapInUse();
  const auto t0 = std::chrono::steady_clock::now();
  const Image& img = r.render(g, s);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double perShape = (static_cast<double>(heapInUse()) - static_cast<double>(before)) / n;
  std::printf("10^6 shapes: %.1f s, %.0f bytes per shape in the graph\n", secs, perShape);
  EXPECT_TRUE(g.batched());
  EXPECT_EQ(g.shapeCount(), n);
  EXPECT_GT(blobNotBackground(img).count, 1000);
  EXPECT_LT(perShape, 400);  // 186 measured; one node per shape: 1700
  // 5 to 10 s measured on the loaded 2-core machine (one node per shape: 26 s); a bound for
  // a hang, the memory bound above is what tells the batches from the nodes.
  EXPECT_LT(secs, 60);
}

}  // namespace
}  // namespace acumen::render
