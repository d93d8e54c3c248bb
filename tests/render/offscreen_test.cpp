// Offscreen rendering: the context works without a display, and the camera of spec 10.7
// projects a sphere where the mathematics says it must be.
#include "render/offscreen.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/render/render_test_util.h"

namespace acumen::render {
namespace {

using testing::blobNotBackground;
using testing::shape;
constexpr double kPi = 3.14159265358979323846;

TEST(Offscreen, EmptySceneIsTheGreyBackground) {
  OffscreenRenderer r(64, 48);
  ASSERT_TRUE(r.ok()) << r.error();
  SceneGraph g;
  scene::Scene s;
  s.showAxes = false;
  const Image& img = r.render(g, s);
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.pixel(x, y);
      ASSERT_NEAR(p[0], 204, 1);  // 0.8 * 255
      ASSERT_NEAR(p[1], 204, 1);
      ASSERT_NEAR(p[2], 204, 1);
    }
}

// Antialiasing: a white box's edge on the grey background has in-between shades with 4
// samples per pixel, and only the two colours without (unlit flat faces compare cleanly: the
// box is seen face on, head-on light).
TEST(Offscreen, EdgesAreAntialiased) {
  auto edgeShades = [](int samples) {
    OffscreenRenderer r(120, 90, samples);
    EXPECT_TRUE(r.ok()) << r.error();
    SceneGraph g;
    scene::Scene s;
    s.showAxes = false;
    // A box turned 0.3 rad about z and x: slanted edges, which aliasing turns into stairs.
    s.shapes.push_back(
        shape(scene::ShapeKind::Box, {0, 0, 0}, {1.4, 1.4, 1.4}, {1, 0, 0}, {0.3, 0, 0.3}));
    const Image& img = r.render(g, s);
    // Pixels that are neither background nor close to a face colour: red channel strictly
    // between the background's and the faces' while green/blue lie between the two as well.
    long mixed = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 1; x < img.width; ++x) {
        const uint8_t* p = img.pixel(x, y);
        const uint8_t* q = img.pixel(x - 1, y);
        const bool bgP = std::abs(p[0] - 204) + std::abs(p[1] - 204) + std::abs(p[2] - 204) < 6;
        const bool bgQ = std::abs(q[0] - 204) + std::abs(q[1] - 204) + std::abs(q[2] - 204) < 6;
        // At a background/box boundary, a pixel whose green is between the box's and the
        // background's is a blend.
        if (bgQ && !bgP && p[1] > 40 && p[1] < 190) ++mixed;
      }
    return mixed;
  };
  const long aliased = edgeShades(1);
  const long smooth = edgeShades(4);
  EXPECT_GT(smooth, 20) << "no blended pixels along the box's left outline";
  EXPECT_GT(smooth, 4 * std::max(1L, aliased)) << "aliased " << aliased << " smooth " << smooth;
}

TEST(Offscreen, RejectsSillySizes) {
  OffscreenRenderer r(0, 10);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.error().empty());
}

// Per pixel, does the ray through the pixel centre hit the sphere? The exact silhouette of the
// sphere under the camera's perspective, computed without OSG.
testing::Blob raycastSphere(const scene::CameraPose& cam, const scene::Vec3& c, double r, int w,
                            int h) {
  const double f = (w / 2.0) / std::tan(cam.horizontalFovDegrees / 2 * kPi / 180);
  testing::Blob b;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = x + 0.5 - w / 2.0, v = h / 2.0 - (y + 0.5);
      scene::Vec3 d;
      for (int i = 0; i < 3; ++i) d[i] = u * cam.right[i] + v * cam.up[i] - f * cam.back[i];
      scene::Vec3 oc{cam.eye[0] - c[0], cam.eye[1] - c[1], cam.eye[2] - c[2]};
      const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double bb = 2 * (d[0] * oc[0] + d[1] * oc[1] + d[2] * oc[2]);
      const double cc = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - r * r;
      if (bb * bb - 4 * a * cc >= 0) {
        ++b.count;
        b.cx += x + 0.5;
        b.cy += y + 0.5;
      }
    }
  if (b.count) b.cx /= b.count, b.cy /= b.count;
  return b;
}

