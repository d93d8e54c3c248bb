// Run-time values (spec section 5). Immutable; copying a Value is cheap (scalars inline,
// strings and vectors shared through an intrusive reference count, so a Value is 16 bytes:
// the object store keeps every field in one array of them, and the hot loops read it). Object
// references are store indices; their printed id
// (#0.1) comes from the object store.
#pragma once

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace acumen {

enum class ValueKind : uint8_t {
  Int,     // 32-bit two's complement
  Double,  // IEEE binary64
  Bool,
  String,
  Vector,      // elements of any kinds (a matrix is a vector of vectors)
  List,        // only produced by `children`: object references
  ObjRef,      // a live (or dangling) object; objectIndex() into the store
  None,        // #none, the parent of Main
  ClassName,   // a class as a value; className()
  ResultType,  // @Discrete, @FixedPoint, @Continuous
};

// Initial: the start of a Reference 2015 run (DIALECT-2015 3.3); a discrete step.
enum class ResultType : uint8_t { Discrete, FixedPoint, Continuous, Initial };
const char* resultTypeSpelling(ResultType r);  // "@Discrete" ...

class Value;
using ValueVec = std::vector<Value>;

// A string or a vector shared by values (value.cpp).
struct HeapBox {
  mutable std::atomic<uint32_t> refs{1};
};

class Value {
 public:
  Value() : kind_(ValueKind::Int) { u_.i = 0; }
  Value(const Value& o) : kind_(o.kind_), u_(o.u_) { retain(); }
  Value(Value&& o) noexcept : kind_(o.kind_), u_(o.u_) {
    o.kind_ = ValueKind::Int;
    o.u_.i = 0;
  }
  Value& operator=(const Value& o) {
    o.retain();  // first: o may be owned by what this value releases
    release();
    kind_ = o.kind_;
    u_ = o.u_;
    return *this;
  }
  Value& operator=(Value&& o) noexcept {
    if (this == &o) return *this;
    ValueKind k = o.kind_;
    auto u = o.u_;
    o.kind_ = ValueKind::Int;
    o.u_.i = 0;
    release();
    kind_ = k;
    u_ = u;
    return *this;
  }
  ~Value() { release(); }

  static Value integer(int32_t v) {
    Value x(ValueKind::Int);
    x.u_.i = v;
    return x;
  }
  static Value real(double v) {
    Value x(ValueKind::Double);
    x.u_.d = v;
    return x;
  }
  static Value boolean(bool v) {
    Value x(ValueKind::Bool);
    x.u_.b = v;
    return x;
  }
  static Value string(std::string s);
  static Value vector(ValueVec elems);
  static Value list(ValueVec objrefs);
  static Value object(uint32_t storeIndex) {
    Value x(ValueKind::ObjRef);
    x.u_.o = storeIndex;
    return x;
  }
  static Value none() { return Value(ValueKind::None); }
  // `name` must outlive the value (class names are interned by the compiled model).
  static Value className(const std::string* name) {
    Value x(ValueKind::ClassName);
    x.u_.cls = name;
    return x;
  }
  static Value resultType(ResultType r) {
    Value x(ValueKind::ResultType);
    x.u_.r = r;
    return x;
  }

  // Overwrites the value with a double in place (cheap when it holds no heap data).
  void setReal(double v) {
    release();
    kind_ = ValueKind::Double;
    u_.d = v;
  }

  // The elements of a vector that no other value shares, for an update in place (a kernel's
  // commit); nullptr otherwise.
  ValueVec* uniqueElems();

  // Replaces the number of a value known to hold a Double (no heap data to release).
  void overwriteDouble(double v) { u_.d = v; }

  ValueKind kind() const { return kind_; }
  // Where the kind and the number sit in a Value (native kernels read and write them).
  static constexpr size_t kindOffset() { return offsetof(Value, kind_); }
  static constexpr size_t payloadOffset() { return offsetof(Value, u_); }
  // Where a vector's elements begin and end, as byte offsets from its heap box (which holds
  // the reference count at offset 0); false when this standard library's vector layout is
  // not the expected pair of pointers (then native code does not read vectors).
  static bool vectorLayout(int32_t& begin, int32_t& end);
  bool isInt() const { return kind_ == ValueKind::Int; }
  bool isDouble() const { return kind_ == ValueKind::Double; }
  bool isNumber() const { return kind_ == ValueKind::Int || kind_ == ValueKind::Double; }
  bool isBool() const { return kind_ == ValueKind::Bool; }
  bool isString() const { return kind_ == ValueKind::String; }
  bool isVector() const { return kind_ == ValueKind::Vector; }
  bool isList() const { return kind_ == ValueKind::List; }
  bool isObject() const { return kind_ == ValueKind::ObjRef; }

  double rawDouble() const { return u_.d; }  // the bits of a Double (undefined for others)
  int32_t asInt() const { return u_.i; }
  double asDouble() const { return kind_ == ValueKind::Int ? static_cast<double>(u_.i) : u_.d; }
  bool asBool() const { return u_.b; }
  uint32_t objectIndex() const { return u_.o; }
  const std::string& className() const { return *u_.cls; }
  ResultType resultType() const { return u_.r; }
  const std::string& str() const;
  const ValueVec& elems() const;  // Vector and List
  size_t size() const { return elems().size(); }

  // Structural, kind-sensitive equality of spec 5.2 (1 == 1.0 is false; NaN ~= NaN).
  friend bool operator==(const Value& a, const Value& b);
  // Same, but doubles compare by bit pattern (FIX-14), for the "did anything change" test.
  static bool sameBits(const Value& a, const Value& b) {
    if (a.kind_ == ValueKind::Double && b.kind_ == ValueKind::Double)  // the hot case, inline
      return std::bit_cast<uint64_t>(a.u_.d) == std::bit_cast<uint64_t>(b.u_.d);
    return sameBitsOther(a, b);
  }

 private:
  explicit Value(ValueKind k) : kind_(k) { u_.i = 0; }
  static bool sameBitsOther(const Value& a, const Value& b);
  static bool onHeap(ValueKind k) {
    return k == ValueKind::String || k == ValueKind::Vector || k == ValueKind::List;
  }
  void retain() const {
    if (onHeap(kind_)) u_.h->refs.fetch_add(1, std::memory_order_relaxed);
  }
  void release() {
    if (onHeap(kind_) && u_.h->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) destroy();
  }
  void destroy();  // the last reference to a heap box went away
  ValueKind kind_;
  union {
    int32_t i;
    double d;
    bool b;
    uint32_t o;
    const std::string* cls;
    ResultType r;
    const HeapBox* h;  // String: a StringBox, Vector and List: a VectorBox (value.cpp)
  } u_;
};

static_assert(sizeof(Value) == 16, "the store's slots and the kernels' loads assume 16 bytes");

// Java's Double.toString formatting (spec 11.9, 12.4): 0.01, 1.0E-4, 10.009999999999831.
std::string formatDouble(double d);
// A value in source form ("Fly", [1, 2.5], #0.2, Ball, @Continuous); objectName prints the id
// of a store index (without it references print as #<index>).
std::string formatValue(const Value& v,
                        const std::function<std::string(uint32_t)>& objectName = nullptr);
// "integer", "double", "vector", ... for error messages.
const char* valueKindName(ValueKind k);

}  // namespace acumen
