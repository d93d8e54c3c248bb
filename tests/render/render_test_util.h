// Helpers shared by the render tests: shapes built by hand and the golden-image check.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/scene/scene.h"
#include "render/image_compare.h"
#include "render/offscreen.h"
#include "render/scene_graph.h"

namespace acumen::render::testing {

inline scene::Shape shape(scene::ShapeKind k, scene::Vec3 pos, scene::Vec3 size, scene::Vec3 colour,
                          scene::Vec3 angles = {0, 0, 0}, std::string text = {},
                          uint32_t object = 0, uint32_t index = 0) {
  scene::Shape s;
  s.id = {object, index};
  s.kind = k;
  s.position = pos;
  s.size = size;
  s.colour = colour;
  s.angles = angles;
  s.text = std::move(text);
  return s;
}

inline std::string goldenPath(const std::string& name) {
  return std::string(ACUMEN_SOURCE_DIR) + "/tests/data/golden/" + name + ".png";
}
inline std::string outputDir() {
  return std::string(ACUMEN_BINARY_DIR) + "/render-test-output";
}

// Compares with tests/data/golden/<name>.png; on failure the actual and diff images go to
// <build>/render-test-output/.
inline ::testing::AssertionResult matchesGolden(const Image& img, const std::string& name) {
  std::string report;
  if (checkGolden(img, goldenPath(name), outputDir(), name, &report))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << name << ": " << report;
}

// Pixels that differ clearly from the grey background (the axes must be off).
struct Blob {
  long count = 0;
  double cx = 0, cy = 0;  // centroid, pixel centres at +0.5
};
inline Blob blobNotBackground(const Image& img, int tolerance = 30) {
  Blob b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.pixel(x, y);
      if (std::abs(p[0] - 204) > tolerance || std::abs(p[1] - 204) > tolerance ||
          std::abs(p[2] - 204) > tolerance) {
        ++b.count;
        b.cx += x + 0.5;
        b.cy += y + 0.5;
      }
    }
  if (b.count) b.cx /= b.count, b.cy /= b.count;
  return b;
}

}  // namespace acumen::render::testing
