#include "core/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace acumen::scene {

namespace {

constexpr size_t kMaxDescription = 120;
constexpr int kMaxDescribeDepth = 4;

void describeInto(const Value& v, std::string& out, int depth) {
  if (out.size() > kMaxDescription) return;
  switch (v.kind()) {
    case ValueKind::Int:
      out += std::to_string(v.asInt());
      return;
    case ValueKind::Double:
      out += formatDouble(v.asDouble());
      return;
    case ValueKind::Bool:
      out += v.asBool() ? "true" : "false";
      return;
    case ValueKind::String:
      out += '"';
      out += v.str().substr(0, kMaxDescription);
      out += '"';
      return;
    case ValueKind::Vector:
    case ValueKind::List: {
      if (depth >= kMaxDescribeDepth) {
        out += "[...]";
        return;
      }
      out += v.isList() ? "(" : "[";
      const ValueVec& es = v.elems();
      for (size_t i = 0; i < es.size(); ++i) {
        if (i) out += ", ";
        if (out.size() > kMaxDescription) {
          out += "...";
          break;
        }
        describeInto(es[i], out, depth + 1);
      }
      out += v.isList() ? ")" : "]";
      return;
    }
    case ValueKind::ObjRef:
      out += "an object reference";
      return;
    case ValueKind::None:
      out += "#none";
      return;
    case ValueKind::ClassName:
      out += "type(" + v.className() + ")";
      return;
    case ValueKind::ResultType:
      out += resultTypeSpelling(v.resultType());
      return;
  }
}

std::string formatTime(double t) {
  return formatDouble(t);
}

// Builds the diagnostic of 10.10: it names the object, the simulated time and the value.
bool fail(const SceneContext& ctx, const char* field, const std::string& problem,
          Diagnostic& diag) {
  diag = Diagnostic{};
  diag.severity = Severity::Error;
  diag.kind = DiagKind::Scene;
  diag.range = ctx.range;
  std::string who = ctx.objectName.empty() ? std::string("an object") : ctx.objectName;
  diag.message =
      problem + " (in `" + field + "` of " + who + " at time " + formatTime(ctx.time) + ")";
  return false;
}

bool isFinite(double d) {
  return std::isfinite(d);
}

// Exactly three numbers -> out. Returns false when the form is wrong.
bool readVec3(const Value& v, Vec3& out) {
  if (!v.isVector() || v.size() != 3) return false;
  const ValueVec& es = v.elems();
  for (int i = 0; i < 3; ++i) {
    if (!es[i].isNumber()) return false;
    out[i] = es[i].asDouble();
  }
  return true;
}

bool allFinite(const Vec3& v) {
  return isFinite(v[0]) && isFinite(v[1]) && isFinite(v[2]);
}

bool kindFromString(const std::string& s, ShapeKind& k) {
  static const std::pair<const char*, ShapeKind> kinds[] = {
      {"Box", ShapeKind::Box},       {"Cylinder", ShapeKind::Cylinder}, {"Cone", ShapeKind::Cone},
      {"Sphere", ShapeKind::Sphere}, {"Text", ShapeKind::Text},         {"OBJ", ShapeKind::OBJ}};
  for (const auto& [name, kind] : kinds) {
    if (s == name) {
      k = kind;
      return true;
    }
  }
  return false;
}

// The size of 10.4, by kind. Sizes are taken as absolute values.
bool readSize(ShapeKind k, const Value& v, Vec3& size, const char** problem) {
  size = {0, 0, 0};
  auto scalar = [&](const Value& x) -> bool {
    if (x.isNumber()) {
      size[0] = x.asDouble();
      return true;
    }
    return false;
  };
  auto fixed = [&](size_t n) -> bool {
    if (!v.isVector() || v.size() != n) return false;
    for (size_t i = 0; i < n; ++i) {
      if (!v.elems()[i].isNumber()) return false;
      size[i] = v.elems()[i].asDouble();
    }
    return true;
  };
  bool ok = false;
  switch (k) {
    case ShapeKind::Sphere:
      ok = scalar(v) || (v.isVector() && v.size() == 1 && scalar(v.elems()[0]));
      *problem = "the size of a sphere must be a number";
      break;
    case ShapeKind::Cylinder:
    case ShapeKind::Cone:
      ok = fixed(2);
      *problem = "the size of a cylinder or cone must be two numbers";
      break;
    case ShapeKind::Box:
      ok = fixed(3);
      *problem = "the size of a box must be three numbers";
      break;
    case ShapeKind::Text:
    case ShapeKind::OBJ:
      ok = scalar(v);
      *problem = "the size of a text or OBJ must be a number";
      break;
  }
  if (!ok) return false;
  for (double& c : size) c = std::fabs(c);
  return true;
}

// QUIRK-12: an integer in decimal, a double truncated toward zero like Java's (int) cast
// (NaN -> 0, out-of-range values saturate).
std::string textOf(const Value& v) {
  if (v.isInt()) return std::to_string(v.asInt());
  double d = v.asDouble();
  long long n = 0;
  if (std::isnan(d)) {
    n = 0;
  } else if (d >= 2147483647.0) {
    n = 2147483647LL;
  } else if (d <= -2147483648.0) {
    n = -2147483648LL;
  } else {
    n = static_cast<long long>(std::trunc(d));
  }
  return std::to_string(n);
}

// The first kMaxTextCharacters code points of UTF-8 text, then "…" if anything was cut.
void capText(std::string& text) {
  size_t chars = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) continue;  // a continuation byte
    if (++chars > kMaxTextCharacters) {
      text.resize(i);
      text += "\u2026";
      return;
    }
  }
}

