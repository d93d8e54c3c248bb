// core/scene: the forms of spec 10.2-10.4, the camera of 10.7 and the errors of 10.10,
// without any GL.
#include "core/scene/scene.h"

#include "core/scene/frames.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace acumen::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

Value num(double d) {
  return Value::real(d);
}
Value i(int v) {
  return Value::integer(v);
}
Value str(const char* s) {
  return Value::string(s);
}
Value vec(ValueVec v) {
  return Value::vector(std::move(v));
}
Value v3(double a, double b, double c) {
  return vec({num(a), num(b), num(c)});
}
Value entry(const char* kind, Value size, Value extra = Value::none(), bool hasExtra = false) {
  ValueVec e{str(kind), v3(1, 2, 3), std::move(size), v3(0.5, 0.25, 1), v3(0, 0, 0)};
  if (hasExtra) e.push_back(std::move(extra));
  return vec(std::move(e));
}

struct Fixture : ::testing::Test {
  SceneContext ctx;
  std::vector<Shape> out;
  Diagnostic diag;
  Fixture() {
    ctx.time = 1.5;
    ctx.range = {10, 20};
    ctx.objectName = "#0.1 (Ball)";
    ctx.checkObjFiles = false;
  }
  bool ok(const Value& v) { return appendShapes(v, 7, ctx, out, diag); }
  // The call fails, nothing is appended, and the message says `part`.
  void expectError(const Value& v, const std::string& part) {
    out.clear();
    EXPECT_FALSE(ok(v)) << describeValue(v);
    EXPECT_TRUE(out.empty());
    EXPECT_EQ(diag.kind, DiagKind::Scene);
    EXPECT_EQ(diag.severity, Severity::Error);
    EXPECT_EQ(diag.range, (SourceRange{10, 20}));
    EXPECT_NE(diag.message.find(part), std::string::npos) << diag.message;
    EXPECT_NE(diag.message.find("#0.1 (Ball)"), std::string::npos) << diag.message;
    EXPECT_NE(diag.message.find("time 1.5"), std::string::npos) << diag.message;
  }
};

using SceneForms = Fixture;

TEST_F(SceneForms, EmptyMeansNothing) {
  EXPECT_TRUE(ok(vec({})));
  EXPECT_TRUE(out.empty());
}

TEST_F(SceneForms, SingleEntry) {
  ASSERT_TRUE(ok(entry("Sphere", num(-0.5))));
  ASSERT_EQ(out.size(), 1u);
  const Shape& s = out[0];
  EXPECT_EQ(s.kind, ShapeKind::Sphere);
  EXPECT_EQ(s.id, (ShapeId{7, 0}));
  EXPECT_EQ(s.position, (Vec3{1, 2, 3}));
  EXPECT_EQ(s.size[0], 0.5);  // absolute value
  EXPECT_EQ(s.colour, (Vec3{0.5, 0.25, 1}));
  EXPECT_FALSE(s.transparent);
}

TEST_F(SceneForms, ListOfEntriesKeepsIndices) {
  ASSERT_TRUE(ok(vec({entry("Box", v3(1, -2, 3)), entry("Cylinder", vec({num(0.1), i(-2)})),
                      entry("Cone", vec({num(0.2), num(1)}))})));
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].kind, ShapeKind::Box);
  EXPECT_EQ(out[0].size, (Vec3{1, 2, 3}));
  EXPECT_EQ(out[1].kind, ShapeKind::Cylinder);
  EXPECT_EQ(out[1].size, (Vec3{0.1, 2, 0}));
  EXPECT_EQ(out[2].id, (ShapeId{7, 2}));
}

TEST_F(SceneForms, SphereSizeMayBeAOneElementVector) {
  ASSERT_TRUE(ok(entry("Sphere", vec({i(2)}))));
  EXPECT_EQ(out[0].size[0], 2.0);
}

TEST_F(SceneForms, ColoursAreClamped) {
  ASSERT_TRUE(ok(vec({str("Sphere"), v3(0, 0, 0), num(1), v3(3, -1, 0.5), v3(0, 0, 0)})));
  EXPECT_EQ(out[0].colour, (Vec3{1, 0, 0.5}));
}

