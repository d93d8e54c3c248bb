// The object store (spec 7): live objects with ids #0, #0.0, #0.1 ..., parent/children, and
// every object's fields in contiguous slots of one array. Store indices are never reused, so
// an object reference stays meaningful (or detectably dangling, FIX-12) for the whole run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/eval/program.h"
#include "core/eval/value.h"

namespace acumen {

inline constexpr uint32_t kNoObject = 0xffffffffu;

struct ObjectRec {
  std::vector<int32_t> id;  // #0.1.2 is {0, 1, 2}
  std::string idText;       // "#0.1.2"
  int32_t cls = -1;
  uint32_t parent = kNoObject;
  int32_t nextChild = 0;
  uint32_t base = 0;  // first slot
  bool alive = true;
  std::vector<uint32_t> children;  // ascending id order (7.8)
};

// Ascending id order of 7.2: component by component, a prefix first.
bool idLess(const std::vector<int32_t>& a, const std::vector<int32_t>& b);

class Store {
 public:
  std::vector<ObjectRec> objects;
  std::vector<Value> slots;
  uint32_t liveCount = 0;
  uint64_t structureVersion = 0;  // bumped when objects appear, disappear or move

  static constexpr uint32_t kMain = 0;
  static constexpr uint32_t kSimulator = 1;

  // Adds an object (7.5 steps 4 and 5): id from the parent's nextChild, fields left at 0.
  uint32_t add(int32_t cls, uint32_t parent, size_t fieldCount, std::vector<int32_t> id);
  void setParent(uint32_t obj, uint32_t newParent);
  void remove(uint32_t obj);  // terminate: children go to the removed object's parent

  Value& slot(uint32_t obj, int32_t s) {
    return slots[objects[obj].base + static_cast<uint32_t>(s)];
  }
  const Value& slot(uint32_t obj, int32_t s) const {
    return slots[objects[obj].base + static_cast<uint32_t>(s)];
  }
  const std::string& idText(uint32_t obj) const { return objects[obj].idText; }
  // Live objects in ascending id order (7.2); `out` is reused.
  void liveInIdOrder(std::vector<uint32_t>& out) const;
};

std::string idToText(const std::vector<int32_t>& id);

}  // namespace acumen