bool fileReadable(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return f.good();
}

// One entry of 10.3, checked in 2013's order: kind, size, position, colour, angles, extra.
bool readEntry(const Value& e, uint32_t objectKey, uint32_t index, const SceneContext& ctx,
               Shape& s, Diagnostic& diag) {
  const char* field = "_3D";
  if (!e.isVector())
    return fail(ctx, field, describeValue(e) + " is not a valid `_3D` value", diag);
  // 2013 entries have 5 or 6 elements (10.3); the 2015 dialect's named-attribute shapes desugar
  // to 7 (kind, centre, size, colour, rotation, coordinates, transparency) or, for Text and OBJ,
  // 8 with the content sixth (DIALECT-2015 2.5).
  // (The message is made only for an entry that fails: describing every entry cost more
  // than reading it.)
  const auto lengths = [&] {
    return "an entry must have 5 or 6 elements (7, or 8 for Text and OBJ, in the 2015 form), "
           "but " +
           describeValue(e) + " has " + std::to_string(e.size());
  };
  if (e.size() < 5 || e.size() > 8) return fail(ctx, field, lengths(), diag);
  const ValueVec& el = e.elems();
  s = Shape{};
  s.id = {objectKey, index};
  if (!el[0].isString() || !kindFromString(el[0].str(), s.kind))
    return fail(ctx, field, describeValue(el[0]) + " is not a shape kind", diag);
  const bool hasContent = s.kind == ShapeKind::Text || s.kind == ShapeKind::OBJ;
  const bool form2015 = e.size() >= 7;
  if (form2015 && e.size() != (hasContent ? 8u : 7u)) return fail(ctx, field, lengths(), diag);
  const char* sizeProblem = "";
  if (!readSize(s.kind, el[2], s.size, &sizeProblem))
    return fail(ctx, field, std::string(sizeProblem) + ", not " + describeValue(el[2]), diag);
  const char* vec3Problem = "position, colour and angles must be vectors of three numbers";
  if (!readVec3(el[1], s.position))
    return fail(ctx, field, std::string(vec3Problem) + "; the position is " + describeValue(el[1]),
                diag);
  if (!readVec3(el[3], s.colour))
    return fail(ctx, field, std::string(vec3Problem) + "; the colour is " + describeValue(el[3]),
                diag);
  if (!readVec3(el[4], s.angles))
    return fail(ctx, field, std::string(vec3Problem) + "; the angles are " + describeValue(el[4]),
                diag);
  // NaN or infinite geometry cannot be drawn (and would poison the renderer's bounds).
  if (!allFinite(s.position))
    return fail(ctx, field, "the position must be finite, not " + describeValue(el[1]), diag);
  if (!allFinite(s.size))
    return fail(ctx, field, "the size must be finite, not " + describeValue(el[2]), diag);
  if (!allFinite(s.colour))
    return fail(ctx, field, "the colour must be finite, not " + describeValue(el[3]), diag);
  if (!allFinite(s.angles))
    return fail(ctx, field, "the angles must be finite, not " + describeValue(el[4]), diag);
  for (double& c : s.colour) c = std::clamp(c, 0.0, 1.0);

  const Value* extra = e.size() == 6 || (form2015 && hasContent) ? &el[5] : nullptr;
  if (form2015) {
    const Value& coords = el[hasContent ? 6 : 5];
    const Value& t = el[hasContent ? 7 : 6];
    if (!coords.isString())
      return fail(ctx, field,
                  "the coordinates must be \"Global\" or \"Camera\", not " + describeValue(coords),
                  diag);
    if (!t.isNumber())
      return fail(ctx, field, "the transparency must be a number, not " + describeValue(t), diag);
    double tv = t.asDouble();
    if (!(tv <= 1.0))
      return fail(ctx, field, "the transparency must be at most 1, not " + describeValue(t), diag);
    // Negative is opaque; 0..1 translucent (2.5). Camera-fixed shapes are drawn in world space.
    s.transparent = tv >= 0.0;
  }
  switch (s.kind) {
    case ShapeKind::Text:
      if (!extra || !(extra->isString() || extra->isNumber()))
        return fail(ctx, field,
                    "the text must be a string or a number, not " +
                        (extra ? describeValue(*extra) : std::string("missing")),
                    diag);
      s.text = extra->isString() ? extra->str() : textOf(*extra);
      capText(s.text);
      break;
    case ShapeKind::OBJ:
      if (!extra || !extra->isString())
        return fail(ctx, field,
                    "the OBJ file name must be a string, not " +
                        (extra ? describeValue(*extra) : std::string("missing")),
                    diag);
      s.text = ctx.objDirectory.empty() ? extra->str() : ctx.objDirectory + "/" + extra->str();
      if (ctx.checkObjFiles && !fileReadable(s.text))
        return fail(ctx, field, "the OBJ file cannot be read: " + s.text, diag);
      break;
    default:
      // 10.3: "transparent" makes the shape translucent; any other extra is ignored.
      if (!form2015) s.transparent = extra && extra->isString() && extra->str() == "transparent";
      break;
  }
  return true;
}

}  // namespace