TEST_F(SceneForms, TransparentAndIgnoredExtras) {
  ASSERT_TRUE(ok(vec({entry("Box", v3(1, 1, 1), str("transparent"), true),
                      entry("Box", v3(1, 1, 1), str("shiny"), true)})));
  EXPECT_TRUE(out[0].transparent);
  EXPECT_FALSE(out[1].transparent);
}

TEST_F(SceneForms, TextContentRulesAndQuirk12) {
  ASSERT_TRUE(
      ok(vec({entry("Text", num(0.3), str("Hello"), true), entry("Text", num(0.3), i(42), true),
              entry("Text", num(0.3), num(3.9), true), entry("Text", num(0.3), num(-3.9), true)})));
  EXPECT_EQ(out[0].text, "Hello");
  EXPECT_EQ(out[1].text, "42");
  EXPECT_EQ(out[2].text, "3");   // QUIRK-12: truncated
  EXPECT_EQ(out[3].text, "-3");  // toward zero
}

TEST_F(SceneForms, ALongTextIsDrawnAsItsFirstThousandCharacters) {
  // A 10^6-character Text made `render` build geometry for every glyph (> 120 s).
  std::string million(1'000'000, 'a'), accents;
  for (int k = 0; k < 600; ++k) accents += "\xC3\xA9\xE2\x82\xAC";  // 1200 characters: é€
  const std::string exact(kMaxTextCharacters, 'b');
  ASSERT_TRUE(ok(vec({entry("Text", num(0.3), Value::string(million), true),
                      entry("Text", num(0.3), Value::string(accents), true),
                      entry("Text", num(0.3), Value::string(exact), true)})));
  EXPECT_EQ(out[0].text, std::string(kMaxTextCharacters, 'a') + "\u2026");
  // Cut between characters, never inside one: 500 pairs of 2 + 3 bytes.
  std::string firstThousand;
  for (int k = 0; k < 500; ++k) firstThousand += "\xC3\xA9\xE2\x82\xAC";
  EXPECT_EQ(out[1].text, firstThousand + "\u2026");
  EXPECT_EQ(out[2].text, exact);  // not longer than the limit: unchanged
}

TEST_F(SceneForms, ObjPathIsUnderThe3DFolder) {
  ctx.objDirectory = "/models/_3D";
  ASSERT_TRUE(ok(entry("OBJ", num(2), str("car.obj"), true)));
  EXPECT_EQ(out[0].kind, ShapeKind::OBJ);
  EXPECT_EQ(out[0].text, "/models/_3D/car.obj");
}

using SceneErrors = Fixture;

TEST_F(SceneErrors, WrongForms) {
  expectError(num(1), "1.0 is not a valid `_3D` value");
  expectError(str("Sphere"), "\"Sphere\" is not a valid `_3D` value");
  expectError(Value::list({}), "is not a valid `_3D` value");
  // 10.2: [[entry, entry], entry] is an error (no nesting in 2013).
  expectError(
      vec({vec({entry("Sphere", num(1)), entry("Sphere", num(1))}), entry("Sphere", num(1))}),
      "entries cannot be nested");
  expectError(vec({entry("Sphere", num(1)), num(3)}), "3.0 is not a valid `_3D` value");
  expectError(vec({entry("Sphere", num(1)), vec({})}), "[] is not a valid `_3D` value");
}

TEST_F(SceneErrors, EntryLength) {
  expectError(vec({str("Sphere"), v3(0, 0, 0), num(1), v3(0, 0, 0)}),
              "an entry must have 5 or 6 elements");
  ValueVec seven{str("Box"),  v3(0, 0, 0), v3(1, 1, 1), v3(0, 0, 0),
                 v3(0, 0, 0), str("a"),    str("b")};
  // Seven elements are the 2015 form (coordinates, transparency): checked as such.
  expectError(vec(seven), "the transparency must be a number, not \"b\"");
  ValueVec nine(seven);
  nine.push_back(num(0));
  nine.push_back(num(0));
  expectError(vec(nine), "an entry must have 5 or 6 elements");
  ValueVec text7{str("Text"), v3(0, 0, 0),   num(1), v3(0, 0, 0),
                 v3(0, 0, 0), str("Global"), num(-1)};
  expectError(vec(text7), "8 for Text and OBJ");
}

