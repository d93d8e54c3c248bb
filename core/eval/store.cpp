// The object store: creation, re-parenting and removal of objects (spec 7.2, 7.5, 7.6).
#include "core/eval/store.h"

#include <algorithm>

namespace acumen {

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

static void insertChild(std::vector<ObjectRec>& objs, uint32_t parent, uint32_t child) {
  auto& ch = objs[parent].children;
  auto pos = std::upper_bound(ch.begin(), ch.end(), child, [&](uint32_t x, uint32_t y) {
    return idLess(objs[x].id, objs[y].id);
  });
  ch.insert(pos, child);
}

uint32_t Store::add(int32_t cls, uint32_t parent, size_t fieldCount, std::vector<int32_t> id) {
  ObjectRec r;
  r.idText = idToText(id);
  r.id = std::move(id);
  r.cls = cls;
  r.parent = parent;
  r.base = static_cast<uint32_t>(slots.size());
  slots.resize(slots.size() + fieldCount);
  auto index = static_cast<uint32_t>(objects.size());
  objects.push_back(std::move(r));
  if (parent != kNoObject) insertChild(objects, parent, index);
  ++liveCount;
  ++structureVersion;
  return index;
}

void Store::setParent(uint32_t obj, uint32_t newParent) {
  uint32_t old = objects[obj].parent;
  if (old == newParent) return;
  if (old != kNoObject) {
    auto& ch = objects[old].children;
    ch.erase(std::remove(ch.begin(), ch.end(), obj), ch.end());
  }
  objects[obj].parent = newParent;
  if (newParent != kNoObject) insertChild(objects, newParent, obj);
  ++structureVersion;
}

void Store::remove(uint32_t obj) {
  ObjectRec& r = objects[obj];
  if (!r.alive) return;
  std::vector<uint32_t> kids = r.children;
  for (uint32_t c : kids) setParent(c, r.parent);
  setParent(obj, kNoObject);
  r.alive = false;
  --liveCount;
  ++structureVersion;
  // Release the field values (vectors, strings) of the removed object.
  size_t n = (obj + 1 < objects.size() ? objects[obj + 1].base : slots.size()) - r.base;
  for (size_t i = 0; i < n; ++i) slots[r.base + i] = Value();
}

void Store::liveInIdOrder(std::vector<uint32_t>& out) const {
  out.clear();
  for (uint32_t i = 0; i < objects.size(); ++i)
    if (objects[i].alive) out.push_back(i);
  std::sort(out.begin(), out.end(),
            [&](uint32_t a, uint32_t b) { return idLess(objects[a].id, objects[b].id); });
}

}  // namespace acumen
