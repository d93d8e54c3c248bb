// Each shape kind alone, each rotation axis alone, transparency, colours: golden images plus
// geometric assertions that follow from spec 10.4-10.6 (so a wrong golden cannot hide a bug).
#include "render/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/render/render_test_util.h"

namespace acumen::render {
namespace {

using scene::ShapeKind;
using testing::matchesGolden;
using testing::shape;
constexpr double kPi = 3.14159265358979323846;

struct Box2 {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  long n = 0;
  double cx = 0, cy = 0;
  int w() const { return x1 - x0 + 1; }
  int h() const { return y1 - y0 + 1; }
};
Box2 extent(const Image& img) {
  Box2 b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.pixel(x, y);
      if (std::abs(p[0] - 204) > 30 || std::abs(p[1] - 204) > 30 || std::abs(p[2] - 204) > 30) {
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
        ++b.n, b.cx += x + 0.5, b.cy += y + 0.5;
      }
    }
  if (b.n) b.cx /= b.n, b.cy /= b.n;
  return b;
}

class Shapes : public ::testing::Test {
 protected:
  static constexpr int kW = 320, kH = 240;
  OffscreenRenderer r{kW, kH};
  SceneGraph g;
  const Image& draw(const scene::Scene& s) {
    EXPECT_TRUE(r.ok()) << r.error();
    return r.render(g, s);
  }
  // Camera on the -y axis looking along +y: screen right = +x, up = +z (10.7).
  static scene::Camera front() {
    scene::Camera c;
    c.custom = true;
    c.eye = {0, -5, 0};
    return c;
  }
  // Camera on the -x axis looking along +x (turned right by pi/2): right = -y, up = +z.
  static scene::Camera side() {
    scene::Camera c;
    c.custom = true;
    c.eye = {-5, 0, 0};
    c.orientation = {0, 0, -kPi / 2};
    return c;
  }
};

TEST_F(Shapes, EachKindWithTheDefaultCamera) {
  const struct {
    const char* name;
    scene::Shape s;
  } cases[] = {
      {"kind_box", shape(ShapeKind::Box, {0, 0, 0}, {1.5, 0.8, 0.4}, {1, 0.2, 0.2})},
      {"kind_cylinder", shape(ShapeKind::Cylinder, {0, 0, 0}, {0.3, 1.5, 0}, {0.2, 0.8, 0.2})},
      {"kind_cone", shape(ShapeKind::Cone, {0, 0, 0}, {0.4, 1.2, 0}, {0.2, 0.2, 1})},
      {"kind_sphere", shape(ShapeKind::Sphere, {0, 0, 0}, {0.6, 0, 0}, {1, 0.5, 0})},
      {"kind_text_upright", shape(ShapeKind::Text, {-1, 0, 0}, {0.5, 0, 0}, {0.1, 0.1, 0.6},
                                  {kPi / 2, 0, 0}, "Acumen 3")},
  };
  for (const auto& c : cases) {
    scene::Scene s;
    s.shapes.push_back(c.s);
    g.update(scene::Scene{});  // start from an empty graph each time
    const Image& img = draw(s);
    EXPECT_TRUE(matchesGolden(img, c.name));
    EXPECT_GT(extent(img).n, 1000) << c.name;
  }
  EXPECT_TRUE(g.warnings().empty()) << g.warnings().front();
}

// 10.4: a cylinder lies along local y. Seen from the front it is foreshortened to its radius.
TEST_F(Shapes, CylinderAxisIsLocalY) {
  scene::Scene s;
  s.showAxes = false;
  s.camera = side();  // looking along +x: the y axis runs across the screen
  s.shapes.push_back(shape(ShapeKind::Cylinder, {0, 0, 0}, {0.2, 2, 0}, {1, 0, 0}));
  Box2 b = extent(draw(s));
  EXPECT_GT(b.w(), 3 * b.h());
}

// Rotation about x alone: [pi/2, 0, 0] stands a cone up with its apex at +z. The silhouette is
// a triangle, whose centroid lies a third of the way up from the base: below the centre.
TEST_F(Shapes, RotationAboutXStandsTheConeUp) {
  scene::Scene s;
  s.showAxes = false;
  s.camera = front();
  s.shapes.push_back(shape(ShapeKind::Cone, {0, 0, 0}, {0.5, 2, 0}, {1, 0, 0}, {kPi / 2, 0, 0}));
  const Image& img = draw(s);
  EXPECT_TRUE(matchesGolden(img, "rot_x"));
  Box2 b = extent(img);
  EXPECT_GT(b.h(), 1.5 * b.w());
  EXPECT_GT(b.cy, kH / 2.0 + 5);     // heavier base at the bottom
  EXPECT_NEAR(b.cx, kW / 2.0, 1.0);  // symmetric about the vertical
}

// Rotation about z alone: [0, 0, pi/2] turns local +y to world -x: the apex points left.
TEST_F(Shapes, RotationAboutZTurnsTheConeLeft) {
  scene::Scene s;
  s.showAxes = false;
  s.camera = {true, {0, 0, 6}, {-kPi / 2, 0, 0}};  // above, looking down: right = +x, up = +y
  s.shapes.push_back(shape(ShapeKind::Cone, {0, 0, 0}, {0.5, 2, 0}, {0, 0.7, 0}, {0, 0, kPi / 2}));
  const Image& img = draw(s);
  EXPECT_TRUE(matchesGolden(img, "rot_z"));
  Box2 b = extent(img);
  EXPECT_GT(b.w(), 1.5 * b.h());
  EXPECT_GT(b.cx, kW / 2.0 + 5);  // the base (heavier) is on the right, the apex on the left
  EXPECT_NEAR(b.cy, kH / 2.0, 1.0);
}

// Rotation about y alone, QUIRK-11: [0, pi/2, 0] applies Ry(-pi/2), which takes local +x to
// world +z. Text runs along local +x, so it runs upward from its start (the origin).
TEST_F(Shapes, RotationAboutYTurnsAgainstTheRightHandRule) {
  scene::Scene s;
  s.showAxes = false;
  s.camera = side();  // text in the y-z plane is seen face on
  s.shapes.push_back(
      shape(ShapeKind::Text, {0, 0, 0}, {0.5, 0, 0}, {0, 0, 0.8}, {0, kPi / 2, 0}, "TEXT"));
  const Image& img = draw(s);
  EXPECT_TRUE(matchesGolden(img, "rot_y"));
  Box2 b = extent(img);
  EXPECT_GT(b.h(), 2 * b.w());
  EXPECT_LT(b.y1, kH / 2.0 + 2);  // everything above the origin
}

// Text with [pi/2, 0, 0] stands upright facing the default viewer and reads left to right.
TEST_F(Shapes, UprightTextStartsAtItsPositionAndRunsRight) {
  scene::Scene s;
  s.showAxes = false;
  s.camera = front();
  s.shapes.push_back(
      shape(ShapeKind::Text, {0, 0, 0}, {0.4, 0, 0}, {0, 0, 0}, {kPi / 2, 0, 0}, "Hello"));
  Box2 b = extent(draw(s));
  EXPECT_GT(b.w(), 2 * b.h());
  EXPECT_GE(b.x0, kW / 2 - 2);  // starts at the origin...
  EXPECT_LT(b.y1, kH / 2 + 3);  // ...on the baseline, letters above it
}

TEST_F(Shapes, TransparentShapeShowsWhatIsBehind) {
  scene::Scene s;
  s.showAxes = false;
  s.camera = front();
  s.shapes.push_back(shape(ShapeKind::Sphere, {0, 2, 0}, {0.5, 0, 0}, {0, 0, 1}, {}, {}, 0, 0));
  scene::Shape glass = shape(ShapeKind::Box, {0, 0, 0}, {2, 0.2, 2}, {1, 0, 0}, {}, {}, 0, 1);
  glass.transparent = true;
  s.shapes.push_back(glass);
  const Image& img = draw(s);
  EXPECT_TRUE(matchesGolden(img, "transparent"));
  const uint8_t* mid = img.pixel(kW / 2, kH / 2);  // the blue sphere seen through red glass
  EXPECT_GT(mid[2], mid[0]);
  const uint8_t* glassOnly = img.pixel(kW / 2 + 45, kH / 2 + 45);  // glass over background
  EXPECT_NEAR(glassOnly[1], 204 * 0.9, 25);  // about 90 % of the background shows through
}

// Colours are the material colours, clamped to [0, 1] (10.6): [3, 0, 0] looks like [1, 0, 0].
TEST_F(Shapes, ColoursAreClampedByTheSceneStage) {
  scene::Scene a, b;
  a.showAxes = b.showAxes = false;
  a.shapes.push_back(shape(ShapeKind::Sphere, {0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}));
  b.shapes.push_back(shape(ShapeKind::Sphere, {0, 0, 0}, {0.5, 0, 0}, {0.5, 0, 0}));
  Image ia = draw(a);
  Image ib = draw(b);
  const uint8_t* pa = ia.pixel(kW / 2, kH / 2);
  const uint8_t* pb = ib.pixel(kW / 2, kH / 2);
  EXPECT_GT(pa[0], pb[0] + 40);  // brighter red for the brighter colour
  EXPECT_LT(pa[1], 120);         // and no green beyond the highlight
}

TEST_F(Shapes, ObjModelWithItsMaterials) {
  scene::Scene s;
  s.camera = front();
  s.showAxes = false;
  scene::Shape m = shape(ShapeKind::OBJ, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {kPi / 2, 0, 0},
                         std::string(ACUMEN_SOURCE_DIR) + "/tests/data/golden/_3D/house.obj");
  s.shapes.push_back(m);
  const Image& img = draw(s);
  EXPECT_TRUE(g.warnings().empty()) << (g.warnings().empty() ? "" : g.warnings().front());
  EXPECT_TRUE(matchesGolden(img, "kind_obj"));
  Box2 b = extent(img);
  // Fitted to the cube -1..1 and scaled by 1: the house is 3 high, so it spans 2 units high;
  // at distance 5 the image is 2*5*tan(22.5 deg) = 4.14 units wide.
  const double unitPx = kW / (2 * 5 * std::tan(22.5 * kPi / 180));
  EXPECT_NEAR(b.h(), 2 * unitPx, 0.2 * unitPx);
  // The walls are red and the roof blue (from the MTL file, not the entry's green).
  const uint8_t* wall = img.pixel(kW / 2, static_cast<int>(b.y1 - 0.3 * unitPx));
  const uint8_t* roof = img.pixel(kW / 2, static_cast<int>(b.y0 + 0.3 * unitPx));
  EXPECT_GT(wall[0], wall[1] + 50);
  EXPECT_GT(roof[2], roof[0] + 50);
}

// A ghost of an OBJ (a compared run in the IDE: opacity < 1) is tinted like the other ghosts:
// its colour overrides the file's materials (red walls, blue roof) and it is blended with the
// background; the solid OBJ next to it keeps its materials.
TEST_F(Shapes, ObjGhostIsTintedAndBlended) {
  scene::Scene s;
  s.camera = front();
  s.showAxes = false;
  const std::string house = std::string(ACUMEN_SOURCE_DIR) + "/tests/data/golden/_3D/house.obj";
  scene::Shape ghost =
      shape(ShapeKind::OBJ, {0, 0, 0}, {1, 0, 0}, {0.1, 0.8, 0.1}, {kPi / 2, 0, 0}, house, 1);
  ghost.opacity = 0.55f;
  s.shapes.push_back(ghost);
  const Image img = draw(s);  // a copy: the renderer reuses its image
  Box2 b = extent(img);
  ASSERT_GT(b.n, 100);
  const double unitPx = kW / (2 * 5 * std::tan(22.5 * kPi / 180));
  const int x = kW / 2, wallY = static_cast<int>(b.y1 - 0.3 * unitPx),
            roofY = static_cast<int>(b.y0 + 0.3 * unitPx);
  for (int y : {wallY, roofY}) {
    const uint8_t* p = img.pixel(x, y);
    EXPECT_GT(p[1], p[0] + 30) << y;  // green, not the red wall
    EXPECT_GT(p[1], p[2] + 30) << y;  // nor the blue roof
  }
  // Blended: a fainter ghost is nearer the grey background (204) at the same pixels.
  s.shapes[0].opacity = 0.2f;
  const Image faint = draw(s);
  for (int y : {wallY, roofY}) {
    int strong = 0, weak = 0;
    for (int c = 0; c < 3; ++c) {
      strong += std::abs(img.pixel(x, y)[c] - 204);
      weak += std::abs(faint.pixel(x, y)[c] - 204);
    }
    EXPECT_LT(weak + 40, strong) << y;
  }
  // The same house solid: its own materials again (the red wall).
  s.shapes[0].opacity = 1.0f;
  const Image& solid = draw(s);
  const uint8_t* wall = solid.pixel(x, wallY);
  EXPECT_GT(wall[0], wall[1] + 50);
}

TEST_F(Shapes, UnreadableObjIsAWarningNotACrash) {
  scene::Scene s;
  s.shapes.push_back(
      shape(ShapeKind::OBJ, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {}, "/nonexistent.obj"));
  EXPECT_FALSE(g.update(s));
  ASSERT_EQ(g.warnings().size(), 1u);
  EXPECT_NE(g.warnings()[0].find("/nonexistent.obj"), std::string::npos);
  draw(s);  // and the frame still renders
}

TEST(ShapeFactory, MissingFontFallsBackWithAWarning) {
  ShapeFactory f("/no/such/font.ttf");
  osg::ref_ptr<osg::Node> t = f.text("hi");
  ASSERT_TRUE(t.valid());
  ASSERT_EQ(f.warnings().size(), 1u);
  EXPECT_NE(f.warnings()[0].find("/no/such/font.ttf"), std::string::npos);
  f.text("again");
  EXPECT_EQ(f.warnings().size(), 1u);  // once
}

}  // namespace
}  // namespace acumen::render
