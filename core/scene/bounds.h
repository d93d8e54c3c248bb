// How much space a scene takes (issue 14, item 2): axis-aligned bounds of each shape, in model
// coordinates, as render/ draws it (unit shapes of render/shapes.h scaled by the shape's size;
// Text estimated from its length, OBJ fitted to -1..1 times its size). The IDE accumulates
// them over every frame of a run and frames the result (render/framing.h).
#pragma once

#include <limits>
#include <string>

#include "core/scene/scene.h"

namespace acumen::scene {

struct Bounds {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};
  bool empty() const { return !(lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2]); }
  void add(const Vec3& p);
  void add(const Bounds& b);
  Vec3 centre() const;
  double radius() const;  // of the sphere through the corners
};

// The shape's extent in its local frame (before rotation and translation).
Bounds localBounds(const Shape& s);
// Its axis-aligned box in model coordinates (the rotated local box's corners).
Bounds shapeBounds(const Shape& s);
// Every shape of the frame (not the fixed axes and unit cube).
void addScene(const Scene& s, Bounds& into);

// What a camera can frame: a finite, non-empty sphere of sensible size. Otherwise `why` says
// what is wrong (no shapes, infinitely large, NaN) and the default camera must be used.
struct Framing {
  bool ok = false;
  Vec3 centre{0, 0, 0};
  double radius = 0;
  std::string why;
};
Framing framingOf(const Bounds& b);

}  // namespace acumen::scene