// The camera of `_3DView` [[0,-5,0],[0,0,0]] looks along +y; a sphere on its axis projects to
// a disc at the image centre of radius f*r/sqrt(d^2 - r^2).
TEST(Offscreen, AnalyticSphereOnAxis) {
  const int w = 320, h = 240;
  OffscreenRenderer r(w, h);
  ASSERT_TRUE(r.ok()) << r.error();
  SceneGraph g;
  scene::Scene s;
  s.showAxes = false;
  s.camera.custom = true;
  s.camera.eye = {0, -5, 0};
  s.shapes.push_back(shape(scene::ShapeKind::Sphere, {0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}));
  const Image& img = r.render(g, s);
  testing::Blob b = blobNotBackground(img);
  const double f = (w / 2.0) / std::tan(22.5 * kPi / 180);
  const double expectedRadius = f * 0.5 / std::sqrt(25.0 - 0.25);
  EXPECT_NEAR(b.cx, w / 2.0, 1.0);
  EXPECT_NEAR(b.cy, h / 2.0, 1.0);
  EXPECT_NEAR(std::sqrt(b.count / kPi), expectedRadius, 1.0);
}

// The default camera of 10.7, a sphere away from the origin: centroid and equivalent radius
// within 1 px of the exact silhouette.
TEST(Offscreen, AnalyticSphereDefaultCamera) {
  const int w = 400, h = 300;
  OffscreenRenderer r(w, h);
  ASSERT_TRUE(r.ok()) << r.error();
  SceneGraph g;
  scene::Scene s;
  s.showAxes = false;
  const scene::Vec3 c{0.8, 0.5, 0.4};
  s.shapes.push_back(shape(scene::ShapeKind::Sphere, c, {0.3, 0, 0}, {0, 0, 1}));
  const Image& img = r.render(g, s);
  testing::Blob got = blobNotBackground(img);
  testing::Blob want = raycastSphere(scene::cameraPose(s.camera), c, 0.3, w, h);
  ASSERT_GT(want.count, 500);
  EXPECT_NEAR(got.cx, want.cx, 1.0);
  EXPECT_NEAR(got.cy, want.cy, 1.0);
  EXPECT_NEAR(std::sqrt(got.count / kPi), std::sqrt(want.count / kPi), 1.0);
}

// The default eye of 10.7 is at about (-2.09, -6.43, 1.35), looking at the origin, z up.
TEST(Offscreen, DefaultCameraPose) {
  scene::CameraPose p = scene::cameraPose(scene::Camera{});
  EXPECT_NEAR(p.eye[0], -2.09, 0.01);
  EXPECT_NEAR(p.eye[1], -6.43, 0.01);
  EXPECT_NEAR(p.eye[2], 1.35, 0.01);
  const double n = std::sqrt(p.eye[0] * p.eye[0] + p.eye[1] * p.eye[1] + p.eye[2] * p.eye[2]);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.back[i], p.eye[i] / n, 1e-12);  // looks at origin
  EXPECT_GT(p.up[2], 0.9);                                                  // z up
}

// The origin projects to the image centre with either camera when it is looked at.
TEST(Offscreen, OriginAtImageCentreForDefaultCamera) {
  OffscreenRenderer r(200, 200);
  ASSERT_TRUE(r.ok()) << r.error();
  SceneGraph g;
  scene::Scene s;
  s.showAxes = false;
  s.shapes.push_back(shape(scene::ShapeKind::Sphere, {0, 0, 0}, {0.2, 0, 0}, {0, 1, 0}));
  testing::Blob b = blobNotBackground(r.render(g, s));
  EXPECT_NEAR(b.cx, 100, 1.0);
  EXPECT_NEAR(b.cy, 100, 1.0);
}

TEST(Offscreen, TwoRenderersInOneProcess) {
  OffscreenRenderer a(50, 40), b(30, 20);
  ASSERT_TRUE(a.ok() && b.ok());
  SceneGraph ga, gb;
  scene::Scene s;
  s.showAxes = false;
  s.shapes.push_back(shape(scene::ShapeKind::Box, {0, 0, 0}, {1, 1, 1}, {1, 1, 0}));
  EXPECT_GT(blobNotBackground(a.render(ga, s)).count, 0);
  EXPECT_GT(blobNotBackground(b.render(gb, s)).count, 0);
  EXPECT_GT(blobNotBackground(a.render(ga, s)).count, 0);
}

}  // namespace
}  // namespace acumen::render