const char* shapeKindName(ShapeKind k) {
  switch (k) {
    case ShapeKind::Box:
      return "Box";
    case ShapeKind::Cylinder:
      return "Cylinder";
    case ShapeKind::Cone:
      return "Cone";
    case ShapeKind::Sphere:
      return "Sphere";
    case ShapeKind::Text:
      return "Text";
    case ShapeKind::OBJ:
      return "OBJ";
  }
  return "?";
}

std::string describeValue(const Value& v) {
  std::string out;
  describeInto(v, out, 0);
  return out;
}

// 10.2: [] | entry | [entry, ...]. Entries do not nest.
bool appendShapes(const Value& v, uint32_t objectKey, const SceneContext& ctx,
                  std::vector<Shape>& out, Diagnostic& diag) {
  if (!v.isVector())
    return fail(ctx, "_3D", describeValue(v) + " is not a valid `_3D` value", diag);
  const ValueVec& es = v.elems();
  if (es.empty()) return true;
  const size_t start = out.size();
  Shape s;
  if (!es[0].isVector()) {  // a single entry (or a malformed one: its checks say why)
    if (!readEntry(v, objectKey, 0, ctx, s, diag)) return false;
    out.push_back(std::move(s));
    return true;
  }
  for (size_t i = 0; i < es.size(); ++i) {
    const Value& e = es[i];
    bool nested = e.isVector() && e.size() > 0 && e.elems()[0].isVector();
    if (!e.isVector() || e.size() == 0 || nested) {
      out.resize(start);
      return fail(ctx, "_3D",
                  describeValue(e) + " is not a valid `_3D` value" +
                      (nested ? " (entries cannot be nested)" : ""),
                  diag);
    }
    if (!readEntry(e, objectKey, static_cast<uint32_t>(i), ctx, s, diag)) {
      out.resize(start);
      return false;
    }
    out.push_back(std::move(s));
  }
  return true;
}

