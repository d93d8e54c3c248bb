// The object store: creation, re-parenting and removal of objects (spec 7.2, 7.5, 7.6).
#include "core/eval/store.h"

#include <algorithm>

namespace acumen {

const std::vector<uint32_t> Store::kNone;

bool idLess(const std::vector<int32_t>& a, const std::vector<int32_t>& b) {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
}

std::string idToText(const std::vector<int32_t>& id) {
  std::string s = "#";
  for (size_t i = 0; i < id.size(); ++i) {
    if (i) s += '.';
    s += std::to_string(id[i]);
  }
  return s;
}

std::vector<int32_t> Store::idPath(uint32_t obj) const {
  std::vector<int32_t> path(objects[obj].depth);
  for (size_t i = path.size(); i-- > 0; obj = objects[obj].creator) path[i] = objects[obj].ordinal;
  return path;
}

std::string Store::idText(uint32_t obj) const {
  return idToText(idPath(obj));
}

// Two ids are compared where their creator chains meet: the components below the common
// prefix decide, or, when one id is a prefix of the other, the shorter comes first.
bool Store::idLess(uint32_t a, uint32_t b) const {
  if (a == b) return false;
  const ObjectRec* ra = &objects[a];
  const ObjectRec* rb = &objects[b];
  if (ra->creator == rb->creator) return ra->ordinal < rb->ordinal;  // siblings by creation
  const uint32_t da = ra->depth, db = rb->depth;
  uint32_t x = a, y = b;
  for (uint32_t d = da; d > db; --d) x = objects[x].creator;
  for (uint32_t d = db; d > da; --d) y = objects[y].creator;
  if (x == y) return da < db;  // a prefix first
  while (objects[x].creator != objects[y].creator) {
    x = objects[x].creator;
    y = objects[y].creator;
  }
  return objects[x].ordinal < objects[y].ordinal;
}

std::vector<uint32_t>& Store::childrenOf(uint32_t obj) {
  uint32_t& l = objects[obj].childList;
  if (l == kNoObject) {
    l = static_cast<uint32_t>(childLists_.size());
    childLists_.emplace_back();
  }
  return childLists_[l];
}

// A new object is usually its parent's greatest child: appended without a search.
void Store::insertChild(uint32_t parent, uint32_t child) {
  std::vector<uint32_t>& ch = childrenOf(parent);
  if (ch.empty() || idLess(ch.back(), child)) {
    ch.push_back(child);
    return;
  }
  auto pos = std::upper_bound(ch.begin(), ch.end(), child,
                              [&](uint32_t x, uint32_t y) { return idLess(x, y); });
  ch.insert(pos, child);
}

uint32_t Store::add(int32_t cls, uint32_t parent, size_t fieldCount) {
  ObjectRec r;
  r.cls = cls;
  r.parent = parent;
  r.creator = parent;
  if (parent != kNoObject) {
    r.ordinal = objects[parent].nextChild++;
    r.depth = objects[parent].depth + 1;
  } else {
    r.depth = 1;
  }
  r.base = static_cast<uint32_t>(slots.size());
  slots.resize(slots.size() + fieldCount);
  auto index = static_cast<uint32_t>(objects.size());
  objects.push_back(r);
  if (parent != kNoObject) insertChild(parent, index);
  ++liveCount;
  ++structureVersion;
  return index;
}

void Store::setParent(uint32_t obj, uint32_t newParent) {
  uint32_t old = objects[obj].parent;
  if (old == newParent) return;
  if (old != kNoObject) {
    auto& ch = childrenOf(old);
    ch.erase(std::remove(ch.begin(), ch.end(), obj), ch.end());
  }
  objects[obj].parent = newParent;
  if (newParent != kNoObject) insertChild(newParent, obj);
  ++structureVersion;
}

void Store::remove(uint32_t obj) {
  if (!objects[obj].alive) return;
  std::vector<uint32_t> kids = children(obj);
  for (uint32_t c : kids) setParent(c, objects[obj].parent);
  setParent(obj, kNoObject);
  ObjectRec& r = objects[obj];
  r.alive = 0;
  if (r.childList != kNoObject) std::vector<uint32_t>().swap(childLists_[r.childList]);
  --liveCount;
  ++structureVersion;
  // Release the field values (vectors, strings) of the removed object.
  size_t n = (obj + 1 < objects.size() ? objects[obj + 1].base : slots.size()) - r.base;
  for (size_t i = 0; i < n; ++i) slots[r.base + i] = Value();
}

// Objects are usually created in id order already (a check costs one pass); otherwise sorted.
void Store::liveInIdOrder(std::vector<uint32_t>& out) const {
  out.clear();
  for (uint32_t i = 0; i < objects.size(); ++i)
    if (objects[i].alive) out.push_back(i);
  auto less = [&](uint32_t a, uint32_t b) { return idLess(a, b); };
  if (!std::is_sorted(out.begin(), out.end(), less)) std::sort(out.begin(), out.end(), less);
}

}  // namespace acumen