TEST_F(SceneErrors, The2015FormIsAccepted) {
  // ("Box", centre, size, colour, rotation, coordinates, transparency) (DIALECT-2015 2.5).
  ValueVec box{str("Box"),  v3(1, 2, 3),   v3(1, 1, 1), v3(1, 0, 0),
               v3(0, 0, 0), str("Global"), num(-1)};
  ASSERT_TRUE(ok(vec(box))) << diag.message;
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].position[2], 3.0);
  EXPECT_FALSE(out[0].transparent);
  ValueVec text{str("Text"), v3(0, 0, 0), num(1),        v3(0, 0, 0),
                v3(0, 0, 0), str("hi"),   str("Global"), num(0.5)};
  out.clear();
  ASSERT_TRUE(ok(vec(text))) << diag.message;
  EXPECT_EQ(out[0].text, "hi");
  EXPECT_TRUE(out[0].transparent);
}

TEST_F(SceneErrors, Kinds) {
  expectError(entry("sphere", num(1)), "\"sphere\" is not a shape kind");  // case sensitive
  expectError(vec({i(3), v3(0, 0, 0), num(1), v3(0, 0, 0), v3(0, 0, 0)}), "3 is not a shape kind");
}

TEST_F(SceneErrors, Sizes) {
  expectError(entry("Sphere", v3(1, 1, 1)), "the size of a sphere must be a number");
  expectError(entry("Sphere", str("big")), "the size of a sphere must be a number");
  expectError(entry("Cylinder", num(1)), "the size of a cylinder or cone must be two numbers");
  expectError(entry("Cone", v3(1, 1, 1)), "the size of a cylinder or cone must be two numbers");
  expectError(entry("Box", vec({num(1), num(1)})), "the size of a box must be three numbers");
  expectError(entry("Box", vec({num(1), num(1), str("x")})),
              "the size of a box must be three numbers");
  expectError(entry("Text", v3(1, 1, 1), str("a"), true),
              "the size of a text or OBJ must be a number");
}

TEST_F(SceneErrors, PositionColourAngles) {
  const char* msg = "position, colour and angles must be vectors of three numbers";
  expectError(vec({str("Sphere"), vec({num(0), num(0)}), num(1), v3(0, 0, 0), v3(0, 0, 0)}), msg);
  expectError(vec({str("Sphere"), v3(0, 0, 0), num(1), num(0), v3(0, 0, 0)}), msg);
  expectError(
      vec({str("Sphere"), v3(0, 0, 0), num(1), v3(0, 0, 0), vec({str("a"), num(0), num(0)})}), msg);
  expectError(vec({str("Sphere"), vec({Value::boolean(true), num(0), num(0)}), num(1), v3(0, 0, 0),
                   v3(0, 0, 0)}),
              "the position is [true, 0.0, 0.0]");
}

TEST_F(SceneErrors, NonFiniteNumbers) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expectError(vec({str("Sphere"), v3(nan, 0, 0), num(1), v3(0, 0, 0), v3(0, 0, 0)}),
              "the position must be finite, not [NaN, 0.0, 0.0]");
  expectError(vec({str("Sphere"), v3(0, inf, 0), num(1), v3(0, 0, 0), v3(0, 0, 0)}),
              "the position must be finite");
  expectError(vec({str("Sphere"), v3(0, 0, 0), num(inf), v3(0, 0, 0), v3(0, 0, 0)}),
              "the size must be finite");
  expectError(
      vec({str("Cylinder"), v3(0, 0, 0), vec({num(1), num(1)}), v3(0, 0, 0), v3(nan, 0, 0)}),
      "the angles must be finite");
}

TEST_F(SceneErrors, TextAndObj) {
  expectError(entry("Text", num(1)), "the text must be a string or a number, not missing");
  expectError(entry("Text", num(1), Value::boolean(false), true),
              "the text must be a string or a number, not false");
  expectError(entry("Text", num(1), Value::object(3), true),
              "the text must be a string or a number, not an object reference");
  expectError(entry("OBJ", num(1), num(2), true), "the OBJ file name must be a string");
  ctx.checkObjFiles = true;
  ctx.objDirectory = "/nonexistent-folder/_3D";
  expectError(entry("OBJ", num(1), str("car.obj"), true),
              "the OBJ file cannot be read: /nonexistent-folder/_3D/car.obj");
}

