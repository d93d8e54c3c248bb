// Run-time values (spec section 5): construction of the heap kinds, kind-sensitive equality,
// and printing in source form with Java's double formatting (spec 11.9, 12.4).
#include "core/eval/value.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace acumen {

const char* resultTypeSpelling(ResultType r) {
  switch (r) {
    case ResultType::Discrete:
      return "@Discrete";
    case ResultType::FixedPoint:
      return "@FixedPoint";
    case ResultType::Continuous:
      return "@Continuous";
    case ResultType::Initial:
      return "@Initial";
  }
  return "@Discrete";
}

namespace {
struct StringBox : HeapBox {
  explicit StringBox(std::string x) : s(std::move(x)) {}
  std::string s;
};
struct VectorBox : HeapBox {
  explicit VectorBox(ValueVec x) : v(std::move(x)) {}
  ValueVec v;
};
}  // namespace

Value Value::string(std::string s) {
  Value x(ValueKind::String);
  x.u_.h = new StringBox(std::move(s));
  return x;
}

Value Value::vector(ValueVec elems) {
  Value x(ValueKind::Vector);
  x.u_.h = new VectorBox(std::move(elems));
  return x;
}

Value Value::list(ValueVec objrefs) {
  Value x(ValueKind::List);
  x.u_.h = new VectorBox(std::move(objrefs));
  return x;
}

void Value::destroy() {
  if (kind_ == ValueKind::String)
    delete static_cast<const StringBox*>(u_.h);
  else
    delete static_cast<const VectorBox*>(u_.h);
  kind_ = ValueKind::Int;
  u_.i = 0;
}

const std::string& Value::str() const {
  static const std::string empty;
  if (kind_ != ValueKind::String) return empty;
  return static_cast<const StringBox*>(u_.h)->s;
}

const ValueVec& Value::elems() const {
  static const ValueVec empty;
  if (kind_ != ValueKind::Vector && kind_ != ValueKind::List) return empty;
  return static_cast<const VectorBox*>(u_.h)->v;
}

bool Value::vectorLayout(int32_t& begin, int32_t& end) {
  static_assert(offsetof(HeapBox, refs) == 0 && sizeof(HeapBox::refs) == 4);
  struct Layout {
    bool ok;
    int32_t begin, end;
  };
  static const Layout layout = [] {  // probed once: a box of three values
    VectorBox box(ValueVec(3));
    const char* vec = reinterpret_cast<const char*>(&box.v);
    const Value* const* words = reinterpret_cast<const Value* const*>(vec);
    const auto at = static_cast<int32_t>(
        vec - reinterpret_cast<const char*>(static_cast<const HeapBox*>(&box)));
    return Layout{words[0] == box.v.data() && words[1] == box.v.data() + 3, at,
                  at + static_cast<int32_t>(sizeof(Value*))};
  }();
  begin = layout.begin;
  end = layout.end;
  return layout.ok;
}

ValueVec* Value::uniqueElems() {
  if (kind_ != ValueKind::Vector || u_.h->refs.load(std::memory_order_acquire) != 1) return nullptr;
  return &const_cast<VectorBox*>(static_cast<const VectorBox*>(u_.h))->v;
}

namespace {

template <bool Bits>
bool equalImpl(const Value& a, const Value& b) {
  if (a.kind() != b.kind()) return false;
  switch (a.kind()) {
    case ValueKind::Int:
      return a.asInt() == b.asInt();
    case ValueKind::Double:
      if constexpr (Bits) {
        double x = a.asDouble(), y = b.asDouble();
        return std::memcmp(&x, &y, sizeof x) == 0;
      } else {
        return a.asDouble() == b.asDouble();
      }
    case ValueKind::Bool:
      return a.asBool() == b.asBool();
    case ValueKind::String:
      return a.str() == b.str();
    case ValueKind::Vector:
    case ValueKind::List: {
      const ValueVec& u = a.elems();
      const ValueVec& v = b.elems();
      if (&u == &v) {
        if constexpr (Bits) return true;
      }
      if (u.size() != v.size()) return false;
      for (size_t i = 0; i < u.size(); ++i)
        if (!equalImpl<Bits>(u[i], v[i])) return false;
      return true;
    }
    case ValueKind::ObjRef:
      return a.objectIndex() == b.objectIndex();
    case ValueKind::None:
      return true;
    case ValueKind::ClassName:
      return a.className() == b.className();
    case ValueKind::ResultType:
      return a.resultType() == b.resultType();
  }
  return false;
}

}  // namespace

