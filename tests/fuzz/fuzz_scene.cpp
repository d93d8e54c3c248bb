// libFuzzer target (issue 17 item 1c): the `_3D` scene builder (core/scene) on arbitrary
// values. The bytes are decoded into a Value tree (numbers including NaN, infinities and
// huge values, integers, booleans, strings, vectors nested up to 8 deep with up to 64
// entries), which goes through appendShapes (as an object's `_3D`), parseView (as Main's
// `_3DView`) and describeValue. Each must return a shape list or a diagnostic, never crash.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/eval/value.h"
#include "core/scene/scene.h"

namespace {

using acumen::Value;

class Reader {
 public:
  Reader(const uint8_t* d, size_t n) : d_(d), n_(n) {}
  bool empty() const { return i_ >= n_; }
  uint8_t byte() { return i_ < n_ ? d_[i_++] : 0; }
  double real() {
    uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits = bits << 8 | byte();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

 private:
  const uint8_t* d_;
  size_t n_, i_ = 0;
};

// A few byte values choose the values the scene rules care about (spec 10.2-10.4): shape
// names, small numbers, colours in [0, 1]; the rest are raw doubles and nested vectors.
Value decode(Reader& r, int depth) {
  static const char* kNames[] = {"Box", "Cylinder", "Cone",        "Sphere", "Text",
                                 "OBJ", "Blue",     "transparent", "",       "house.obj"};
  const uint8_t tag = r.byte();
  switch (depth >= 8 ? tag % 6 : tag % 8) {
    case 0:
      return Value::real(static_cast<int8_t>(r.byte()) / 4.0);
    case 1:
      return Value::real(r.real());
    case 2:
      return Value::integer(static_cast<int8_t>(r.byte()));
    case 3:
      return Value::boolean(r.byte() & 1);
    case 4:
      return Value::string(kNames[r.byte() % 10]);
    case 5: {
      std::string s;
      for (uint8_t n = r.byte() % 16; n > 0; --n) s.push_back(static_cast<char>(r.byte()));
      return Value::string(s);
    }
    default: {
      acumen::ValueVec elems;
      for (uint8_t n = r.byte() % 65; n > 0 && !r.empty(); --n)
        elems.push_back(decode(r, depth + 1));
      return Value::vector(std::move(elems));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader r(data, size);
  const Value v = decode(r, 0);
  acumen::scene::SceneContext ctx;
  ctx.time = 1.5;
  ctx.objectName = "#0.1 (Fuzz)";
  ctx.checkObjFiles = false;  // no file system access in a fuzz target
  std::vector<acumen::scene::Shape> shapes;
  acumen::Diagnostic diag;
  const bool ok = acumen::scene::appendShapes(v, 1, ctx, shapes, diag);
  if (!ok && diag.message.empty()) __builtin_trap();  // a refusal always says why
  if (!ok && !shapes.empty()) __builtin_trap();       // and appends nothing
  acumen::scene::Camera camera;
  acumen::Diagnostic viewDiag;
  if (!acumen::scene::parseView(v, ctx, camera, viewDiag) && viewDiag.message.empty())
    __builtin_trap();
  (void)acumen::scene::describeValue(v);
  return 0;
}