TEST_F(SceneErrors, ErrorInALaterEntryAppendsNothing) {
  out.push_back(Shape{});  // a previous object's shape stays
  EXPECT_FALSE(ok(vec({entry("Sphere", num(1)), entry("Box", num(1))})));
  EXPECT_EQ(out.size(), 1u);
}

TEST_F(SceneErrors, DeeplyNestedValueGivesAShortMessage) {
  Value v = num(1);
  for (int k = 0; k < 10000; ++k) v = vec({v});
  out.clear();
  EXPECT_FALSE(ok(v));
  EXPECT_LT(diag.message.size(), 400u);
  Value big = vec(ValueVec(100000, num(1)));
  EXPECT_FALSE(ok(big));
  EXPECT_LT(diag.message.size(), 400u);
}

TEST(SceneView, EmptyIsTheDefaultCamera) {
  Camera c;
  Diagnostic d;
  c.custom = true;
  EXPECT_TRUE(parseView(vec({}), SceneContext{}, c, d));
  EXPECT_FALSE(c.custom);
}

TEST(SceneView, GivenView) {
  Camera c;
  Diagnostic d;
  ASSERT_TRUE(parseView(vec({v3(1, 2, 3), v3(0.1, 0.2, 0.3)}), SceneContext{}, c, d));
  EXPECT_TRUE(c.custom);
  EXPECT_EQ(c.eye, (Vec3{1, 2, 3}));
  EXPECT_EQ(c.orientation, (Vec3{0.1, 0.2, 0.3}));
}

TEST(SceneView, BadViews) {
  Camera c;
  Diagnostic d;
  SceneContext ctx;
  ctx.objectName = "#0 (Main)";
  EXPECT_FALSE(parseView(num(1), ctx, c, d));
  EXPECT_NE(d.message.find("`_3DView` must be [] or [[px, py, pz], [a, b, c]]"), std::string::npos);
  EXPECT_FALSE(parseView(vec({v3(1, 2, 3)}), ctx, c, d));
  EXPECT_FALSE(parseView(vec({v3(1, 2, 3), vec({num(1)})}), ctx, c, d));
  EXPECT_FALSE(parseView(vec({v3(1, 2, std::nan("")), v3(0, 0, 0)}), ctx, c, d));
  EXPECT_FALSE(c.custom);
}

// 10.5: each axis alone, with the spec's matrices; QUIRK-11 turns y against the right hand.
TEST(SceneRotation, EachAxisAlone) {
  Shape s;
  s.position = {1, 2, 3};
  auto near = [](Vec3 a, Vec3 b) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-12);
  };
  s.angles = {kPi / 2, 0, 0};  // Rx: y -> z
  near(toWorld(s, {0, 1, 0}), {1, 2, 4});
  s.angles = {0, kPi / 2, 0};  // Ry(-pi/2): x -> +z (the right-hand rule would give -z)
  near(toWorld(s, {1, 0, 0}), {1, 2, 4});
  s.angles = {0, 0, kPi / 2};  // Rz: x -> y, y -> -x
  near(toWorld(s, {1, 0, 0}), {1, 3, 3});
  near(toWorld(s, {0, 1, 0}), {0, 2, 3});
}

// Order: first x, then y, then z (all about fixed world axes).
TEST(SceneRotation, OrderIsXThenYThenZ) {
  Shape s;
  s.angles = {kPi / 2, 0, kPi / 2};
  // y --Rx--> z --Rz--> z
  Vec3 p = toWorld(s, {0, 1, 0});
  EXPECT_NEAR(p[2], 1, 1e-12);
  // x --Rx--> x --Rz--> y
  p = toWorld(s, {1, 0, 0});
  EXPECT_NEAR(p[1], 1, 1e-12);
}

