// The frame request the IDE's software 3D path sends to `acumen-cli-render serve`: every field
// survives the round trip, and truncated or corrupt bytes are refused with a reason, never
// read past their end.
#include <gtest/gtest.h>

#include "render/frame_request.h"

namespace acumen::render {
namespace {

FrameRequest sample() {
  FrameRequest r;
  r.width = 640;
  r.height = 480;
  r.grid = true;
  for (int i = 0; i < 16; ++i) r.world[size_t(i)] = 0.5 * i - 3;
  r.fit.ok = true;
  r.fit.centre = {1, -2, 0.25};
  r.fit.radius = 3.5;
  r.scene.time = 1.25;
  r.scene.showAxes = false;
  r.scene.camera.custom = true;
  r.scene.camera.eye = {4, 5, 6};
  r.scene.camera.orientation = {0.1, 0.2, 0.3};
  scene::Shape a;
  a.id = {7, 2};
  a.kind = scene::ShapeKind::Box;
  a.position = {1, 2, 3};
  a.size = {0.5, 0.25, 2};
  a.colour = {1, 0, 0.5};
  a.angles = {0.5, -1, 2};
  a.transparent = true;
  scene::Shape b;
  b.id = {(3u << 27) | 9, 0};
  b.kind = scene::ShapeKind::Text;
  b.text = "h = 2 \xE2\x80\xA6";
  b.opacity = 0.55f;
  r.scene.shapes = {a, b};
  return r;
}

TEST(FrameRequest, RoundTrip) {
  const FrameRequest r = sample();
  std::string bytes;
  encodeRequest(r, bytes);
  FrameRequest back;
  std::string error;
  ASSERT_TRUE(decodeRequest(bytes, back, &error)) << error;
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.height, 480);
  EXPECT_TRUE(back.grid);
  EXPECT_EQ(back.world, r.world);
  EXPECT_TRUE(back.fit.ok);
  EXPECT_EQ(back.fit.centre, r.fit.centre);
  EXPECT_EQ(back.fit.radius, 3.5);
  EXPECT_EQ(back.scene.time, 1.25);
  EXPECT_FALSE(back.scene.showAxes);
  EXPECT_EQ(back.scene.camera, r.scene.camera);
  ASSERT_EQ(back.scene.shapes.size(), 2u);
  EXPECT_EQ(back.scene.shapes[0], r.scene.shapes[0]);
  EXPECT_EQ(back.scene.shapes[1], r.scene.shapes[1]);
}

TEST(FrameRequest, TruncatedOrCorruptIsRefused) {
  std::string bytes;
  encodeRequest(sample(), bytes);
  FrameRequest back;
  for (size_t n = 0; n < bytes.size(); n += 7) {
    std::string error;
    EXPECT_FALSE(decodeRequest(std::string_view(bytes).substr(0, n), back, &error)) << n;
    EXPECT_FALSE(error.empty());
  }
  std::string bad = bytes;
  bad[0] ^= 0x55;  // the magic
  std::string error;
  EXPECT_FALSE(decodeRequest(bad, back, &error));
  EXPECT_EQ(error, "not a frame request");
  FrameRequest huge = sample();
  huge.width = 100000;
  encodeRequest(huge, bytes);
  EXPECT_FALSE(decodeRequest(bytes, back, &error));
  EXPECT_EQ(error, "frame size out of range");
}

}  // namespace
}  // namespace acumen::render
