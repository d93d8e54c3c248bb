#include "render/frame_request.h"

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace acumen::render {
namespace {

template <class T>
void put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

void putString(std::string& out, const std::string& s) {
  put(out, static_cast<uint32_t>(s.size()));
  out += s;
}

struct Reader {
  std::string_view in;
  bool ok = true;
  template <class T>
  T get() {
    T v{};
    if (in.size() < sizeof v) {
      ok = false;
      return v;
    }
    std::memcpy(&v, in.data(), sizeof v);
    in.remove_prefix(sizeof v);
    return v;
  }
  std::string getString() {
    const auto n = get<uint32_t>();
    if (!ok || in.size() < n) {
      ok = false;
      return {};
    }
    std::string s(in.substr(0, n));
    in.remove_prefix(n);
    return s;
  }
};

constexpr uint32_t kMagic = 0x41435246;  // "ACRF"

}  // namespace

void encodeRequest(const FrameRequest& r, std::string& out) {
  out.clear();
  put(out, kMagic);
  put(out, static_cast<int32_t>(r.width));
  put(out, static_cast<int32_t>(r.height));
  put(out, static_cast<uint8_t>(r.grid));
  put(out, r.world);
  put(out, static_cast<uint8_t>(r.fit.ok));
  put(out, r.fit.centre);
  put(out, r.fit.radius);
  const scene::Scene& s = r.scene;
  put(out, s.time);
  put(out, static_cast<uint8_t>(s.showAxes));
  put(out, static_cast<uint8_t>(s.camera.custom));
  put(out, s.camera.eye);
  put(out, s.camera.orientation);
  put(out, static_cast<uint32_t>(s.shapes.size()));
  for (const scene::Shape& sh : s.shapes) {
    put(out, sh.id.object);
    put(out, sh.id.index);
    put(out, static_cast<uint8_t>(sh.kind));
    put(out, sh.position);
    put(out, sh.size);
    put(out, sh.colour);
    put(out, sh.angles);
    put(out, static_cast<uint8_t>(sh.transparent));
    put(out, sh.opacity);
    putString(out, sh.text);
  }
}

bool decodeRequest(std::string_view in, FrameRequest& r, std::string* error) {
  Reader rd{in};
  auto fail = [&](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (rd.get<uint32_t>() != kMagic) return fail("not a frame request");
  r.width = rd.get<int32_t>();
  r.height = rd.get<int32_t>();
  r.grid = rd.get<uint8_t>() != 0;
  r.world = rd.get<std::array<double, 16>>();
  r.fit.ok = rd.get<uint8_t>() != 0;
  r.fit.centre = rd.get<scene::Vec3>();
  r.fit.radius = rd.get<double>();
  scene::Scene& s = r.scene;
  s.clear();
  s.time = rd.get<double>();
  s.showAxes = rd.get<uint8_t>() != 0;
  s.camera.custom = rd.get<uint8_t>() != 0;
  s.camera.eye = rd.get<scene::Vec3>();
  s.camera.orientation = rd.get<scene::Vec3>();
  const auto n = rd.get<uint32_t>();
  if (!rd.ok) return fail("truncated frame request");
  // Each shape takes at least 100 bytes: a count beyond what is left is corrupt.
  if (n > rd.in.size() / 100 + 1) return fail("malformed frame request (shape count)");
  s.shapes.resize(n);
  for (scene::Shape& sh : s.shapes) {
    sh.id.object = rd.get<uint32_t>();
    sh.id.index = rd.get<uint32_t>();
    const auto kind = rd.get<uint8_t>();
    if (kind > static_cast<uint8_t>(scene::ShapeKind::OBJ)) return fail("malformed shape kind");
    sh.kind = static_cast<scene::ShapeKind>(kind);
    sh.position = rd.get<scene::Vec3>();
    sh.size = rd.get<scene::Vec3>();
    sh.colour = rd.get<scene::Vec3>();
    sh.angles = rd.get<scene::Vec3>();
    sh.transparent = rd.get<uint8_t>() != 0;
    sh.opacity = rd.get<float>();
    sh.text = rd.getString();
    if (!rd.ok) return fail("truncated frame request");
  }
  if (r.width < 1 || r.height < 1 || r.width > 16384 || r.height > 16384)
    return fail("frame size out of range");
  return true;
}

}  // namespace acumen::render
