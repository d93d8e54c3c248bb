#include "core/scene/bounds.h"

#include <algorithm>
#include <cmath>

namespace acumen::scene {
namespace {

// DejaVu Sans advances average about 0.6 em (capitals up to 0.77); text runs from its origin
// along +x, from the descender (-0.24 em) to above the capitals (0.93 em), 0.2 em deep.
constexpr double kTextAdvance = 0.7;

size_t codepoints(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

}  // namespace

void Bounds::add(const Vec3& p) {
  for (int i = 0; i < 3; ++i) {
    lo[i] = std::min(lo[i], p[i]);
    hi[i] = std::max(hi[i], p[i]);
  }
}

void Bounds::add(const Bounds& b) {
  if (b.empty()) return;
  add(b.lo);
  add(b.hi);
}

Vec3 Bounds::centre() const {
  return {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
}

double Bounds::radius() const {
  const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz) / 2;
}

Bounds localBounds(const Shape& s) {
  const Vec3& z = s.size;
  Bounds b;
  auto box = [&](Vec3 lo, Vec3 hi) {
    b.lo = lo;
    b.hi = hi;
  };
  switch (s.kind) {
    case ShapeKind::Box:
      box({-z[0] / 2, -z[1] / 2, -z[2] / 2}, {z[0] / 2, z[1] / 2, z[2] / 2});
      break;
    case ShapeKind::Cylinder:
    case ShapeKind::Cone:  // radius z[0] about local y, length z[1] centred (10.4)
      box({-z[0], -z[1] / 2, -z[0]}, {z[0], z[1] / 2, z[0]});
      break;
    case ShapeKind::Sphere:
      box({-z[0], -z[0], -z[0]}, {z[0], z[0], z[0]});
      break;
    case ShapeKind::Text: {
      const double w = kTextAdvance * static_cast<double>(std::max<size_t>(1, codepoints(s.text)));
      box({0, -0.24 * z[0], 0}, {w * z[0], 0.93 * z[0], 0.2 * z[0]});
      break;
    }
    case ShapeKind::OBJ:
      box({-z[0], -z[0], -z[0]}, {z[0], z[0], z[0]});
      break;
  }
  return b;
}

Bounds shapeBounds(const Shape& s) {
  const Bounds l = localBounds(s);
  Bounds w;
  for (int k = 0; k < 8; ++k)
    w.add(toWorld(
        s, {k & 1 ? l.hi[0] : l.lo[0], k & 2 ? l.hi[1] : l.lo[1], k & 4 ? l.hi[2] : l.lo[2]}));
  return w;
}

void addScene(const Scene& s, Bounds& into) {
  for (const Shape& sh : s.shapes) into.add(shapeBounds(sh));
}

Framing framingOf(const Bounds& b) {
  Framing f;
  bool finite = true;
  for (int i = 0; i < 3; ++i) finite = finite && std::isfinite(b.lo[i]) && std::isfinite(b.hi[i]);
  bool nan = false;
  for (int i = 0; i < 3; ++i) nan = nan || std::isnan(b.lo[i]) || std::isnan(b.hi[i]);
  if (nan) {
    f.why = "the scene has NaN coordinates";
  } else if (b.empty()) {
    f.why = "the run shows no shapes";
  } else if (!finite || !std::isfinite(b.radius()) || b.radius() > 1e9 ||
             std::fabs(b.centre()[0]) + std::fabs(b.centre()[1]) + std::fabs(b.centre()[2]) > 1e9) {
    f.why = "the scene is too large to frame (beyond 1e9 units)";
  } else {
    f.ok = true;
    f.centre = b.centre();
    // A single point (zero-sized shapes) still gets a view of some size around it.
    f.radius = std::max(b.radius(), 1e-3);
  }
  return f;
}

}  // namespace acumen::scene