bool operator==(const Value& a, const Value& b) {
  return equalImpl<false>(a, b);
}
bool Value::sameBitsOther(const Value& a, const Value& b) {
  return equalImpl<true>(a, b);
}

// Java's Double.toString: the shortest digits that read back to the same double, in plain
// notation for 1e-3 <= |d| < 1e7 (always with a fractional digit), otherwise as d.dddE[-]n.
std::string formatDouble(double d) {
  if (std::isnan(d)) return "NaN";
  if (std::isinf(d)) return d > 0 ? "Infinity" : "-Infinity";
  if (d == 0) return std::signbit(d) ? "-0.0" : "0.0";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, d, std::chars_format::scientific);
  std::string sci(buf, res.ptr);  // e.g. "-1.2345e-05"
  bool neg = sci[0] == '-';
  if (neg) sci.erase(0, 1);
  size_t e = sci.find('e');
  std::string mant = sci.substr(0, e);
  int exp = std::stoi(sci.substr(e + 1));
  std::string digits;
  for (char c : mant)
    if (c != '.') digits += c;
  std::string out = neg ? "-" : "";
  double a = std::fabs(d);
  if (a >= 1e-3 && a < 1e7) {
    if (exp >= 0) {
      std::string intPart = digits.substr(0, std::min<size_t>(digits.size(), exp + 1));
      while (static_cast<int>(intPart.size()) < exp + 1) intPart += '0';
      std::string frac =
          digits.size() > static_cast<size_t>(exp + 1) ? digits.substr(exp + 1) : "0";
      out += intPart + "." + frac;
    } else {
      out += "0." + std::string(static_cast<size_t>(-exp - 1), '0') + digits;
    }
  } else {
    out += digits.substr(0, 1) + "." + (digits.size() > 1 ? digits.substr(1) : "0") + "E" +
           std::to_string(exp);
  }
  return out;
}

std::string formatValue(const Value& v, const std::function<std::string(uint32_t)>& objectName) {
  switch (v.kind()) {
    case ValueKind::Int:
      return std::to_string(v.asInt());
    case ValueKind::Double:
      return formatDouble(v.asDouble());
    case ValueKind::Bool:
      return v.asBool() ? "true" : "false";
    case ValueKind::String:
      return "\"" + v.str() + "\"";
    case ValueKind::Vector: {
      std::string s = "[";
      const ValueVec& e = v.elems();
      for (size_t i = 0; i < e.size(); ++i) {
        if (i) s += ", ";
        s += formatValue(e[i], objectName);
      }
      return s + "]";
    }
    case ValueKind::List: {
      std::string s;
      for (const Value& e : v.elems()) s += formatValue(e, objectName) + "::";
      return s + "nil";
    }
    case ValueKind::ObjRef:
      return objectName ? objectName(v.objectIndex()) : "#" + std::to_string(v.objectIndex());
    case ValueKind::None:
      return "#none";
    case ValueKind::ClassName:
      return v.className();
    case ValueKind::ResultType:
      return resultTypeSpelling(v.resultType());
  }
  return "?";
}

const char* valueKindName(ValueKind k) {
  switch (k) {
    case ValueKind::Int:
      return "integer";
    case ValueKind::Double:
      return "double";
    case ValueKind::Bool:
      return "boolean";
    case ValueKind::String:
      return "string";
    case ValueKind::Vector:
      return "vector";
    case ValueKind::List:
      return "list";
    case ValueKind::ObjRef:
      return "object reference";
    case ValueKind::None:
      return "#none";
    case ValueKind::ClassName:
      return "class name";
    case ValueKind::ResultType:
      return "result type";
  }
  return "value";
}

}  // namespace acumen
