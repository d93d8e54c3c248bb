// The object store (spec 7): live objects with ids #0, #0.0, #0.1 ..., parent/children, and
// every object's fields in contiguous slots of one array. Store indices are never reused, so
// an object reference stays meaningful (or detectably dangling, FIX-12) for the whole run.
//
// Sized for 10^7 objects: a record is 32 bytes. An id is not stored as a path but as the
// object that created it plus an ordinal (#0.1.2 is child 2 of #0.1, whatever its parent is
// now), so ids are compared by walking up that chain and formatted only when printed; only
// objects that have children own a children list.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/eval/grow_array.h"
#include "core/eval/program.h"
#include "core/eval/value.h"

namespace acumen {

inline constexpr uint32_t kNoObject = 0xffffffffu;

struct ObjectRec {
  int32_t cls = -1;
  uint32_t parent = kNoObject;     // now (move and terminate change it)
  uint32_t creator = kNoObject;    // the parent at creation: the id is creator's id + ordinal
  int32_t ordinal = 0;             // the id's last component
  int32_t nextChild = 0;           // the ordinal of the next object this one creates
  uint32_t base = 0;               // first slot
  uint32_t childList = kNoObject;  // into Store's children lists; kNoObject: no children yet
  uint32_t depth : 31;             // the id's length: #0 is 1, #0.1.2 is 3
  uint32_t alive : 1;
  ObjectRec() : depth(0), alive(1) {}
};
static_assert(sizeof(ObjectRec) == 32, "10^7 objects must stay small (issue 16)");

// Ascending id order of 7.2 on id paths: component by component, a prefix first.
bool idLess(const std::vector<int32_t>& a, const std::vector<int32_t>& b);

class Store {
 public:
  GrowArray<ObjectRec> objects;
  GrowArray<Value> slots;
  uint32_t liveCount = 0;
  uint64_t structureVersion = 0;  // bumped when objects appear, disappear or move

  static constexpr uint32_t kMain = 0;
  static constexpr uint32_t kSimulator = 1;

  // Adds an object (7.5 steps 4 and 5), fields left at 0: with no parent, the root #0;
  // otherwise the parent's next child (its id: the parent's id and the parent's nextChild).
  uint32_t add(int32_t cls, uint32_t parent, size_t fieldCount);
  void setParent(uint32_t obj, uint32_t newParent);
  void remove(uint32_t obj);  // terminate: children go to the removed object's parent

  Value& slot(uint32_t obj, int32_t s) {
    return slots[objects[obj].base + static_cast<uint32_t>(s)];
  }
  const Value& slot(uint32_t obj, int32_t s) const {
    return slots[objects[obj].base + static_cast<uint32_t>(s)];
  }
  // The current children, in ascending id order (7.8).
  const std::vector<uint32_t>& children(uint32_t obj) const {
    uint32_t l = objects[obj].childList;
    return l == kNoObject ? kNone : childLists_[l];
  }
  bool hasChildren(uint32_t obj) const { return !children(obj).empty(); }
  std::string idText(uint32_t obj) const;           // "#0.1.2", formatted now
  std::vector<int32_t> idPath(uint32_t obj) const;  // {0, 1, 2}
  bool idLess(uint32_t a, uint32_t b) const;        // ascending id order (7.2)
  // Live objects in ascending id order (7.2); `out` is reused.
  void liveInIdOrder(std::vector<uint32_t>& out) const;

 private:
  static const std::vector<uint32_t> kNone;
  std::vector<std::vector<uint32_t>> childLists_;
  std::vector<uint32_t>& childrenOf(uint32_t obj);
  void insertChild(uint32_t parent, uint32_t child);
};

std::string idToText(const std::vector<int32_t>& id);

}  // namespace acumen