// 10.7: default eye at about (-2.09, -6.43, 1.35); the view is Rx(-3.5pi/8)*0.35*Rz(pi/10).
TEST(SceneCamera, DefaultPoseMatchesTheViewTransform) {
  CameraPose p = cameraPose(Camera{});
  EXPECT_NEAR(p.eye[0], -2.09, 0.005);
  EXPECT_NEAR(p.eye[1], -6.43, 0.005);
  EXPECT_NEAR(p.eye[2], 1.35, 0.005);
  // A model point's view coordinates: q = Rx(-3.5pi/8) * 0.35 * Rz(pi/10) * p; the eye sits
  // at q = (0,0,2.414): compare with the pose (scaled by 0.35).
  Mat3 view = mul(rotX(-3.5 * kPi / 8), rotZ(kPi / 10));
  Vec3 model{0.3, -0.7, 1.1};
  Vec3 q = mul(view, model);
  Vec3 d{model[0] - p.eye[0], model[1] - p.eye[1], model[2] - p.eye[2]};
  auto dot = [](Vec3 a, Vec3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  EXPECT_NEAR(0.35 * dot(d, p.right), 0.35 * q[0], 1e-12);
  EXPECT_NEAR(0.35 * dot(d, p.up), 0.35 * q[1], 1e-12);
  EXPECT_NEAR(0.35 * dot(d, p.back), 0.35 * q[2] - (1 + std::sqrt(2.0)), 1e-12);
}

TEST(SceneCamera, ViewLooksAlongPlusYWithZeroAngles) {
  Camera c{true, {1, 2, 3}, {0, 0, 0}};
  CameraPose p = cameraPose(c);
  EXPECT_EQ(p.eye, (Vec3{1, 2, 3}));
  EXPECT_NEAR(p.back[1], -1, 1e-12);  // looking toward +y
  EXPECT_NEAR(p.up[2], 1, 1e-12);
  EXPECT_NEAR(p.right[0], 1, 1e-12);
}

TEST(SceneCamera, ViewAnglesPitchTurnRoll) {
  // Positive a looks upward.
  CameraPose p = cameraPose(Camera{true, {0, 0, 0}, {0.3, 0, 0}});
  EXPECT_LT(p.back[2], 0);  // forward = -back has a positive z
  // Positive c turns left (counter-clockwise from above): forward gets a -x component.
  p = cameraPose(Camera{true, {0, 0, 0}, {0, 0, 0.3}});
  EXPECT_GT(p.back[0], 0);
  // The car demo of 15.17: orientation [0, 0, pi] looks toward -y.
  p = cameraPose(Camera{true, {2, 4, 1}, {0, 0, kPi}});
  EXPECT_NEAR(p.back[1], 1, 1e-12);
  // A roll by b about the viewing direction leaves the direction alone.
  p = cameraPose(Camera{true, {0, 0, 0}, {0, 0.4, 0}});
  EXPECT_NEAR(p.back[1], -1, 1e-12);
  EXPECT_NEAR(p.up[0], -std::sin(0.4), 1e-12);  // Ry(-b) tips up toward -x
}

TEST(SceneDescribe, ValuesLookLikeSource) {
  EXPECT_EQ(describeValue(vec({i(1), num(2.5), str("a"), Value::boolean(true)})),
            "[1, 2.5, \"a\", true]");
}

// The frame at t shows the row nearest t; of rows at one time the last; ties go later.
TEST(NearestRow, PicksTheRowNearestTheTimeNotTheOneBefore) {
  // Times as a 0.01 step sums them, with a discrete step (two rows) at 0.02.
  std::vector<double> times;
  double t = 0;
  for (int k = 0; k < 300; ++k) {
    times.push_back(t);
    if (k == 2) times.push_back(t);
    t += 0.01;
  }
  auto at = [&](double x) {
    return nearestRow(times.size(), x, [&](size_t k) { return times[k]; });
  };
  // 2.0 is reached as a sum of 0.01s, slightly off; "at or before" would give 1.99.
  EXPECT_NEAR(times[at(2.0)], 2.0, 1e-9);
  EXPECT_NEAR(times[at(2.004)], 2.0, 1e-9);
  EXPECT_NEAR(times[at(2.006)], 2.01, 1e-9);
  EXPECT_EQ(at(0.02), 3u);  // the last of the two rows at 0.02
  EXPECT_EQ(at(0.021), 3u);
  EXPECT_EQ(at(-1), 0u);
  EXPECT_EQ(at(100), times.size() - 1);
  std::vector<double> halves{0, 0.5, 1.0};  // an exact tie goes to the later row
  EXPECT_EQ(nearestRow(3, 0.25, [&](size_t k) { return halves[k]; }), 1u);
  std::vector<double> one{5};
  EXPECT_EQ(nearestRow(1, 0.0, [&](size_t k) { return one[k]; }), 0u);
  EXPECT_EQ(nearestRow(1, 9.0, [&](size_t k) { return one[k]; }), 0u);
}

}  // namespace
}  // namespace acumen::scene