bool parseView(const Value& v, const SceneContext& ctx, Camera& out, Diagnostic& diag) {
  out = Camera{};
  if (v.isVector() && v.size() == 0) return true;
  const char* problem = "`_3DView` must be [] or [[px, py, pz], [a, b, c]]";
  if (!v.isVector() || v.size() != 2 || !readVec3(v.elems()[0], out.eye) ||
      !readVec3(v.elems()[1], out.orientation)) {
    out = Camera{};
    return fail(ctx, "_3DView", std::string(problem) + ", not " + describeValue(v), diag);
  }
  if (!allFinite(out.eye) || !allFinite(out.orientation)) {
    out = Camera{};
    return fail(ctx, "_3DView", "the camera must be finite, not " + describeValue(v), diag);
  }
  out.custom = true;
  return true;
}

Mat3 rotX(double a) {
  double c = std::cos(a), s = std::sin(a);
  return {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
Mat3 rotY(double a) {
  double c = std::cos(a), s = std::sin(a);
  return {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
Mat3 rotZ(double a) {
  double c = std::cos(a), s = std::sin(a);
  return {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}

Vec3 mul(const Mat3& m, const Vec3& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
          m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

Mat3 shapeRotation(const Vec3& a) {
  return mul(rotZ(a[2]), mul(rotY(-a[1]), rotX(a[0])));
}

Vec3 toWorld(const Shape& s, const Vec3& local) {
  Vec3 r = mul(shapeRotation(s.angles), local);
  return {s.position[0] + r[0], s.position[1] + r[1], s.position[2] + r[2]};
}

// 10.7. Default: view = Rx(-3.5pi/8) * 0.35 * Rz(pi/10), eye at view (0, 0, 2.414). The
// uniform 0.35 does not change the picture, so the rigid pose has its eye at
// Rz(-pi/10) * Rx(3.5pi/8) * (0, 0, 2.414 / 0.35) and camera axes R^T e_i.
// `_3DView`: camera -> world = Rz(c) * Rx(a) * Ry(-b) * B, where B maps the camera's
// (right, up, back) to the world's (+x, +z, -y) (looking along +y).
CameraPose cameraPose(const Camera& c) {
  CameraPose p;
  if (!c.custom) {
    constexpr double kPi = 3.14159265358979323846;
    Mat3 inv = mul(rotZ(-kPi / 10), rotX(3.5 * kPi / 8));
    p.eye = mul(inv, Vec3{0, 0, (1.0 + std::sqrt(2.0)) / 0.35});
    p.right = mul(inv, Vec3{1, 0, 0});
    p.up = mul(inv, Vec3{0, 1, 0});
    p.back = mul(inv, Vec3{0, 0, 1});
    return p;
  }
  const Vec3& o = c.orientation;
  Mat3 r = mul(rotZ(o[2]), mul(rotX(o[0]), rotY(-o[1])));
  p.eye = c.eye;
  p.right = mul(r, Vec3{1, 0, 0});
  p.up = mul(r, Vec3{0, 0, 1});
  p.back = mul(r, Vec3{0, -1, 0});
  return p;
}

}  // namespace acumen::scene
