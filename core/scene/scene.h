// Stage "scene": `_3D` / `_3DView` values -> a plain `Scene` (spec section 10). No GL here:
// the renderer (render/scene_graph.h) and the tests consume these structs.
//
// Validation follows spec 10.2-10.4 and reports the errors of 10.10 with Appendix B's wording.
// A caller (the trace -> frame loop) calls appendShapes() once per object of an output row and
// parseView() once for Main's `_3DView`; the first failing call stops the run (10.10).
#pragma once

#include <array>
#include <compare>
#include <cstdint>
#include <string>
#include <vector>

#include "core/eval/value.h"
#include "core/support/diagnostics.h"

namespace acumen::scene {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;  // row-major: m[row][col]

enum class ShapeKind : uint8_t { Box, Cylinder, Cone, Sphere, Text, OBJ };
const char* shapeKindName(ShapeKind k);  // "Box", ...

// A shape's identity across frames (spec 10.9): the object and the index of the entry in that
// object's entry list (0 for the single-entry form). `object` is any stable per-object key the
// caller chooses (the trace uses the object store index).
struct ShapeId {
  uint32_t object = 0;
  uint32_t index = 0;
  friend auto operator<=>(const ShapeId&, const ShapeId&) = default;
  uint64_t key() const { return (static_cast<uint64_t>(object) << 32) | index; }
};

// A Text is drawn with at most this many characters (code points), the longer rest replaced by
// "…": OpenSceneGraph builds geometry for each glyph, so 10^4 characters took 5 s and 500 MB
// to render and 10^6 did not finish, and no screen shows more than a few hundred.
inline constexpr size_t kMaxTextCharacters = 1000;

struct Shape {
  ShapeId id;
  ShapeKind kind = ShapeKind::Sphere;
  Vec3 position{0, 0, 0};
  // Box: {sx, sy, sz}; Cylinder/Cone: {r, len, 0}; Sphere: {r, 0, 0}; Text/OBJ: {s, 0, 0}.
  // Always absolute values (spec 10.4; for Text and OBJ the spec is silent and we do the same).
  Vec3 size{0, 0, 0};
  Vec3 colour{1, 1, 1};  // each component clamped to [0, 1] (10.6)
  Vec3 angles{0, 0, 0};  // [ax, ay, az] radians, as written; see shapeRotation()
  bool transparent = false;
  // 1 for every `_3D` shape. Below 1: drawn blended at this opacity (the IDE's ghosted copies
  // of compared runs, issue 14); "transparent" (10.4) still means 0.1.
  float opacity = 1.0f;
  // Text: the shown text (QUIRK-12 applied; at most kMaxTextCharacters, see below). OBJ: the
  // resolved path of the file to load.
  std::string text;

  friend bool operator==(const Shape&, const Shape&) = default;
};

// The camera of one frame (10.7).
struct Camera {
  bool custom = false;        // false: the default camera; true: `_3DView` was given
  Vec3 eye{0, 0, 0};          // `_3DView` position (model coordinates)
  Vec3 orientation{0, 0, 0};  // `_3DView` angles [a, b, c]
  friend bool operator==(const Camera&, const Camera&) = default;
};

// A rigid camera pose in model coordinates, ready for any renderer: the eye, and the camera's
// axes (right, up, back = toward the viewer) as world vectors. Horizontal field of view 45 deg.
struct CameraPose {
  Vec3 eye;
  Vec3 right;
  Vec3 up;
  Vec3 back;
  double horizontalFovDegrees = 45.0;
};
CameraPose cameraPose(const Camera& c);

struct Scene {
  double time = 0;
  std::vector<Shape> shapes;  // in the order the caller appended them
  Camera camera;
  bool showAxes = true;  // the fixed elements of 10.8 (axes and the translucent unit cube)

  void clear() {  // keeps capacity, so a frame loop does not reallocate
    shapes.clear();
    camera = Camera{};
    time = 0;
  }
};

// Where a `_3D` value came from, for the diagnostic (10.10 + FIX-15).
struct SceneContext {
  double time = 0;                   // simulated time of the output row
  SourceRange range;                 // the `_3D` (or `_3DView`) assignment; empty if unknown
  std::string objectName;            // e.g. "#0.1 (Ball)"
  std::string objDirectory = "_3D";  // folder of OBJ files (spec: `_3D` beside the model)
  bool checkObjFiles = true;         // false: skip the "cannot be read" file test
};

// Appends the shapes of one object's `_3D` value to `out`. On an error nothing is appended,
// `diag` is set (kind DiagKind::Scene, the context's range, a message naming the simulated
// time, the object and the offending value) and false is returned.
bool appendShapes(const Value& v, uint32_t objectKey, const SceneContext& ctx,
                  std::vector<Shape>& out, Diagnostic& diag);

// Reads Main's `_3DView`: `[]` -> default camera; `[[px,py,pz],[a,b,c]]` -> custom camera.
bool parseView(const Value& v, const SceneContext& ctx, Camera& out, Diagnostic& diag);

// Text of a value for messages: bounded in length and depth, so huge or deeply nested
// values stay readable.
std::string describeValue(const Value& v);

// --- geometry helpers (shared by the renderer and the tests) ------------------------------
Mat3 rotX(double a);
Mat3 rotY(double a);
Mat3 rotZ(double a);
Mat3 mul(const Mat3& a, const Mat3& b);
Vec3 mul(const Mat3& m, const Vec3& v);
// Rz(az) * Ry(-ay) * Rx(ax): the local -> world rotation of 10.5 (QUIRK-11).
Mat3 shapeRotation(const Vec3& angles);
// world = position + shapeRotation(angles) * p
Vec3 toWorld(const Shape& s, const Vec3& local);

}  // namespace acumen::scene
