// The scene graph is updated in place (spec 10.9): nodes are reused, shapes appear and
// disappear with their objects, every change is shown, and large frames render.
#include "render/scene_graph.h"

#include <gtest/gtest.h>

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
