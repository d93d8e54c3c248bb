// Running kernels (kernel.h): the prologue that resolves and guards a lane's fields, the
// register code over all lanes, and the commit (continuous) or replay of the pending
// assignments (discrete) in traversal order. A lane that fails anywhere is run by the tree walk
// instead, at its place in the order, so the run is the one the interpreter alone makes.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/eval/vm.h"

namespace acumen {

void Machine::ensureKernelSlots() {
  if (kernels_.empty()) {
    kernels_.resize(m_->classes.size() * 3);
    contDynNames_.assign(m_->names.size(), false);
    changedNames_.assign(m_->names.size(), false);
    auto changed = [&](int32_t name) {
      if (name >= 0) changedNames_[static_cast<size_t>(name)] = true;
    };
    for (const ClassInfo& c : m_->classes) {
      forEachStmt(c.body, [&](const CStmt& st) {
        if (st.op == StmtOp::AssignSelf || st.op == StmtOp::CreateAssign)
          if (st.slot >= 0) changed(m_->nameId(c.fields[static_cast<size_t>(st.slot)]));
        if (st.op == StmtOp::AssignDyn || st.op == StmtOp::CreateAssign) changed(st.name);
      });
      for (const Integration& in : c.integrations)
        changed(m_->nameId(c.fields[static_cast<size_t>(in.target)]));
      for (size_t f = 0; f < c.fields.size(); ++f)
        if (c.hasDerivative[f]) changed(m_->nameId(c.fields[f]));
    }
    // Names some continuous assignment writes as a field of another object (`o.x = e`). A
    // field with any other name is written, in a continuous traversal, by its own object only,
    // so a kernel needs no conflict stamps for it.
    for (const ClassInfo& c : m_->classes)
      forEachStmt(c.body, [&](const CStmt& st) {
        if (st.op == StmtOp::AssignDyn && st.assign != AssignKind::Discrete && st.name >= 0)
          contDynNames_[static_cast<size_t>(st.name)] = true;
      });
  }
}

Machine::KernelSlot* Machine::kernelCompile(int32_t cls, Phase ph, uint32_t sample) {
  ensureKernelSlots();
  bool skip = ph == Phase::Continuous && config.skipIntegration;
  KernelSlot& ks = kernels_[kernelIndex(cls, ph)];
  if (ks.state == KernelSlot::Ready && ks.recompile) {  // a fresh slot, the counts kept
    KernelSlot fresh;
    fresh.lanesRun = ks.lanesRun;
    fresh.lanesFailed = ks.lanesFailed;
    fresh.batchLanes = ks.batchLanes;
    fresh.threadedLanes = ks.threadedLanes;
    fresh.nativeLanes = ks.nativeLanes;
    std::copy(std::begin(ks.fell), std::end(ks.fell), std::begin(fresh.fell));
    fresh.recompiles = static_cast<uint8_t>(ks.recompiles + 1);
    ks = std::move(fresh);
  }
  if (ks.state == KernelSlot::Ready) return &ks;
  if (ks.state == KernelSlot::Off) return nullptr;
  std::optional<Kernel> k = compileKernel(*m_, cls, ph, skip, store, sample, contDynNames_,
                                          changedNames_, &ks.offAt, &ks.offWhy, maxVectorLength);
  ++kernelsVersion_;  // (a recorded traversal did not know this kernel's state)
  if (!k) {
    ks.state = KernelSlot::Off;
    return nullptr;
  }
  ks.k = std::move(*k);
  // The per-lane tables, sized once for the largest kernel (not on every run).
  const size_t nl = ks.k.locs.size(), nb = ks.k.bases.size();
  if (kAbs_.size() < kKernelLanes * nl) {
    kAbs_.resize(kKernelLanes * nl);
    kObj_.resize(kKernelLanes * nl);
  }
  if (kBaseObj_.size() < kKernelLanes * nb) kBaseObj_.resize(kKernelLanes * nb);
  if (kernelDump) std::fputs(disassembleKernel(*m_, ks.k).c_str(), stderr);
  ks.state = KernelSlot::Ready;
  ks.lanes = 0;
  ks.lanesAtCompile = ks.lanesRun;
  ks.kindFailsAtCompile = ks.fell[static_cast<size_t>(Fallback::FieldKind)];
  return &ks;
}

bool Machine::kernelPrologue(const Kernel& k, double* R, uint32_t stride, uint32_t lane,
                             uint32_t obj) {
  const uint32_t sbase = store.objects[obj].base;
  const size_t nb = k.bases.size(), nl = k.locs.size();
  uint32_t* bobj = kBaseObj_.data() + lane * nb;
  for (size_t b = 0; b < nb; ++b) {
    prologueWhy_ = Fallback::Reference;
    const Value& ref = store.slots[sbase + static_cast<uint32_t>(k.bases[b].slot)];
    if (!ref.isObject()) return false;
    uint32_t o = ref.objectIndex();
    if (o >= store.objects.size() || o == obj) return false;
    const ObjectRec& r = store.objects[o];
    if (!r.alive || (k.bases[b].access && r.parent != obj)) return false;
    for (size_t j = 0; j < b; ++j)
      if (bobj[j] == o) return false;  // two names for one object: writes could alias
    bobj[b] = o;
  }
  uint32_t* abs = kAbs_.data() + lane * nl;
  uint32_t* objs = kObj_.data() + lane * nl;
  for (size_t li = 0; li < nl; ++li) {
    const KLoc& l = k.locs[li];
    uint32_t o = obj, a;
    if (l.slot >= 0) {
      a = sbase + static_cast<uint32_t>(l.slot);
    } else {
      o = bobj[l.base];
      const ObjectRec& r = store.objects[o];
      // Writing the simulator's fields in a continuous step would change the time step the
      // integration reads; the tree walk does that in its order.
      prologueWhy_ = Fallback::Reference;
      if (l.written && o == Store::kSimulator) return false;
      int32_t s = m_->classes[static_cast<size_t>(r.cls)].slotByName[static_cast<size_t>(l.name)];
      if (s < 0) return false;
      a = r.base + static_cast<uint32_t>(s);
    }
    abs[li] = a;
    objs[li] = o;
    prologueWhy_ = Fallback::FieldKind;
    if (l.loaded && !loadLoc(k, l, R, stride, lane, store.slots[a])) return false;
  }
  return true;
}

// One object (not a batch): the resolution of its fields is kept between runs, as pointers
// into the store (valid while the tree, the object references and the slot array are
// unchanged).
bool Machine::kernelPrologue1(KernelSlot& ks, double* R, uint32_t obj, bool native) {
  const Kernel& k = ks.k;
  const size_t nb = k.bases.size();
  const uint32_t sbase = store.objects[obj].base;
  bool fresh = ks.cacheObj == obj && ks.cacheVersion == store.structureVersion &&
               ks.cacheSlots == store.slots.data();
  for (size_t b = 0; fresh && b < nb; ++b) {
    const Value& ref = store.slots[sbase + static_cast<uint32_t>(k.bases[b].slot)];
    fresh = ref.isObject() && ref.objectIndex() == ks.cacheBases[b];
  }
  if (!fresh) {
    ks.cacheObj = kNoObject;
    if (!kernelPrologue(k, R, 1, 0, obj)) return false;
    ks.cacheObj = obj;
    ks.cacheVersion = store.structureVersion;
    ks.cacheBases.assign(kBaseObj_.begin(), kBaseObj_.begin() + static_cast<ptrdiff_t>(nb));
    bindSingle(ks, R);
    return true;
  }
  if (!native) {  // (the native code loads the numbers itself)
    uint32_t bad = 0;
    for (const auto& [src, dst] : ks.numLoads1) {
      bad |= static_cast<uint32_t>(src->kind()) ^ static_cast<uint32_t>(ValueKind::Double);
      *dst = src->rawDouble();
    }
    prologueWhy_ = Fallback::FieldKind;
    if (bad) return false;
  }
  prologueWhy_ = Fallback::FieldKind;
  for (const KernelSlot::Load1& l : ks.loads1)
    if (!(native && l.shape == KShape::Vec && k.locs[l.loc].intElems == 0) &&
        !loadLoc(k, k.locs[l.loc], R, 1, 0, *l.src))
      return false;
  return true;
}

// After a full prologue of one object (kAbs_/kObj_ lane 0 resolved): the pointers for the
// next runs.
void Machine::bindSingle(KernelSlot& ks, double* R) {
  const Kernel& k = ks.k;
  const size_t nl = k.locs.size();
  ks.cacheAbs.assign(kAbs_.begin(), kAbs_.begin() + static_cast<ptrdiff_t>(nl));
  ks.cacheObjs.assign(kObj_.begin(), kObj_.begin() + static_cast<ptrdiff_t>(nl));
  ks.cacheSlots = store.slots.data();
  Value* slots = store.slots.data();
  ks.loads1.clear();
  ks.numLoads1.clear();
  ks.vecLoads1.clear();
  ks.nativeStores1.clear();
  ks.bases1.clear();
  const uint32_t sbase = store.objects[ks.cacheObj].base;
  for (size_t b = 0; b < k.bases.size(); ++b)
    ks.bases1.push_back({slots + sbase + static_cast<uint32_t>(k.bases[b].slot), ks.cacheBases[b]});
  ks.plan = JitPlan{};
  ks.plan.bases = k.bases.size();
  if (k.hReg >= 0) {  // the time step, read like a field (kernelSetup checks it as well)
    ks.numLoads1.push_back(
        {slots + store.objects[Store::kSimulator].base + kSimTimeStep, R + k.hReg});
    ks.plan.loads.push_back(static_cast<uint32_t>(k.hReg));
  }
  for (uint32_t li : k.loadList) {
    if (k.locs[li].shape == KShape::Num) {
      ks.numLoads1.push_back({slots + kAbs_[li], R + k.locs[li].init});
      ks.plan.loads.push_back(k.locs[li].init);
      continue;
    }
    if (k.locs[li].shape == KShape::Vec && k.locs[li].intElems == 0) {  // (else the C++ side)
      ks.vecLoads1.push_back({slots + kAbs_[li], R + k.locs[li].init});
      ks.plan.vecLoads.push_back({k.locs[li].init, k.locs[li].width});
    }
    ks.loads1.push_back({slots + kAbs_[li], R + k.locs[li].init, li, k.locs[li].shape});
  }
  ks.stores1.clear();
  ks.stampChecks1.clear();
  ks.overwrites1.clear();
  ks.fresh1.clear();
  ks.treeStores1.clear();
  for (uint32_t li : k.storeList) {
    const KLoc& l = k.locs[li];
    if (l.tree) {  // built after the code (native or not), by commitTrees1
      ks.treeStores1.push_back({slots + kAbs_[li], li});
      continue;
    }
    KernelSlot::Store1 st{slots + kAbs_[li],
                          R + l.final[0],
                          l.dirty == kAlways ? nullptr : R + l.dirty,
                          kAbs_[li],
                          li,
                          l.loaded && l.shape == KShape::Num,
                          l.written && l.stamp,
                          l.shape != KShape::Num};
    ks.nativeStores1.push_back({st.dst, st.abs});
    JitPlan::Store ns;
    ns.regs = l.final;
    ns.vec = st.vec;
    ns.isDouble = st.overwrite;
    ns.dirty = l.dirty;
    ns.checkStamp = l.stamp;
    ns.setStamp = st.stamp;
    ks.plan.stores.push_back(std::move(ns));
    if (!st.dirty && !l.stamp && !st.vec) {
      (st.overwrite ? ks.overwrites1 : ks.fresh1).push_back({st.dst, st.src});
      continue;
    }
    if (l.stamp) ks.stampChecks1.push_back(static_cast<uint32_t>(ks.stores1.size()));
    ks.stores1.push_back(st);
  }
  ks.nativePends1.clear();
  ks.plan.unchanged = kUnchanged;
  for (const KPend& p : k.pends) {
    const uint32_t a = kAbs_[p.loc];
    ks.nativePends1.push_back({slots + a, a});
    ks.plan.pends.push_back(nativePendPlan(p));
  }
}

namespace {
// A vector location's final value into its field: in place when no other value shares the
// field's vector (no allocation in the steady state), else as a new vector.
void storeVector(Value& dst, const KLoc& l, const double* R, size_t stride, uint32_t lane) {
  auto at = [&](uint32_t e) { return R[static_cast<size_t>(l.final[e]) * stride + lane]; };
  ValueVec* es = dst.uniqueElems();
  if (es && es->size() == l.width) {
    for (uint32_t e = 0; e < l.width; ++e) (*es)[e].setReal(at(e));
    return;
  }
  ValueVec out(l.width);
  for (uint32_t e = 0; e < l.width; ++e) out[e] = Value::real(at(e));
  dst = Value::vector(std::move(out));
}
}  // namespace

namespace {
// The value of template t on one lane, built as the tree walk builds it (the same kinds, the
// same bits); pos moves past the item.
Value buildItem(const Kernel& k, const KTemplate& t, size_t& pos, const double* R, size_t stride,
                uint32_t lane) {
  const KTItem& it = t.items[pos++];
  const double x = it.kind == KTItem::Const || it.kind == KTItem::Vec
                       ? 0.0
                       : R[static_cast<size_t>(it.a) * stride + lane];
  switch (it.kind) {
    case KTItem::Num:
      return Value::real(x);
    case KTItem::Int:
      return Value::integer(static_cast<int32_t>(x));
    case KTItem::Bool:
      return Value::boolean(x != 0.0);
    case KTItem::Str:
      return k.stringValues[static_cast<size_t>(x)];
    case KTItem::Const:
      return k.values[it.a];
    case KTItem::Vec: {
      ValueVec es(it.a);
      for (uint32_t j = 0; j < it.a; ++j) es[j] = buildItem(k, t, pos, R, stride, lane);
      return Value::vector(std::move(es));
    }
  }
  return Value();
}

// The same value written over `dst` in place where dst is a vector no other value shares with
// the item's length (the steady state of a `_3D` that is not traced): no allocation, the same
// kinds and bits as a new value; anything else gets a new value.
void updateItem(const Kernel& k, const KTemplate& t, size_t& pos, const double* R, size_t stride,
                uint32_t lane, Value& dst) {
  const KTItem& it = t.items[pos];
  if (it.kind == KTItem::Vec) {
    ValueVec* es = dst.uniqueElems();
    if (es && es->size() == it.a) {
      ++pos;
      for (uint32_t j = 0; j < it.a; ++j) updateItem(k, t, pos, R, stride, lane, (*es)[j]);
      return;
    }
  } else if (it.kind == KTItem::Num && dst.isDouble()) {
    ++pos;
    dst.overwriteDouble(R[static_cast<size_t>(it.a) * stride + lane]);
    return;
  }
  dst = buildItem(k, t, pos, R, stride, lane);
}

// A built location's value into its field, on a lane where it is written (the one write
// whose mask is set).
void commitTree(const Kernel& k, const KLoc& l, Value& dst, const double* R, size_t stride,
                uint32_t lane) {
  for (const auto& [t, mask] : l.trees) {
    if (mask != kAlways && R[static_cast<size_t>(mask) * stride + lane] == 0.0) continue;
    size_t pos = 0;
    updateItem(k, k.templates[t], pos, R, stride, lane, dst);
    return;
  }
}
}  // namespace

namespace {
// A built value of a field other objects write (`s.p = [0, 0, p]`) on a single object (`ks`, a
// KernelSlot): false when another object wrote it in this traversal and this lane writes it too
// (`taken`: known after the code; before native code runs it is not, and any such write makes
// the lane fall back, which is as exact).
template <class Slot>
bool treeStampsClear(const Slot& ks, const uint32_t* eStamp, uint32_t eEpoch, bool taken) {
  const double* R = ks.regs.data();
  for (const auto& [dst, li] : ks.treeStores1) {
    const KLoc& l = ks.k.locs[li];
    if (!l.stamp || eStamp[ks.cacheAbs[li]] != eEpoch) continue;
    if (!taken || l.dirty == kAlways || R[l.dirty] != 0.0) return false;
  }
  return true;
}
}  // namespace

void Machine::commitTrees1(KernelSlot& ks) {
  const double* R = ks.regs.data();
  for (const auto& [dst, li] : ks.treeStores1) {
    const KLoc& l = ks.k.locs[li];
    if (l.dirty != kAlways && R[l.dirty] == 0.0) continue;
    commitTree(ks.k, l, *dst, R, 1, 0);
    if (l.stamp) eStamp_[ks.cacheAbs[li]] = eEpoch_;
  }
}

bool Machine::kernelCommit1(KernelSlot& ks) {
  for (uint32_t i : ks.stampChecks1) {
    const KernelSlot::Store1& st = ks.stores1[i];
    if ((!st.dirty || *st.dirty != 0.0) && eStamp_[st.abs] == eEpoch_) return false;
  }
  if (!ks.treeStores1.empty() && !treeStampsClear(ks, eStamp_.data(), eEpoch_, true)) return false;
  const double* R = ks.regs.data();
  for (const auto& [dst, src] : ks.overwrites1) dst->overwriteDouble(*src);
  for (const auto& [dst, src] : ks.fresh1) dst->setReal(*src);
  for (const KernelSlot::Store1& st : ks.stores1) {
    if (st.dirty && *st.dirty == 0.0) continue;
    if (st.overwrite) {
      st.dst->overwriteDouble(*st.src);
    } else if (!st.vec) {
      st.dst->setReal(*st.src);
    } else {
      storeVector(*st.dst, ks.k.locs[st.loc], R, 1, 0);
    }
    if (st.stamp) eStamp_[st.abs] = eEpoch_;
  }
  commitTrees1(ks);
  return true;
}

bool Machine::loadLoc(const Kernel& k, const KLoc& l, double* R, uint32_t stride, uint32_t lane,
                      const Value& v) {
  double* dst = R + static_cast<size_t>(l.init) * stride + lane;
  switch (l.shape) {
    case KShape::Num:
      if (!v.isDouble()) return false;
      *dst = v.asDouble();
      return true;
    case KShape::Int:
      if (!v.isInt()) return false;
      *dst = static_cast<double>(v.asInt());
      return true;
    case KShape::Vec: {
      if (!v.isVector()) return false;
      const ValueVec& es = v.elems();
      if (es.size() != l.width) return false;
      if (l.intElems) {
        for (uint32_t e = 0; e < l.width; ++e) {
          const bool isInt = (l.intElems >> e) & 1;
          if (isInt ? !es[e].isInt() : !es[e].isDouble()) return false;
          dst[static_cast<size_t>(e) * stride] =
              isInt ? static_cast<double>(es[e].asInt()) : es[e].asDouble();
        }
        return true;
      }
      for (uint32_t e = 0; e < l.width; ++e) {
        if (!es[e].isDouble()) return false;
        dst[static_cast<size_t>(e) * stride] = es[e].asDouble();
      }
      return true;
    }
    case KShape::Str: {
      if (!v.isString()) return false;
      const std::string& s = v.str();
      size_t id = 0;
      while (id < k.strings.size() && k.strings[id] != s) ++id;
      if (id == k.strings.size()) return false;
      *dst = static_cast<double>(id);
      return true;
    }
  }
  return false;
}

// The fast path of a batch whose locations are all self numbers: loaded column by column
// (one location across all lanes), with one flag for the whole batch. False when any lane
// needs the exact path (a guard failed, or a location is a vector or a string). Siblings
// created one after the other lie at a constant stride in the slot array (the common case):
// then a column is a strided walk, without a pointer per lane.
__attribute__((target_clones("avx2", "default"))) bool Machine::kernelPrologueSelf(
    const Kernel& k, double* R, const uint32_t* bases, uint32_t n, uint32_t stride) {
  const uint32_t d = stride;
  const bool strided = d != 0;
  kStride_ = d;
  kFirst_ = store.slots.data() + bases[0];
  Value* __restrict* lane = kLanePtr_;
  if (!strided)
    for (uint32_t i = 0; i < n; ++i) lane[i] = store.slots.data() + bases[i];
  uint8_t bad = 0;
  for (const KLoc& l : k.locs) {
    if (!l.loaded) continue;
    if (l.shape != KShape::Num) return false;
    double* __restrict dst = R + static_cast<size_t>(l.init) * kKernelLanes;
    const size_t slot = static_cast<size_t>(l.slot);
    if (strided) {
      const Value* p = kFirst_ + slot;
#pragma GCC unroll 4
      for (uint32_t i = 0; i < n; ++i, p += d) {
        bad |= static_cast<uint8_t>(p->kind()) ^ static_cast<uint8_t>(ValueKind::Double);
        dst[i] = p->rawDouble();
      }
      continue;
    }
    for (uint32_t i = 0; i < n; ++i) {
      const Value& v = lane[i][slot];
      bad |= static_cast<uint8_t>(v.kind()) ^ static_cast<uint8_t>(ValueKind::Double);
      dst[i] = v.rawDouble();
    }
  }
  return bad == 0;
}

namespace {
// One location's column of a batch commit: lane i's field at `field(i)`.
template <class Field>
void commitColumn(const KLoc& l, const double* src, const double* dirty, uint32_t n, Field field) {
  if (!dirty && l.loaded) {  // the prologue saw a Double here, on every lane
#pragma GCC unroll 4
    for (uint32_t i = 0; i < n; ++i) field(i).overwriteDouble(src[i]);
  } else if (!dirty) {
    for (uint32_t i = 0; i < n; ++i) field(i).setReal(src[i]);
  } else {
    for (uint32_t i = 0; i < n; ++i)
      if (dirty[i] != 0.0) field(i).setReal(src[i]);
  }
}
}  // namespace

// Commits every lane at once when none of them fell back (the common case): the lanes are
// independent, so the order of their commits does not matter.
bool Machine::kernelCommitSelf(const Kernel& k, const double* R, uint32_t n) {
  for (const KLoc& l : k.locs)  // stamped fields: the per-lane commit
    if ((l.written || l.integrated) && l.stamp) return false;
  for (const KLoc& l : k.locs) {
    if (!(l.written || l.integrated)) continue;
    if (l.tree || l.shape != KShape::Num) {  // vectors and built values, lane by lane
      const size_t slot = static_cast<size_t>(l.slot);
      for (uint32_t i = 0; i < n; ++i) {
        if (l.dirty != kAlways && R[static_cast<size_t>(l.dirty) * kKernelLanes + i] == 0.0)
          continue;
        Value& v = kStride_ ? kFirst_[slot + i * kStride_] : kLanePtr_[i][slot];
        if (l.tree)
          commitTree(k, l, v, R, kKernelLanes, i);
        else
          storeVector(v, l, R, kKernelLanes, i);
      }
      continue;
    }
    const double* src = R + static_cast<size_t>(l.final[0]) * kKernelLanes;
    const double* dirty =
        l.dirty == kAlways ? nullptr : R + static_cast<size_t>(l.dirty) * kKernelLanes;
    const size_t slot = static_cast<size_t>(l.slot);
    if (kStride_) {  // (set with kFirst_ and kLanePtr_ by kernelPrologueSelf for this batch)
      Value* first = kFirst_ + slot;
      const size_t d = kStride_;
      commitColumn(l, src, dirty, n, [&](uint32_t i) -> Value& { return first[i * d]; });
    } else {
      Value* __restrict* lane = kLanePtr_;
      commitColumn(l, src, dirty, n, [&](uint32_t i) -> Value& { return lane[i][slot]; });
    }
  }
  return true;
}

// Exact: a failure flag per lane (kFailed_); otherwise one flag for all lanes, returned.
// Arithmetic runs over the lanes rounded up to a multiple of 4 (the registers have room and
// the extra lanes are never read), which lets the compiler vectorise it.
template <bool Exact>
__attribute__((always_inline)) inline bool Machine::kernelCode(const Kernel& k, double* R,
                                                               uint32_t lanes) {
  const uint32_t N = lanes;
  const uint32_t N4 = (lanes + 3) & ~3u;
  const size_t S = kKernelLanes;
#define ACUMEN_LANES(stmt)            \
  for (uint32_t i = 0; i < N4; ++i) { \
    stmt;                             \
  }                                   \
  break
#define ACUMEN_FAIL(cond)                                     \
  if constexpr (Exact) {                                      \
    for (uint32_t i = 0; i < N; ++i) F[i] |= (cond);          \
  } else {                                                    \
    uint32_t any = 0; /* an integer OR, which vectorises */   \
    for (uint32_t i = 0; i < N; ++i) any |= (cond) ? 1u : 0u; \
    bad |= any != 0;                                          \
  }                                                           \
  break
  uint8_t* __restrict F = kFailed_;
  bool bad = false;
  // Registers are written once (SSA), so a destination never overlaps its operands.
  const KInstr* code = k.code.data();
  const size_t count = k.code.size();
  for (size_t pc = 0; pc < count; ++pc) {
    const KInstr& in = code[pc];
    double* __restrict D = R + in.d * S;
    const double* __restrict A = R + in.a * S;
    const double* __restrict B = R + in.b * S;
    const double* __restrict C = in.c == kAlways ? nullptr : R + in.c * S;
    switch (in.op) {
      // + and * are commutative for the compiler, which may swap their operands; the two
      // orders differ only in which NaN comes out when both are NaN, so such a lane is left
      // to the tree walk (FIX-14 compares bits: a NaN's sign is a change).
      case KOp::Add:
        for (uint32_t i = 0; i < N4; ++i) D[i] = A[i] + B[i];
        ACUMEN_FAIL(A[i] != A[i] && B[i] != B[i]);
      case KOp::Sub:
        ACUMEN_LANES(D[i] = A[i] - B[i]);
      case KOp::Mul:
        for (uint32_t i = 0; i < N4; ++i) D[i] = A[i] * B[i];
        ACUMEN_FAIL(A[i] != A[i] && B[i] != B[i]);
      case KOp::Div:
        ACUMEN_LANES(D[i] = A[i] / B[i]);
      case KOp::Pow:  // x*x is the correctly rounded square, as in builtins.cpp
        ACUMEN_LANES(D[i] = B[i] == 2.0 ? A[i] * A[i] : std::pow(A[i], B[i]));
      case KOp::Neg:
        ACUMEN_LANES(D[i] = -A[i]);
      case KOp::Abs:
        ACUMEN_LANES(D[i] = std::fabs(A[i]));
      case KOp::Math1:
        ACUMEN_LANES(D[i] = mathDouble(static_cast<Builtin>(in.fn), A[i]));
      case KOp::Atan2:
        ACUMEN_LANES(D[i] = std::atan2(A[i], B[i]));
      case KOp::Lt:
        ACUMEN_LANES(D[i] = A[i] < B[i] ? 1.0 : 0.0);
      case KOp::Gt:
        ACUMEN_LANES(D[i] = A[i] > B[i] ? 1.0 : 0.0);
      case KOp::Le:
        ACUMEN_LANES(D[i] = A[i] <= B[i] ? 1.0 : 0.0);
      case KOp::Ge:
        ACUMEN_LANES(D[i] = A[i] >= B[i] ? 1.0 : 0.0);
      case KOp::Eq:
        ACUMEN_LANES(D[i] = A[i] == B[i] ? 1.0 : 0.0);
      case KOp::Ne:
        ACUMEN_LANES(D[i] = A[i] == B[i] ? 0.0 : 1.0);
      // Booleans are exactly 0.0 or 1.0, so these are exact (and branch-free).
      case KOp::And:
        ACUMEN_LANES(D[i] = A[i] * B[i]);
      case KOp::Or:
        ACUMEN_LANES(D[i] = std::max(A[i], B[i]));
      case KOp::Not:
        ACUMEN_LANES(D[i] = 1.0 - A[i]);
      case KOp::Select:
        ACUMEN_LANES(D[i] = C[i] != 0.0 ? A[i] : B[i]);
      case KOp::FailNe:
        ACUMEN_FAIL((!C || C[i] != 0.0) && !(A[i] == B[i]));
      case KOp::FailIf:
        ACUMEN_FAIL(A[i] != 0.0);
      case KOp::Pend:
        for (uint32_t i = 0; i < N; ++i)
          if (!C || C[i] != 0.0) kPend_.push_back({i, in.a});
        break;
      case KOp::Integrate: {  // p = e*h; x + p: the two rounded operations of 8.5
        const double h = C[0];
        if constexpr (Exact) {
          for (uint32_t i = 0; i < N4; ++i) D[i] = A[i] + B[i] * h;
          ACUMEN_FAIL(!(D[i] - D[i] == 0.0));  // NaN or infinite: x - x is +0 for finite x only
        } else {
          // The same test as one integer OR over the lanes, which vectorises.
          uint64_t acc = 0;
          for (uint32_t i = 0; i < N; ++i) {
            double y = A[i] + B[i] * h;
            D[i] = y;
            acc |= std::bit_cast<uint64_t>(y - y);
          }
          bad |= acc != 0;
          break;
        }
      }
      case KOp::Block: {  // masks are +0.0 or 1.0: any lane taken iff any bit is set
        uint64_t taken = 0;
        for (uint32_t i = 0; i < N; ++i) taken |= std::bit_cast<uint64_t>(A[i]);
        if (!taken) pc = in.b;
        break;
      }
      case KOp::EndBlock:
        break;
    }
  }
#undef ACUMEN_LANES
#undef ACUMEN_FAIL
  return bad;
}

// The batch loops compiled twice, for AVX2 and for the baseline, chosen when the program
// starts (element-wise IEEE operations either way, so the same bits).
__attribute__((target_clones("avx2", "default"))) bool Machine::batchCodeFast(const Kernel& k,
                                                                              double* R,
                                                                              uint32_t n) {
  return kernelCode<false>(k, R, n);
}
__attribute__((target_clones("avx2", "default"))) void Machine::batchCodeExact(const Kernel& k,
                                                                               double* R,
                                                                               uint32_t n) {
  kernelCode<true>(k, R, n);
}

bool Machine::kernelCommit(const Kernel& k, const double* R, uint32_t stride, uint32_t lane) {
  const size_t nl = k.locs.size();
  const uint32_t* abs = kAbs_.data() + lane * nl;
  auto dirty = [&](const KLoc& l) {
    return l.dirty == kAlways || R[static_cast<size_t>(l.dirty) * stride + lane] != 0.0;
  };
  // A field another object wrote earlier in this traversal: the tree walk's conflict check
  // (or its integration's bookkeeping) decides; nothing is written before this test.
  for (uint32_t li : k.storeList) {
    const KLoc& l = k.locs[li];
    if (l.stamp && dirty(l) && eStamp_[abs[li]] == eEpoch_) return false;
  }
  for (uint32_t li : k.storeList) {
    const KLoc& l = k.locs[li];
    if (!dirty(l)) continue;
    Value& v = store.slots[abs[li]];
    if (l.tree) {
      commitTree(k, l, v, R, stride, lane);
    } else if (l.shape == KShape::Num) {
      if (l.loaded)  // the prologue saw a Double here
        v.overwriteDouble(R[static_cast<size_t>(l.final[0]) * stride + lane]);
      else
        v.setReal(R[static_cast<size_t>(l.final[0]) * stride + lane]);
    } else {
      storeVector(v, l, R, stride, lane);
    }
    if (l.written && l.stamp) eStamp_[abs[li]] = eEpoch_;
  }
  return true;
}

void Machine::kernelReplay(const Kernel& k, const double* R, uint32_t stride, uint32_t lane,
                           size_t& next, const uint32_t* abs, const uint32_t* objs) {
  for (; next < kPend_.size() && kPend_[next].first == lane; ++next) {
    const KPend& p = k.pends[kPend_[next].second];
    auto at = [&](size_t e) { return R[static_cast<size_t>(p.regs[e]) * stride + lane]; };
    Value v;
    if (p.constant >= 0) {
      v = m_->constants[static_cast<size_t>(p.constant)];
    } else if (p.kind == ValueKind::Bool) {
      v = Value::boolean(at(0) != 0.0);
    } else if (p.kind == ValueKind::Double) {
      v = p.isInt[0] ? Value::integer(p.ints[0]) : Value::real(at(0));
    } else {
      ValueVec es(p.regs.size());
      for (size_t e = 0; e < es.size(); ++e)
        es[e] = p.isInt[e] ? Value::integer(p.ints[e]) : Value::real(at(e));
      v = Value::vector(std::move(es));
    }
    uint32_t o = objs[p.loc];
    int32_t slot = static_cast<int32_t>(abs[p.loc] - store.objects[o].base);
    discreteWrite(o, slot, std::move(v), p.range);
  }
}

// The single-object interpreter: the same operations as kernelCode on one lane, dispatched
// by computed goto over instructions whose register addresses were resolved once. A model
// with one big object (a quadcopter, a robot arm) spends its time here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // computed goto (GCC and Clang)
bool Machine::kernelCode1(KernelSlot& ks) {
  using Bound = KernelSlot::Bound;
  static const void* const labels[] = {
      &&Add,    &&Sub,    &&Mul,    &&Div,  &&Pow,       &&Neg,   &&Abs,      &&Math1, &&Atan2,
      &&Lt,     &&Gt,     &&Le,     &&Ge,   &&Eq,        &&Ne,    &&And,      &&Or,    &&Not,
      &&Select, &&FailNe, &&FailIf, &&Pend, &&Integrate, &&Block, &&EndBlock, &&End};
  static_assert(sizeof(labels) / sizeof(labels[0]) == static_cast<size_t>(KOp::EndBlock) + 2);
  if (ks.bound.empty()) {
    double* R = ks.regs.data();
    const Kernel& k = ks.k;
    for (const KInstr& in : k.code) {
      Bound b{labels[static_cast<size_t>(in.op)],   R + in.d, R + in.a, R + in.b,
              in.c == kAlways ? nullptr : R + in.c, 0};
      if (in.op == KOp::Math1)
        b.aux = reinterpret_cast<uintptr_t>(mathFunction(static_cast<Builtin>(in.fn)));
      if (in.op == KOp::Pend) b.aux = in.a;
      if (in.op == KOp::Block) b.aux = in.b;
      ks.bound.push_back(b);
    }
    ks.bound.push_back({&&End, nullptr, nullptr, nullptr, nullptr, 0});
  }
  const Bound* const base = ks.bound.data();
  const Bound* ip = base;
  bool bad = false;
#define ACUMEN_NEXT goto*(++ip)->label
  goto * ip->label;
Add : {  // both operands NaN: the tree walk decides which one comes out (see kernelCode)
  double r = *ip->a + *ip->b;
  *ip->d = r;
  if (r != r) bad |= *ip->a != *ip->a && *ip->b != *ip->b;
  ACUMEN_NEXT;
}
Sub:
  *ip->d = *ip->a - *ip->b;
  ACUMEN_NEXT;
Mul : {
  double r = *ip->a * *ip->b;
  *ip->d = r;
  if (r != r) bad |= *ip->a != *ip->a && *ip->b != *ip->b;
  ACUMEN_NEXT;
}
Div:
  *ip->d = *ip->a / *ip->b;
  ACUMEN_NEXT;
Pow:  // x*x is the correctly rounded square, as in builtins.cpp
  *ip->d = *ip->b == 2.0 ? *ip->a * *ip->a : std::pow(*ip->a, *ip->b);
  ACUMEN_NEXT;
Neg:
  *ip->d = -*ip->a;
  ACUMEN_NEXT;
Abs:
  *ip->d = std::fabs(*ip->a);
  ACUMEN_NEXT;
Math1:
  *ip->d = reinterpret_cast<MathFn>(ip->aux)(*ip->a);  // mathDouble's function
  ACUMEN_NEXT;
Atan2:
  *ip->d = std::atan2(*ip->a, *ip->b);
  ACUMEN_NEXT;
Lt:
  *ip->d = *ip->a < *ip->b ? 1.0 : 0.0;
  ACUMEN_NEXT;
Gt:
  *ip->d = *ip->a > *ip->b ? 1.0 : 0.0;
  ACUMEN_NEXT;
Le:
  *ip->d = *ip->a <= *ip->b ? 1.0 : 0.0;
  ACUMEN_NEXT;
Ge:
  *ip->d = *ip->a >= *ip->b ? 1.0 : 0.0;
  ACUMEN_NEXT;
Eq:
  *ip->d = *ip->a == *ip->b ? 1.0 : 0.0;
  ACUMEN_NEXT;
Ne:
  *ip->d = *ip->a == *ip->b ? 0.0 : 1.0;
  ACUMEN_NEXT;
And:
  *ip->d = *ip->a * *ip->b;
  ACUMEN_NEXT;
Or:
  *ip->d = std::max(*ip->a, *ip->b);
  ACUMEN_NEXT;
Not:
  *ip->d = 1.0 - *ip->a;
  ACUMEN_NEXT;
Select:
  *ip->d = *ip->c != 0.0 ? *ip->a : *ip->b;
  ACUMEN_NEXT;
FailNe:
  bad |= (!ip->c || *ip->c != 0.0) && !(*ip->a == *ip->b);
  ACUMEN_NEXT;
FailIf:
  bad |= *ip->a != 0.0;
  ACUMEN_NEXT;
Pend:
  if (!ip->c || *ip->c != 0.0) kPend_.push_back({0, static_cast<uint32_t>(ip->aux)});
  ACUMEN_NEXT;
Integrate : {  // p = e*h; x + p: the two rounded operations of 8.5
  double y = *ip->a + *ip->b * *ip->c;
  *ip->d = y;
  bad |= !(y - y == 0.0);
  ACUMEN_NEXT;
}
Block:
  if (*ip->a == 0.0) ip = base + ip->aux;  // to the EndBlock
  ACUMEN_NEXT;
EndBlock:
  ACUMEN_NEXT;
End:
#undef ACUMEN_NEXT
  return bad;
}
#pragma GCC diagnostic pop

// Pending assignments are recorded instruction by instruction; replay wants them lane by lane,
// each lane's in program order (a stable sort; usually they are in order already).
void Machine::sortPending(uint32_t n) {
  auto byLane = [](const auto& a, const auto& b) { return a.first < b.first; };
  if (n > 1 && kPend_.size() > 1 && !std::is_sorted(kPend_.begin(), kPend_.end(), byLane))
    std::stable_sort(kPend_.begin(), kPend_.end(), byLane);
}

// Lays the register file out for `stride` lanes (the constants in every lane); false when
// simulator.timeStep, which the integration reads, is not a double.
bool Machine::kernelSetup(KernelSlot& ks, uint32_t stride, uint32_t lanes) {
  const Kernel& k = ks.k;
  if (ks.lanes != stride) {
    // At least one row: a register-free kernel still forms its operand pointers from the
    // register file's base, which must not be null (UBSan, found by tests/fuzz).
    ks.regs.assign(static_cast<size_t>(std::max<uint32_t>(k.regCount, 1)) * stride, 0.0);
    for (size_t c = 0; c < k.constRegs.size(); ++c)
      for (uint32_t i = 0; i < stride; ++i)
        ks.regs[static_cast<size_t>(k.constRegIndex[c]) * stride + i] = k.constRegs[c];
    ks.lanes = stride;
    ks.bound.clear();
    ks.cacheObj = kNoObject;
  }
  ks.lanesRun += lanes;
  if (k.hReg < 0) return true;
  const Value& hv = store.slots[store.objects[Store::kSimulator].base + kSimTimeStep];
  if (!hv.isDouble()) return false;
  ks.regs[static_cast<size_t>(k.hReg) * stride] = hv.rawDouble();  // Integrate reads lane 0
  return true;
}

uint32_t Machine::runNative(KernelSlot& ks) {
  if (stamp_.size() < store.slots.size()) ensureScratch();  // objects created in this step
  const NativeArgs args{ks.regs.data(),
                        ks.bases1.data(),
                        ks.numLoads1.data(),
                        ks.vecLoads1.data(),
                        ks.nativeStores1.data(),
                        eStamp_.data(),
                        eEpoch_,
                        this,
                        ks.nativePends1.data(),
                        stamp_.data(),
                        epoch_,
                        pendIndex_.data()};
  kPend_.clear();
  return ks.native->fn()(&args);
}

void Machine::runKernel1(KernelSlot& ks, uint32_t obj) {
  const Kernel& k = ks.k;
  // The steady state of native code: the same object bound in the same tree and slot array,
  // and nothing for the C++ side to load (strings).
  if (ks.native && ks.cacheObj == obj && ks.cacheVersion == store.structureVersion &&
      ks.cacheSlots == store.slots.data() && ks.lanes == 1 &&
      ks.loads1.size() == ks.vecLoads1.size()) {
    if (!ks.treeStores1.empty() && !treeStampsClear(ks, eStamp_.data(), eEpoch_, false)) {
      ++ks.lanesRun;
      return runKernelFallback(ks, obj, Fallback::WrittenElsewhere);
    }
    if (uint32_t rc = runNative(ks); rc != kNativeRebind) {
      ++ks.lanesRun;
      if (rc != kNativeOk) return runKernelFallback(ks, obj, nativeFailure(ks, obj));
      if (k.phase == Phase::Discrete) {
        size_t next = 0;
        kernelReplay(k, ks.regs.data(), 1, 0, next, ks.cacheAbs.data(), ks.cacheObjs.data());
      } else if (!ks.treeStores1.empty()) {
        commitTrees1(ks);
      }
      ++ks.nativeLanes;
      return;
    }
  }
  const bool native = ks.native != nullptr;
  if (!kernelSetup(ks, 1, 1)) return runKernelFallback(ks, obj, Fallback::TimeStep);
  double* R = ks.regs.data();  // (laid out by kernelSetup)
  if (!kernelPrologue1(ks, R, obj, native)) return runKernelFallback(ks, obj, prologueWhy_);
  kPend_.clear();
  if (native) {
    if (!ks.treeStores1.empty() && !treeStampsClear(ks, eStamp_.data(), eEpoch_, false))
      return runKernelFallback(ks, obj, Fallback::WrittenElsewhere);
    if (runNative(ks) != kNativeOk) return runKernelFallback(ks, obj, nativeFailure(ks, obj));
  } else if (kernelCode1(ks)) {
    return runKernelFallback(ks, obj, codeFailure(k, R, 1, 0, 1));
  }
  if (k.phase == Phase::Discrete) {
    size_t next = 0;
    kernelReplay(k, R, 1, 0, next, ks.cacheAbs.data(), ks.cacheObjs.data());
  } else if (!native && !kernelCommit1(ks)) {  // (the native code stores itself)
    return runKernelFallback(ks, obj, Fallback::WrittenElsewhere);
  } else if (native) {
    commitTrees1(ks);  // (what the native code cannot build)
  }
  ++(native ? ks.nativeLanes : ks.threadedLanes);
  if (!native && ks.jit == KernelSlot::JitUntried && ks.lanesRun >= jitThreshold) compileJit(ks);
}

// After a successful run (ks.plan is bound): the native code, or the interpreter for good.
void Machine::compileJit(KernelSlot& ks) {
  static const JitHooks hooks{&Machine::nativePend, [](Value* dst, double v) { dst->setReal(v); },
                              &Machine::nativeVecForWrite};
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  ks.native = compileNative(ks.k, ks.plan, hooks, &error, jitDump);
  // A hook must not throw through native frames (they have no unwind information): with room
  // for every pend of one run, nativePend never allocates. (nativeVecForWrite allocates a new
  // vector only when the field holds something else; running out of memory there ends the
  // process.)
  if (kPend_.capacity() < ks.k.pends.size()) kPend_.reserve(ks.k.pends.size());
  ks.jit = ks.native ? KernelSlot::JitReady : KernelSlot::JitOff;
  if (!kernelDump) return;
  const char* cls = m_->classes[static_cast<size_t>(ks.k.cls)].name.c_str();
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (ks.native)
    std::fprintf(stderr, "native code for %s: %zu bytes in %.0f us (%zu loads, %zu stores)\n", cls,
                 ks.native->bytes(), us, ks.numLoads1.size() + ks.loads1.size(),
                 ks.plan.stores.size());
  else
    std::fprintf(stderr, "no native code for %s: %s\n", cls, error.c_str());
}

void Machine::nativePend(void* machine, uint32_t pend) {
  static_cast<Machine*>(machine)->kPend_.push_back({0, pend});
}

// As storeVector: in place when the field alone owns a vector of that length (and no element
// holds heap data the native stores would overwrite), else a new vector.
Value* Machine::nativeVecForWrite(Value* dst, uint32_t width) {
  if (ValueVec* es = dst->uniqueElems(); es && es->size() == width) {
    bool plain = true;
    for (const Value& e : *es) plain = plain && !e.isString() && !e.isVector() && !e.isList();
    if (plain) return es->data();
  }
  *dst = Value::vector(ValueVec(width, Value::real(0.0)));
  return dst->uniqueElems()->data();
}

// How native code may settle a pend (kernel_jit.h): a number, from a register or a constant.
JitPlan::Pend Machine::nativePendPlan(const KPend& p) const {
  JitPlan::Pend np;
  if (p.constant >= 0) {
    const Value& c = m_->constants[static_cast<size_t>(p.constant)];
    if (c.isInt()) {
      np.how = JitPlan::Pend::Int;
      np.value = c.asInt();
    } else if (c.isDouble()) {
      np.how = JitPlan::Pend::DoubleConst;
      np.bits = std::bit_cast<uint64_t>(c.rawDouble());
    }
  } else if (p.kind == ValueKind::Double && p.regs.size() == 1) {
    np.how = p.isInt[0] ? JitPlan::Pend::Int : JitPlan::Pend::DoubleReg;
    np.value = p.isInt[0] ? p.ints[0] : 0;
    np.reg = p.regs[0];
  }
  return np;
}

void Machine::configure(const EngineOptions& o) {
  useKernels = o.engine != EngineOptions::Engine::Reference;
  jitThreshold = o.engine == EngineOptions::Engine::Native ? o.jitThreshold : kNoJit;
  kernelDump = o.kernelDump;
  jitDump = o.jitDump;
  printSink = o.print;
}

void Machine::runKernelFallback(KernelSlot& ks, uint32_t obj, Fallback why) {
  ++ks.lanesFailed;
  ++ks.fell[static_cast<size_t>(why)];
  if (why == Fallback::FieldKind && ks.recompiles < 2 && !ks.recompile) {
    // Most lanes since the kernel was compiled failed a field's kind: compile it again with the
    // shapes of the next object that runs it (kernelCompile), after this traversal's batch.
    const uint64_t fails =
        ks.fell[static_cast<size_t>(Fallback::FieldKind)] - ks.kindFailsAtCompile;
    if (fails >= 2 && fails * 2 >= ks.lanesRun - ks.lanesAtCompile) {
      ks.recompile = true;
      ++kernelsVersion_;  // (recorded traversals call the kernel without asking for it)
    }
  }
  runBodyGeneric(obj, ks.k.phase);
}

// Native code failed a lane without saying why: the interpreted kernel on the same object
// tells (its test is exact where the native one is a superset: a NaN sum or product). Rare,
// so the cost does not matter; it has no effect (pends dropped, nothing committed).
Fallback Machine::nativeFailure(KernelSlot& ks, uint32_t obj) {
  if (!kernelSetup(ks, 1, 0)) return Fallback::TimeStep;
  double* R = ks.regs.data();
  if (!kernelPrologue1(ks, R, obj, false)) return prologueWhy_;
  kPend_.clear();
  const bool failed = kernelCode1(ks);
  kPend_.clear();
  if (!failed) {
    for (uint32_t i : ks.stampChecks1) {
      const KernelSlot::Store1& st = ks.stores1[i];
      if ((!st.dirty || *st.dirty != 0.0) && eStamp_[st.abs] == eEpoch_)
        return Fallback::WrittenElsewhere;
    }
    return Fallback::NativeNan;
  }
  return codeFailure(ks.k, R, 1, 0, 1);
}

Fallback Machine::codeFailure(const Kernel& k, const double* R, uint32_t stride, uint32_t lane,
                              uint32_t n) const {
  auto at = [&](uint32_t r) { return R[static_cast<size_t>(r) * stride + lane]; };
  for (size_t pc = 0; pc < k.code.size(); ++pc) {
    const KInstr& in = k.code[pc];
    switch (in.op) {
      case KOp::Add:
      case KOp::Mul:
        if (at(in.a) != at(in.a) && at(in.b) != at(in.b)) return Fallback::NanPair;
        break;
      case KOp::FailNe:
        if ((in.c == kAlways || at(in.c) != 0.0) && !(at(in.a) == at(in.b)))
          return Fallback::Conflict;
        break;
      case KOp::FailIf:
        if (at(in.a) != 0.0)
          return in.fn == 1   ? Fallback::IntRange
                 : in.fn == 2 ? Fallback::Conflict
                              : Fallback::NoCase;
        break;
      case KOp::Integrate:
        if (!(at(in.d) - at(in.d) == 0.0)) return Fallback::NanState;
        break;
      case KOp::Block: {  // skipped only when no lane of the batch took it
        bool taken = false;
        for (uint32_t i = 0; i < n && !taken; ++i)
          taken = R[static_cast<size_t>(in.a) * stride + i] != 0.0;
        if (!taken) pc = in.b;
        break;
      }
      default:
        break;
    }
  }
  return Fallback::NativeNan;  // (not reached: a lane fails at one of the tests above)
}

void Machine::runKernel(KernelSlot& ks, const uint32_t* objs, const uint32_t* bases, uint32_t n,
                        uint32_t stride) {
  if (n == 1) return runKernel1(ks, objs[0]);
  const Kernel& k = ks.k;
  const bool hOk = kernelSetup(ks, kKernelLanes, n);
  double* R = ks.regs.data();
  const size_t nl = k.locs.size();
  // The fast path: a batch of self-only lanes where nothing fails (the common case).
  if (bases && k.bases.empty() && hOk && kernelPrologueSelf(k, R, bases, n, stride)) {
    kPend_.clear();
    if (!batchCodeFast(k, R, n)) {
      if (k.phase == Phase::Continuous && kernelCommitSelf(k, R, n)) {
        ks.batchLanes += n;
        return;
      }
      if (k.phase == Phase::Discrete) {
        ks.batchLanes += n;
        if (kPend_.empty()) return;
        for (const auto& [lane, p] : kPend_) {  // the assigned lanes' targets, then replay
          uint32_t li = k.pends[p].loc;
          kAbs_[lane * nl + li] = bases[lane] + static_cast<uint32_t>(k.locs[li].slot);
          kObj_[lane * nl + li] = objs[lane];
        }
        sortPending(n);
        size_t next = 0;
        for (uint32_t i = 0; i < n; ++i)
          kernelReplay(k, R, kKernelLanes, i, next, kAbs_.data() + i * nl, kObj_.data() + i * nl);
        return;
      }
    }
  }
  // The exact path: a failure flag per lane, lanes committed (or run by the tree walk) in order.
  bool any = false;
  for (uint32_t i = 0; i < n; ++i) {
    kFailed_[i] = !hOk || !kernelPrologue(k, R, kKernelLanes, i, objs[i]);
    kWhy_[i] = !hOk ? Fallback::TimeStep : kFailed_[i] ? prologueWhy_ : Fallback::Count;
    any = any || !kFailed_[i];
  }
  kPend_.clear();
  if (any) batchCodeExact(k, R, n);
  sortPending(n);
  size_t next = 0;
  for (uint32_t i = 0; i < n; ++i) {
    Fallback why = kWhy_[i];
    if (!kFailed_[i]) {
      if (k.phase == Phase::Discrete) {
        kernelReplay(k, R, kKernelLanes, i, next, kAbs_.data() + i * nl, kObj_.data() + i * nl);
        ++ks.batchLanes;
        continue;
      }
      if (kernelCommit(k, R, kKernelLanes, i)) {
        ++ks.batchLanes;
        continue;
      }
      why = Fallback::WrittenElsewhere;
    } else if (why == Fallback::Count) {  // the prologue passed: the code failed the lane
      why = codeFailure(k, R, kKernelLanes, i, n);
    }
    while (next < kPend_.size() && kPend_[next].first == i) ++next;
    runKernelFallback(ks, objs[i], why);
  }
}

const char* fallbackText(Fallback f) {
  static const char* texts[] = {
      "engine reference",
      "guard sampling",
      "Traditional 2012",
      "forward Euler",
      "collect mode",
      "not compiled",
      "a field of another kind than compiled",
      "an object reference",
      "simulator.timeStep not a double",
      "a field another object wrote",
      "a second write with another value",
      "NaN or infinity into a state variable",
      "a sum or product of two NaNs",
      "a NaN sum or product (native code)",
      "no matching case",
      "integer arithmetic beyond 32 bits",
  };
  static_assert(sizeof(texts) / sizeof(texts[0]) == kFallbackCount);
  return texts[static_cast<size_t>(f)];
}

uint64_t KernelStat::fellBack() const {
  uint64_t n = 0;
  for (size_t i = 0; i < kFallbackCount; ++i)
    if (kernelTried(static_cast<Fallback>(i))) n += interpreted[i];
  return n;
}

uint64_t KernelStat::kernelsOff() const {
  uint64_t n = 0;
  for (size_t i = 0; i < kFallbackCount; ++i)
    if (!kernelTried(static_cast<Fallback>(i))) n += interpreted[i];
  return n;
}

Fallback Machine::kernelsOffReason() const {
  if (!useKernels) return Fallback::EngineReference;
  if (guards) return Fallback::GuardSampling;
  if (config.body2012 || config.immediateDiscrete) return Fallback::Body2012;
  if (config.deferContinuous) return Fallback::ForwardEuler;
  return Fallback::Collect;
}

std::vector<KernelStat> Machine::kernelStats() const {
  std::vector<KernelStat> out;
  static const char* variants[] = {"discrete", "continuous", "derivatives"};
  for (size_t i = 0; i < kernels_.size(); ++i) {
    const KernelSlot& ks = kernels_[i];
    const ClassInfo& c = m_->classes[i / 3];
    if (c.isSimulator) continue;
    KernelStat st;
    for (size_t f = 0; f < kFallbackCount; ++f) st.interpreted[f] = ks.fell[f];
    if (ks.state == KernelSlot::Untried && st.kernelsOff() == 0) continue;
    st.cls = c.name;
    st.variant = variants[i % 3];
    st.compiled = ks.state == KernelSlot::Ready;
    st.batch = ks.batchLanes;
    st.threaded = ks.threadedLanes;
    st.native = ks.nativeLanes;
    if (ks.native) st.nativeBytes = ks.native->bytes();
    if (ks.state == KernelSlot::Off) {
      if (!ks.offAt.empty() && m_->source) {
        const LineCol lc = m_->source->lineCol(ks.offAt.begin);
        std::string text(m_->source->slice(ks.offAt));
        if (const size_t nl = text.find('\n'); nl != std::string::npos)
          text = text.substr(0, nl) + " ...";
        st.stoppedAt = std::to_string(lc.line) + ":" + std::to_string(lc.column) + ": " + text;
      } else if (ks.offAt.empty()) {
        st.stoppedAt = "the appended integration";
      }
      if (!ks.offWhy.empty()) st.stoppedAt += (st.stoppedAt.empty() ? "" : ": ") + ks.offWhy;
    }
    out.push_back(std::move(st));
  }
  return out;
}

// One line per class and variant:
//   Ball continuous: 400 lanes, 3 run by the interpreter (batch 397; 3 a field of another ...)
//   Main continuous: not compiled, 2001 run by the interpreter (stopped at 9:3: ...: why)
//   Ball derivatives: kernels off, 800 run by the interpreter (guard sampling)
std::string Machine::kernelReport() const {
  std::string out;
  for (const KernelStat& st : kernelStats()) {
    const uint64_t tried = st.batch + st.threaded + st.native + st.fellBack();
    if (tried == 0 && st.kernelsOff() == 0) continue;  // an empty body: nothing ran
    out += st.cls + " " + st.variant + ": ";
    std::string off;
    for (size_t f = 0; f < kFallbackCount; ++f)
      if (!kernelTried(static_cast<Fallback>(f)) && st.interpreted[f])
        off += (off.empty() ? "" : ", ") + std::string(fallbackText(static_cast<Fallback>(f))) +
               " " + std::to_string(st.interpreted[f]);
    if (tried == 0) {
      out += "kernels off, " + std::to_string(st.kernelsOff()) + " run by the interpreter (" + off +
             ")\n";
      continue;
    }
    if (!st.compiled) {
      out += "not compiled, " + std::to_string(st.fellBack()) + " run by the interpreter";
      if (!st.stoppedAt.empty()) out += " (stopped at " + st.stoppedAt + ")";
    } else {
      out += std::to_string(tried) + " lanes, " + std::to_string(st.fellBack()) +
             " run by the interpreter";
      if (st.nativeBytes) out += ", native code " + std::to_string(st.nativeBytes) + " bytes";
      std::string detail;
      auto path = [&](const char* name, uint64_t n) {
        if (n) detail += (detail.empty() ? "" : ", ") + std::string(name) + " " + std::to_string(n);
      };
      path("batch", st.batch);
      path("threaded", st.threaded);
      path("native", st.native);
      std::string why;
      for (size_t f = 0; f < kFallbackCount; ++f)
        if (kernelTried(static_cast<Fallback>(f)) && st.interpreted[f])
          why += (why.empty() ? "" : ", ") + std::to_string(st.interpreted[f]) + " " +
                 fallbackText(static_cast<Fallback>(f));
      if (!why.empty()) detail += (detail.empty() ? "fell back: " : "; fell back: ") + why;
      if (!detail.empty()) out += " (" + detail + ")";
    }
    if (!off.empty()) out += "; kernels off: " + std::to_string(st.kernelsOff()) + " (" + off + ")";
    out += "\n";
  }
  return out;
}

}  // namespace acumen
