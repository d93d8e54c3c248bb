// The interpreter loop (spec 7 and 8). Expressions are evaluated by a switch over compact
// nodes whose operands are pre-resolved slot, local and name indices.
#include "core/eval/vm.h"

#include <cmath>
#include <cstring>

#include "core/support/limits.h"

namespace acumen {

namespace {

std::string shortText(const Value& v, const Store& st) {
  std::string s = formatValue(v, [&](uint32_t o) { return st.idText(o); });
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

}  // namespace

// The values of `v`, nested vectors' values included, counted up to just beyond `cap` (so a
// vector that shares its halves, [v, v], costs no more than the cap to count).
static size_t leafCount(const Value& v, size_t cap) {
  if (!v.isVector() || v.size() == 0) return 1;
  size_t n = 0;
  for (const Value& e : v.elems()) {
    n += e.isVector() ? leafCount(e, cap - std::min(n, cap)) : 1;
    if (n > cap) break;
  }
  return n;
}

void Machine::checkVectorSize(const ValueVec& elems, SourceRange r) {
  size_t n = 0;
  for (const Value& e : elems) {
    n += e.isVector() ? leafCount(e, maxVectorLength - std::min(n, maxVectorLength)) : 1;
    if (n > maxVectorLength)
      fail("vector with more than " + std::to_string(maxVectorLength) +
               " values, nested vectors included (" + limitSetting("max-vector-length") + ")",
           r);
  }
}

std::string Machine::describeObject(uint32_t obj) const {
  if (obj >= store.objects.size()) return "?";
  const ObjectRec& r = store.objects[obj];
  std::string id = store.idText(obj);
  if (id.size() > 48)  // a deep object: its id is as long as its depth
    id = id.substr(0, 24) + "..." + id.substr(id.size() - 12) + " (" + std::to_string(r.depth) +
         " deep)";
  return id + " : " + m_->classes[static_cast<size_t>(r.cls)].name;
}

std::string Machine::fieldName(uint32_t obj, int32_t slot) const {
  if (obj >= store.objects.size() || slot < 0) return {};
  const ClassInfo& c = m_->classes[static_cast<size_t>(store.objects[obj].cls)];
  return static_cast<size_t>(slot) < c.fields.size() ? c.fields[static_cast<size_t>(slot)].str()
                                                     : std::string();
}

SourceRange Machine::derivativeEquation(uint32_t obj, int32_t slot) const {
  if (obj >= store.objects.size() || slot < 0) return {};
  const ClassInfo& c = m_->classes[static_cast<size_t>(store.objects[obj].cls)];
  if (static_cast<size_t>(slot) >= c.fields.size()) return {};
  const Name& x = c.fields[static_cast<size_t>(slot)];
  int32_t deriv = kNoSlot;
  for (size_t i = 0; i < c.fields.size(); ++i)
    if (c.fields[i].id == x.id && c.fields[i].primes == x.primes + 1)
      deriv = static_cast<int32_t>(i);
  SourceRange found;
  if (deriv == kNoSlot) return found;
  forEachStmt(c.body, [&](const CStmt& s) {
    if (found.empty() && s.op == StmtOp::AssignSelf && s.slot == deriv &&
        s.assign != AssignKind::Discrete)
      found = s.range;
  });
  return found;
}

void Machine::fail(const std::string& msg, SourceRange r) {
  RuntimeError e;
  e.message = msg;
  e.range = r;
  e.object = self_;
  if (curField_ >= 0) e.field = fieldName(self_, curField_);
  throw e;
}

void Machine::ensureScratch() {
  size_t n = store.slots.size();
  // Called at every create: grown a sixteenth ahead, so that a million creates resize a few
  // hundred times, while at most that sixteenth is written (made resident) before it is used.
  if (stamp_.size() < n) {
    const size_t m = n + n / 16 + 64;
    stamp_.resize(m, 0);
    pendIndex_.resize(m, 0);
    eStamp_.resize(m, 0);
    pinned.resize(m, false);
  }
  if (config.collect && bindStamp_.size() < stamp_.size()) {
    bindStamp_.resize(stamp_.size(), 0);
    bindIdx_.resize(stamp_.size(), 0);
  }
}

void Machine::setFrameFor(int32_t cls) {
  size_t need = frame_ + m_->classes[static_cast<size_t>(cls)].localCount;
  if (locals_.size() < need) locals_.resize(std::max(need, locals_.size() * 2 + 8));
}

void Machine::checkCancel() {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled{};
}

// --- start-up (7.3) -------------------------------------------------------------------------

void Machine::initialStore() {
  store = Store{};
  runs_.clear();  // a new store: the cached sibling runs and field addresses are stale
  constraintsChecked_.clear();
  for (TraversalPlan& p : plans_) p.valid = false;
  for (KernelSlot& ks : kernels_) ks.cacheObj = kNoObject;
  const ClassInfo& mainCls = m_->classes[static_cast<size_t>(m_->mainClass)];
  uint32_t mainObj = store.add(m_->mainClass, kNoObject, mainCls.fields.size());
  const ClassInfo& simCls = m_->classes[static_cast<size_t>(m_->simulatorClass)];
  uint32_t sim = store.add(m_->simulatorClass, mainObj, simCls.fields.size());  // #0.0
  store.slot(sim, kSimTime) = Value::real(0.0);
  store.slot(sim, kSimTimeStep) = Value::real(0.01);
  store.slot(sim, kSimEndTime) = Value::real(10.0);
  store.slot(sim, kSimResultType) = Value::resultType(ResultType::Discrete);
  store.slot(sim, kSimOutputRows) = Value::string("WhenChanged");
  store.slot(sim, kSimContinuousSkip) = Value::integer(0);
  store.slot(sim, kSimExpects) = Value::integer(0);
  store.slot(sim, kSimObserves) = Value::integer(0);
  store.slot(sim, kSimObserves + 1) = Value::real(1e-6);  // relTol (EXT, solver semantics)
  store.slot(sim, kSimObserves + 2) = Value::real(1e-9);  // absTol
  store.slot(sim, kSimMethod) = Value::string("RungeKutta");
  store.slot(sim, kSimHypothesisReport) = Value::string("Comprehensive");
  if (simCls.fields.size() > kSimParameters) {
    int32_t pc = m_->classIndex("Parameters");
    if (pc >= 0)
      store.slot(sim, kSimParameters) =
          Value::className(m_->classes[static_cast<size_t>(pc)].internedName);
  }
  if (!mainCls.fields.empty()) store.slot(mainObj, 0) = Value::object(sim);
  ensureScratch();
  self_ = mainObj;
  selfBase_ = store.objects[mainObj].base;
  selfClass_ = m_->mainClass;
  frame_ = 0;
  setFrameFor(m_->mainClass);
  initPath_.clear();
  initPathOn_ = initOverrides || initRecords;
  createVia_ = -1;
  struct PathOff {
    bool& on;
    ~PathOff() { on = false; }
  } pathOff{initPathOn_};
  try {
    for (size_t i = 0; i < mainCls.inits.size(); ++i) {
      curField_ = mainCls.inits[i].first;
      Value v = runInit(mainCls.inits[i].first, mainCls.inits[i].second);
      store.slot(mainObj, mainCls.inits[i].first) = std::move(v);
    }
  } catch (Located& l) {
    throw l.e;
  }
  curField_ = -1;
  ensureScratch();
}

Value Machine::runInit(int32_t slot, int32_t node) {
  const Node& n = m_->nodes[static_cast<size_t>(node)];
  if (!initPathOn_) return eval(node);
  Value v;
  bool overridden = false;
  if (initOverrides)
    for (const InitOverride& o : *initOverrides)
      if (o.slot == slot && o.path == initPath_) {
        v = o.value;
        overridden = true;
      }
  if (!overridden) {
    createVia_ = n.op == NodeOp::Create ? slot : -1;
    v = eval(node);
    createVia_ = -1;
  }
  recordInit(slot, v, n.range);
  return v;
}

void Machine::recordInit(int32_t slot, const Value& v, SourceRange r) {
  if (initRecords) initRecords->push_back({initPath_, selfClass_, slot, v, r});
}

// --- traversal (8.3) ------------------------------------------------------------------------

void Machine::traverse(Phase ph) {
  TraversalPlan& plan = plans_[kernelIndex(0, ph)];
  const bool plans = kernelsOn();
  if (plans && plan.valid && plan.version == store.structureVersion &&
      plan.kernelsVersion == kernelsVersion_) {
    try {
      runPlan(plan);
    } catch (Located& l) {
      throw l.e;
    }
    return;
  }
  plan.valid = false;
  plan.steps.clear();
  recording_ = plans ? &plan : nullptr;
  struct StopRecording {  // on every way out, exceptions included
    TraversalPlan*& r;
    ~StopRecording() { r = nullptr; }
  } stop{recording_};
  const uint64_t version = store.structureVersion, kernelsVersion = kernelsVersion_;
  try {
    auto& stack = stack_;
    stack.clear();
    visit(Store::kMain, ph);
    stack.push_back({Store::kMain, 0});
    while (!stack.empty()) {
      auto& top = stack.back();
      const auto& kids = store.children(top.first);
      if (top.second >= kids.size()) {
        stack.pop_back();
        continue;
      }
      uint32_t c = kids[top.second];
      if (useBatches && kids.size() - top.second > 1) {
        // Childless siblings of one class run as the lanes of one kernel batch; their bodies
        // touch only their own fields, so running them side by side changes nothing.
        const SiblingRuns& sr = siblingRuns(top.first);
        uint32_t len = sr.runLen[top.second];
        if (len > 1) {
          KernelSlot* ks = kernelFor(store.objects[c].cls, ph, c);
          if (ks && ks->k.batchable()) {
            uint32_t n = std::min(len, kKernelLanes), at = top.second;
            top.second += n;
            visits_ += n;
            checkCancel();
            const uint32_t stride = sr.strideOf(at, n);
            if (recording_)
              recording_->steps.push_back({ks, kNoObject, n, &kids[at], &sr.bases[at], stride});
            runKernel(*ks, &kids[at], &sr.bases[at], n, stride);
            continue;
          }
        }
      }
      ++top.second;
      visit(c, ph);
      if (store.hasChildren(c)) stack.push_back({c, 0});
    }
  } catch (Located& l) {
    throw l.e;
  }
  if (recording_ && version == store.structureVersion && kernelsVersion == kernelsVersion_) {
    plan.valid = true;
    plan.version = version;
    plan.kernelsVersion = kernelsVersion;
  }
}

// runBody, noting in the plan being recorded what ran (a body that is not a kernel ends the
// recording: it could change the tree).
void Machine::visit(uint32_t obj, Phase ph) {
  if (recording_) {
    const ObjectRec& r = store.objects[obj];
    if (m_->classes[static_cast<size_t>(r.cls)].isSimulator) return;  // no body
    KernelSlot* ks = kernelFor(r.cls, ph, obj);
    if (!ks) {
      recording_ = nullptr;
    } else if (!ks->k.code.empty() || !ks->k.locs.empty()) {
      recording_->steps.push_back({ks, obj, 1, nullptr, nullptr, 0});
    }
  }
  runBody(obj, ph);
}

void Machine::runPlan(const TraversalPlan& plan) {
  for (const TraversalPlan::Step& st : plan.steps) {
    const uint32_t before = visits_;
    visits_ += st.n;
    if ((before ^ visits_) & ~1023u) checkCancel();  // crossed a multiple of 1024
    if (st.n == 1)
      runKernel1(*st.ks, st.obj);
    else
      runKernel(*st.ks, st.objs, st.bases, st.n, st.stride);
  }
}

const Machine::SiblingRuns& Machine::siblingRuns(uint32_t parent) {
  SiblingRuns& sr = runs_[parent];
  if (sr.version == store.structureVersion) return sr;
  const auto& kids = store.children(parent);
  size_t n = kids.size();
  sr.runLen.assign(n, 1);
  sr.bases.resize(n);
  for (size_t j = n; j-- > 0;) {
    const ObjectRec& r = store.objects[kids[j]];
    sr.bases[j] = r.base;
    if (j + 1 < n && !store.hasChildren(kids[j])) {
      const ObjectRec& q = store.objects[kids[j + 1]];
      if (!store.hasChildren(kids[j + 1]) && q.cls == r.cls)
        sr.runLen[j] =
            static_cast<uint8_t>(std::min<int>(sr.runLen[j + 1] + 1, SiblingRuns::kRunCap));
    }
  }
  sr.evenLen.assign(n, 1);
  sr.stride.assign(n, 0);
  for (size_t j = n - 1; n > 1 && j-- > 0;) {
    if (sr.bases[j + 1] <= sr.bases[j]) continue;
    const uint32_t d = sr.bases[j + 1] - sr.bases[j];
    sr.stride[j] = d;
    sr.evenLen[j] =
        sr.stride[j + 1] == d
            ? static_cast<uint8_t>(std::min<int>(sr.evenLen[j + 1] + 1, SiblingRuns::kRunCap))
            : 2;
  }
  sr.version = store.structureVersion;
  return sr;
}

void Machine::runBody(uint32_t obj, Phase ph) {
  if ((++visits_ & 1023) == 0) checkCancel();
  if (KernelSlot* ks = kernelFor(store.objects[obj].cls, ph, obj)) {
    if (!ks->k.code.empty() || !ks->k.locs.empty()) runKernel1(*ks, obj);  // else nothing to do
    return;
  }
  // The kernel report: objects of uncompiled classes, and those run with kernels off.
  ensureKernelSlots();
  KernelSlot& ks = kernels_[kernelIndex(store.objects[obj].cls, ph)];
  if (kernelsOn()) {
    ++ks.lanesFailed;
    ++ks.fell[static_cast<size_t>(Fallback::NotCompiled)];
  } else {
    ++ks.fell[static_cast<size_t>(kernelsOffReason())];
  }
  runBodyGeneric(obj, ph);
}

void Machine::runBodyGeneric(uint32_t obj, Phase ph) {
  const ObjectRec& r = store.objects[obj];
  const ClassInfo& c = m_->classes[static_cast<size_t>(r.cls)];
  if (c.isSimulator) return;
  self_ = obj;
  selfBase_ = r.base;
  selfClass_ = r.cls;
  frame_ = 0;
  if (c.localCount) setFrameFor(r.cls);
  if (config.collect) {  // the whole body: in 2015 equations are collected in every phase
    for (uint32_t i = 0; i < c.hypotheses.size(); ++i) cHyps.push_back({obj, r.cls, i});
    exec(c.body, ph);
    return;
  }
  exec(c.phaseBody[config.body2012][ph == Phase::Continuous], ph);
  if (ph == Phase::Continuous && !config.body2012 && !config.skipIntegration &&
      !c.integrations.empty()) {
    // The common case of integrate() inline: doubles, a finite result, no deferral.
    const Value& hv = store.slots[store.objects[Store::kSimulator].base + kSimTimeStep];
    bool fast = hv.isDouble() && !config.deferContinuous;
    double h = hv.asDouble();
    for (const Integration& in : c.integrations) {
      uint32_t abs = selfBase_ + static_cast<uint32_t>(in.target);
      Value& cur = store.slots[abs];
      const Value& e = store.slots[selfBase_ + static_cast<uint32_t>(in.source)];
      if (fast && cur.isDouble() && e.isDouble()) {
        double p = e.asDouble() * h;
        double y = cur.asDouble() + p;
        if (std::isfinite(y) && eStamp_[abs] != eEpoch_) {
          cur.setReal(y);
          continue;
        }
      }
      curField_ = in.target;
      integrate(obj, in.target, e, in.range);
      curField_ = -1;
    }
  }
}

void Machine::exec(const std::vector<CStmt>& ss, Phase ph) {
  for (const CStmt& s : ss) execStmt(s, ph);
}

void Machine::execStmt(const CStmt& s, Phase ph) {
  switch (s.op) {
    case StmtOp::AssignSelf:
    case StmtOp::AssignDyn:
      execAssign(s, ph);
      return;
    case StmtOp::If: {
      bool b;
      if (condFast(s.expr, b)) {
        exec(b ? s.body : s.elseBody, ph);
        return;
      }
      Value c = eval(s.expr);
      if (!c.isBool())
        fail("condition is not a boolean: " + shortText(c, store),
             m_->nodes[static_cast<size_t>(s.expr)].range);
      exec(c.asBool() ? s.body : s.elseBody, ph);
      return;
    }
    case StmtOp::Switch: {
      Value v = eval(s.expr);
      for (size_t i = 0; i < s.cases.size(); ++i)
        if (m_->constants[static_cast<size_t>(s.caseLabels[i])] == v) {
          exec(s.cases[i], ph);
          return;
        }
      fail("no case matching " + shortText(v, store), s.range);
    }
    case StmtOp::For: {
      Value coll = eval(s.expr);
      if (!coll.isVector() && !coll.isList())
        fail(shortText(coll, store) + " is neither a vector nor a list",
             m_->nodes[static_cast<size_t>(s.expr)].range);
      uint32_t slot = frame_ + static_cast<uint32_t>(s.local);
      size_t n = coll.size();
      for (size_t i = 0; i < n; ++i) {
        if ((++visits_ & 4095) == 0) checkCancel();
        locals_[slot] = coll.elems()[i];
        exec(s.body, ph);
      }
      return;
    }
    case StmtOp::CreateStmt:
      if (ph == Phase::Discrete && config.deferCreate)
        collectCreate(s);
      else if (ph == Phase::Discrete)
        eval(s.expr);
      return;
    case StmtOp::CreateAssign: {
      if (ph != Phase::Discrete) return;
      if (config.deferCreate) {
        collectCreate(s);
        return;
      }
      uint32_t target = self_;
      int32_t slot = s.slot;
      if (slot < 0) {
        target = evalObject(s.obj, true);
        slot = slotIn(target, s.name);
        if (slot < 0)
          fail("variable " + m_->nameStrings[static_cast<size_t>(s.name)] +
                   " not declared (in object " + store.idText(target) + ")",
               s.targetRange);
      }
      uint32_t me = self_;
      Value ref = eval(s.expr);
      store.slot(target, slot) = ref;  // written at once, not deferred (7.5 step 8)
      self_ = me;
      return;
    }
    case StmtOp::Terminate: {
      if (ph != Phase::Discrete) return;
      uint32_t o = evalObject(s.expr, true);
      if (o == Store::kMain) fail("Main cannot be terminated", s.range);
      uint32_t newParent = store.objects[o].parent;
      // Reference 2015 finds the orphans when it removes the objects (3.3), the others now.
      if (!config.deferCreate)
        for (uint32_t c : store.children(o)) reparent.push_back({c, newParent});
      terminated.push_back(o);
      return;
    }
    case StmtOp::Move: {
      if (ph != Phase::Discrete) return;
      if (s.obj < 0) fail("move must have the form move o.x p", s.range);
      uint32_t o = evalObject(s.obj, true);
      Value moved = readField(Value::object(o), s.name, m_->nodes[static_cast<size_t>(s.obj)]);
      if (!moved.isObject()) fail(shortText(moved, store) + " is not an object", s.range);
      uint32_t mv = moved.objectIndex();
      checkAlive(mv);
      if (store.objects[mv].parent != o)
        fail("object " + store.idText(mv) + " is not a child of " + store.idText(o), s.range);
      uint32_t p = evalObject(s.expr, true);
      reparent.push_back({mv, p});
      return;
    }
    case StmtOp::SolveLinear:
      if (config.collect)
        collectSolve(s, ph);
      else if (ph == Phase::Continuous)
        execSolve(s);
      return;
  }
}

int32_t Machine::slotIn(uint32_t obj, int32_t name) {
  const ClassInfo& c = m_->classes[static_cast<size_t>(store.objects[obj].cls)];
  return c.slotByName[static_cast<size_t>(name)];
}

void Machine::execAssign(const CStmt& s, Phase ph) {
  if (config.collect) {
    collectAssign(s, ph);
    return;
  }
  bool discrete = s.assign == AssignKind::Discrete;
  if ((ph == Phase::Discrete) != discrete) return;
  if (s.assign == AssignKind::EqI && config.skipIntegration) return;
  uint32_t obj = self_;
  int32_t slot = s.slot;
  if (s.op == StmtOp::AssignDyn) {
    // 7.7: discrete targets must be self or a child; continuous targets are not checked.
    obj = evalObject(s.obj, discrete);
    slot = slotIn(obj, s.name);
    if (slot < 0) {
      std::string f = m_->nameStrings[static_cast<size_t>(s.name)];
      RuntimeError e;
      e.message = "variable " + f + " not declared (in object " + store.idText(obj) + ")";
      e.range = s.targetRange;
      e.object = self_;
      e.field = f;
      throw Located{e};
    }
  }
  int32_t savedField = curField_;
  curField_ = obj == self_ ? slot : -1;
  if (s.assign == AssignKind::EqT && !config.deferContinuous) {
    Num r;
    const Node& en = m_->nodes[static_cast<size_t>(s.expr)];
    if ((en.flags & kNodeNumeric) && evalNumRoot(s.expr, r) && !r.isInt) {
      uint32_t abs = store.objects[obj].base + static_cast<uint32_t>(slot);
      Value& cur = store.slots[abs];
      if (eStamp_[abs] != eEpoch_) {
        eStamp_[abs] = eEpoch_;
        cur.setReal(r.d);
        curField_ = savedField;
        return;
      }
      continuousWrite(obj, slot, Value::real(r.d), s.range);
      curField_ = savedField;
      return;
    }
  }
  Value v = eval(s.expr);
  curField_ = obj == self_ ? slot : -1;
  if (discrete)
    discreteWrite(obj, slot, std::move(v), s.range);
  else if (s.assign == AssignKind::EqI)
    integrate(obj, slot, v, s.range);
  else
    continuousWrite(obj, slot, std::move(v), s.range);
  curField_ = savedField;
}

void Machine::beginDiscrete() {
  ++epoch_;
  pending.clear();
  terminated.clear();
  reparent.clear();
  created = false;
  ensureScratch();
}

void Machine::beginContinuous() {
  ++eEpoch_;
  eSaved_.clear();
  deferred.clear();
  ensureScratch();
}

void Machine::discreteWrite(uint32_t obj, int32_t slot, Value v, SourceRange r) {
  uint32_t abs = store.objects[obj].base + static_cast<uint32_t>(slot);
  ensureScratch();
  if (config.immediateDiscrete) {
    if (pinned[abs]) return;
    // Remember the value at the start of the step: 2012's fixed-point test compares the
    // store before and after the step.
    if (stamp_[abs] != epoch_) {
      stamp_[abs] = epoch_;
      pending.push_back({obj, abs, slot, store.slots[abs], r});
    }
    store.slots[abs] = std::move(v);
    return;
  }
  if (stamp_[abs] == epoch_) {
    const Value& first =
        pendIndex_[abs] == kUnchanged ? store.slots[abs] : pending[pendIndex_[abs]].value;
    if (!(first == v)) {
      RuntimeError e;
      e.message = "repeated discrete assignment to " + fieldName(obj, slot) + " (in object " +
                  store.idText(obj) + "): " + shortText(first, store) + " and " +
                  shortText(v, store);
      e.range = r;
      e.object = obj;
      e.field = fieldName(obj, slot);
      throw Located{e};
    }
    return;
  }
  stamp_[abs] = epoch_;
  // The bits the field holds already (FIX-14): the write changes nothing, so it is not pending;
  // a second write to the field compares against the field itself, which the discrete
  // traversal does not change.
  if (Value::sameBits(store.slots[abs], v)) {
    pendIndex_[abs] = kUnchanged;
    return;
  }
  pendIndex_[abs] = static_cast<uint32_t>(pending.size());
  pending.push_back({obj, abs, slot, std::move(v), r});
}

void Machine::continuousWrite(uint32_t obj, int32_t slot, Value v, SourceRange r) {
  uint32_t abs = store.objects[obj].base + static_cast<uint32_t>(slot);
  if (eStamp_[abs] == eEpoch_) {
    const Value* prev = nullptr;
    if (config.deferContinuous) {
      for (auto it = deferred.rbegin(); it != deferred.rend(); ++it)
        if (it->abs == abs) {
          prev = &it->value;
          break;
        }
    } else {
      for (auto it = eSaved_.rbegin(); it != eSaved_.rend(); ++it)
        if (it->first == abs) {
          prev = &it->second;
          break;
        }
      if (!prev) prev = &store.slots[abs];
    }
    if (prev && !(*prev == v)) {
      RuntimeError e;
      e.message = "repeated continuous assignment to " + fieldName(obj, slot) + " (in object " +
                  store.idText(obj) + "): " + shortText(*prev, store) + " and " +
                  shortText(v, store);
      e.range = r;
      e.object = obj;
      e.field = fieldName(obj, slot);
      throw Located{e};
    }
  }
  eStamp_[abs] = eEpoch_;
  if (config.deferContinuous)
    deferred.push_back({obj, abs, slot, std::move(v), r});
  else
    store.slots[abs] = std::move(v);
}

// `=[i]`: c + e*h, two rounded operations (8.5). NaN or infinity reaching a state variable is
// a run-time error (our NaN policy, documented in core/eval/README.md).
void Machine::integrate(uint32_t obj, int32_t slot, const Value& e, SourceRange r) {
  uint32_t abs = store.objects[obj].base + static_cast<uint32_t>(slot);
  Value& cur = store.slots[abs];
  const Value& hv = store.slots[store.objects[Store::kSimulator].base + kSimTimeStep];
  if (cur.isDouble() && e.isDouble() && hv.isDouble() && !config.deferContinuous) {
    double p = e.asDouble() * hv.asDouble();
    double y = cur.asDouble() + p;
    if (std::isfinite(y)) {
      if (eStamp_[abs] == eEpoch_) eSaved_.push_back({abs, cur});
      cur.setReal(y);
      return;
    }
  }
  const Value& c = cur;
  if (!hv.isNumber()) fail("the time step is not a number: " + shortText(hv, store), r);
  double h = hv.asDouble();
  Value out;
  bool finite = true;
  if (c.isNumber()) {
    if (!e.isNumber())
      fail("cannot integrate " + fieldName(obj, slot) + ": its derivative " + shortText(e, store) +
               " is not a number",
           r);
    double x = c.asDouble();
    double p = e.asDouble() * h;
    double y = x + p;
    finite = std::isfinite(y);
    out = Value::real(y);
  } else if (c.isVector()) {
    if (!e.isVector())
      fail("cannot integrate " + fieldName(obj, slot) + ": its derivative " + shortText(e, store) +
               " is not a vector",
           r);
    const ValueVec& cv = c.elems();
    const ValueVec& ev = e.elems();
    size_t n = std::min(cv.size(), ev.size());
    ValueVec res;
    res.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      if (!cv[i].isNumber() || !ev[i].isNumber())
        fail("cannot integrate " + fieldName(obj, slot) + ": the vectors must hold numbers", r);
      double p = ev[i].asDouble() * h;
      double y = cv[i].asDouble() + p;
      finite = finite && std::isfinite(y);
      res.push_back(Value::real(y));
    }
    out = Value::vector(std::move(res));
  } else {
    fail("cannot integrate " + fieldName(obj, slot) + ", which holds " + shortText(c, store), r);
  }
  if (!finite) {
    RuntimeError err;
    // Blame the equation that produced the value, not the declaration of the derivative.
    const SourceRange eq = derivativeEquation(obj, slot);
    err.message = "NaN or infinity reached the state variable " + fieldName(obj, slot) + " of " +
                  describeObject(obj) +
                  (eq.empty() ? " (derivative " + shortText(e, store) + ")"
                              : ": this equation made its derivative " + shortText(e, store));
    err.range = eq.empty() ? r : eq;
    err.object = obj;
    err.field = fieldName(obj, slot);
    throw Located{err};
  }
  if (config.deferContinuous) {
    if (eStamp_[abs] == eEpoch_) {
      for (auto it = deferred.rbegin(); it != deferred.rend(); ++it)
        if (it->abs == abs) {
          RuntimeError err;
          err.message = "repeated continuous assignment to " + fieldName(obj, slot) +
                        " (in object " + store.idText(obj) + "): an equation and its integration";
          err.range = r;
          err.object = obj;
          err.field = fieldName(obj, slot);
          throw Located{err};
        }
    }
    eStamp_[abs] = eEpoch_;
    deferred.push_back({obj, abs, slot, std::move(out), r});
    return;
  }
  if (eStamp_[abs] == eEpoch_) eSaved_.push_back({abs, store.slots[abs]});
  store.slots[abs] = std::move(out);
}

void Machine::applyDeferred() {
  for (PendingWrite& w : deferred) store.slots[w.abs] = std::move(w.value);
  deferred.clear();
}

namespace {
constexpr size_t kSolveMax = 16;
}

void Machine::checkConstraints(const CStmt& s, const double* a, size_t n, size_t m) {
  if (!constraintsChecked_.insert({&s, self_}).second) return;
  const size_t nq = n - m, stride = kSolveMax + 1;
  auto rangeOf = [&](size_t k) {
    return m_->nodes[static_cast<size_t>(s.coeffs[n * n + n + k])].range;
  };
  auto jac = [&](size_t k, size_t j) { return a[(nq + k) * stride + j]; };
  // The residuals: 1e-8 relative to the constraint's gradient (so a constraint in mm^2
  // is judged like one in m^2), and at least 1e-8 absolute.
  for (size_t k = 0; k < m; ++k) {
    Value v = eval(s.coeffs[n * n + n + k]);
    if (!v.isNumber()) fail("constraint is not a number: " + shortText(v, store), rangeOf(k));
    double scale = 1;
    for (size_t j = 0; j < nq; ++j) scale = std::max(scale, std::fabs(jac(k, j)));
    double c = v.asDouble();
    if (!(std::fabs(c) <= 1e-8 * scale))
      fail("the initial values violate constraint " + std::to_string(k + 1) + ": its residual is " +
               formatDouble(c) + " (at most " + formatDouble(1e-8 * scale) + " is allowed)",
           rangeOf(k));
  }
  for (size_t k = 0; k < m; ++k) {
    Value v = eval(s.coeffs[n * n + n + m + k]);
    double scale = 1;
    for (size_t j = 0; j < nq; ++j) scale = std::max(scale, std::fabs(jac(k, j)));
    double cd = v.isNumber() ? v.asDouble() : 0;
    if (!(std::fabs(cd) <= 1e-8 * scale))
      fail("the initial velocities violate constraint " + std::to_string(k + 1) +
               ": its rate of change J q' is " + formatDouble(cd) + " (at most " +
               formatDouble(1e-8 * scale) +
               " is allowed; the velocities must be tangent to the "
               "constraint)",
           rangeOf(k));
  }
  // Independence: Gram-Schmidt over the gradients in the order written; a gradient that is
  // (numerically) a combination of the earlier ones names them.
  double basis[kSolveMax][kSolveMax];
  size_t owner[kSolveMax], rank = 0;
  for (size_t k = 0; k < m; ++k) {
    double r[kSolveMax], norm0 = 0, coef[kSolveMax];
    for (size_t j = 0; j < nq; ++j) {
      r[j] = jac(k, j);
      norm0 += r[j] * r[j];
    }
    norm0 = std::sqrt(norm0);
    for (size_t p = 0; p < rank; ++p) {
      double d = 0;
      for (size_t j = 0; j < nq; ++j) d += r[j] * basis[p][j];
      coef[p] = d;
      for (size_t j = 0; j < nq; ++j) r[j] -= d * basis[p][j];
    }
    double norm = 0;
    for (size_t j = 0; j < nq; ++j) norm += r[j] * r[j];
    norm = std::sqrt(norm);
    if (norm0 == 0)
      fail("constraint " + std::to_string(k + 1) +
               " has a zero gradient at the initial values (it does not constrain the "
               "coordinates there)",
           rangeOf(k));
    if (norm <= 1e-10 * norm0) {
      std::string others;
      for (size_t p = 0; p < rank; ++p)
        if (std::fabs(coef[p]) > 1e-12 * norm0)
          others += (others.empty() ? "" : ", ") + std::to_string(owner[p] + 1);
      fail("constraint " + std::to_string(k + 1) + " is redundant at the initial values: its " +
               "gradient is a combination of constraint" +
               (others.find(',') != std::string::npos ? "s " : " ") + others +
               " (the constraint Jacobian has rank " + std::to_string(rank) + " < " +
               std::to_string(m) + "); remove it",
           rangeOf(k));
    }
    for (size_t j = 0; j < nq; ++j) basis[rank][j] = r[j] / norm;
    owner[rank++] = k;
  }
}

// Gaussian elimination with partial pivoting for SolveLinear (spec 14.3).
void Machine::execSolve(const CStmt& s) {
  const size_t n = s.unknownSlots.size();
  if (n == 0) return;
  double u[kSolveMax];
  solveSystem(s, u);
  for (size_t j = 0; j < n; ++j) {
    curField_ = s.unknownSlots[j];
    continuousWrite(self_, s.unknownSlots[j], Value::real(u[j]), s.range);
  }
  curField_ = -1;
}

void Machine::solveSystem(const CStmt& s, double* u) {
  const size_t n = s.unknownSlots.size();
  constexpr size_t kMax = kSolveMax;
  if (n == 0) return;
  if (n > kMax) fail("too many unknowns in implicit equations (at most 16)", s.range);
  double a[kMax][kMax + 1];
  double maxAbs = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      int32_t node = s.coeffs[i * n + j];
      Value v = eval(node);
      if (!v.isNumber())
        fail("implicit equations: coefficient is not a number: " + shortText(v, store),
             m_->nodes[static_cast<size_t>(node)].range);
      a[i][j] = v.asDouble();
      maxAbs = std::max(maxAbs, std::fabs(a[i][j]));
    }
  for (size_t i = 0; i < n; ++i) {
    int32_t node = s.coeffs[n * n + i];
    Value v = eval(node);
    if (!v.isNumber())
      fail("implicit equations: constant term is not a number: " + shortText(v, store),
           m_->nodes[static_cast<size_t>(node)].range);
    a[i][n] = -v.asDouble();
  }
  // Constrained lagrange: the m constraint residuals c_k and then their rates c_k' follow b
  // (the last m unknowns are the multipliers, the last m rows the constraint rows).
  const size_t m = (s.coeffs.size() - n * n - n) / 2;
  if (m > 0) checkConstraints(s, &a[0][0], n, m);
  for (size_t col = 0; col < n; ++col) {
    size_t piv = col;
    for (size_t r = col + 1; r < n; ++r)
      if (std::fabs(a[r][col]) > std::fabs(a[piv][col])) piv = r;
    if (!(std::fabs(a[piv][col]) > 1e-12 * maxAbs)) {
      std::string t = formatDouble(time());
      fail(m > 0 ? "the constrained lagrange equations are singular at time " + t +
                       " (the constraint gradients became dependent, or M is singular)"
                 : "implicit equations are singular at time " + t,
           s.range);
    }
    if (piv != col)
      for (size_t k = 0; k <= n; ++k) std::swap(a[piv][k], a[col][k]);
    for (size_t r = col + 1; r < n; ++r) {
      double f = a[r][col] / a[col][col];
      for (size_t k = col; k <= n; ++k) a[r][k] = a[r][k] - f * a[col][k];
    }
  }
  for (size_t i = n; i-- > 0;) {
    double acc = a[i][n];
    for (size_t k = i + 1; k < n; ++k) acc = acc - a[i][k] * u[k];
    u[i] = acc / a[i][i];
  }
}

// --- objects -------------------------------------------------------------------------------

void Machine::checkAlive(uint32_t obj) {
  if (!store.objects[obj].alive) {
    RuntimeError e;
    e.message = "object " + store.idText(obj) + " no longer exists";
    e.object = self_;
    throw e;
  }
}

void Machine::checkAccess(uint32_t obj) {
  if (obj == self_) return;
  checkAlive(obj);
  if (store.objects[obj].parent == self_) return;
  std::string kids;
  for (uint32_t c : store.children(self_)) kids += (kids.empty() ? "" : ", ") + store.idText(c);
  RuntimeError e;
  e.message = "object " + store.idText(obj) + " is neither self nor a child of self (" +
              store.idText(self_) + ", whose children are: " + (kids.empty() ? "none" : kids) + ")";
  e.object = self_;
  throw e;
}

uint32_t Machine::evalObject(int32_t node, bool access) {
  Value o = eval(node);
  const Node& n = m_->nodes[static_cast<size_t>(node)];
  if (!o.isObject()) fail(shortText(o, store) + " is not an object", n.range);
  uint32_t obj = o.objectIndex();
  try {
    if (access)
      checkAccess(obj);
    else
      checkAlive(obj);
  } catch (RuntimeError& e) {
    e.range = n.range;
    throw Located{e};
  }
  return obj;
}

Value Machine::readField(const Value& o, int32_t name, const Node& n) {
  if (!o.isObject()) fail(shortText(o, store) + " is not an object", n.range);
  uint32_t obj = o.objectIndex();
  try {
    checkAccess(obj);
  } catch (RuntimeError& e) {
    e.range = n.range;
    throw Located{e};
  }
  const ObjectRec& r = store.objects[obj];
  int32_t slot = m_->classes[static_cast<size_t>(r.cls)].slotByName[static_cast<size_t>(name)];
  if (slot >= 0) {
    if (bindingsOn) return readBound(obj, slot);
    return store.slots[r.base + static_cast<uint32_t>(slot)];
  }
  switch (slot) {
    case kSlotClassName:
      return Value::className(m_->classes[static_cast<size_t>(r.cls)].internedName);
    case kSlotParent:
      return r.parent == kNoObject ? Value::none() : Value::object(r.parent);
    case kSlotChildren: {
      ValueVec kids;
      for (uint32_t c : store.children(obj)) kids.push_back(Value::object(c));
      return Value::list(std::move(kids));
    }
    default:
      break;
  }
  fail("variable " + m_->nameStrings[static_cast<size_t>(name)] + " not declared (in object " +
           store.idText(obj) + ")",
       n.range);
}

Value Machine::createObject(const Node& n) {
  int32_t via = createVia_;  // this create is the initialiser of self's slot `via`
  createVia_ = -1;           // creates inside its arguments are not
  int32_t cls = createClass(n);
  ValueVec args;
  args.reserve(n.argCount);
  for (uint32_t i = 0; i < n.argCount; ++i) args.push_back(eval(m_->argPool[n.argBegin + i]));
  return instantiate(cls, std::move(args), n.range, via);
}

// The class a Create node names, or the class value its class expression evaluates to.
int32_t Machine::createClass(const Node& n) {
  int32_t cls = n.d;
  if (cls < 0) {
    Value c = eval(n.c);
    if (c.kind() != ValueKind::ClassName)
      fail(shortText(c, store) + " is not a class name", m_->nodes[static_cast<size_t>(n.c)].range);
    for (size_t i = 0; i < m_->classes.size(); ++i)
      if (m_->classes[i].internedName == &c.className() || m_->classes[i].name == c.className())
        cls = static_cast<int32_t>(i);
    if (cls < 0 || cls == m_->simulatorClass)
      fail(c.className() + " is not a class that can be created", n.range);
  }
  return cls;
}

// 7.5 steps 4 to 8: a child of self_ of class cls with these arguments.
Value Machine::instantiate(int32_t cls, ValueVec args, SourceRange range, int32_t via) {
  const ClassInfo& ci = m_->classes[static_cast<size_t>(cls)];
  if (args.size() != ci.paramCount)
    fail(std::string(args.size() > ci.paramCount ? "too many" : "not enough") +
             " arguments to create " + ci.name + " (expected " + std::to_string(ci.paramCount) +
             ", got " + std::to_string(args.size()) + ")",
         range);
  if (store.liveCount >= maxLiveObjects)
    fail("too many live objects (the limit is " + std::to_string(maxLiveObjects) + "; " +
             limitSetting("max-objects") + "); is an object created in every discrete step?",
         range);
  if (store.objects[self_].depth >= maxObjectDepth)
    fail("objects nested more than " + std::to_string(maxObjectDepth) + " deep (" +
             limitSetting("max-object-depth") + "); does each " + ci.name + " create another one?",
         range);
  if (createDepth_ >= kMaxCreateDepth)
    fail("objects created inside private sections are nested more than " +
             std::to_string(kMaxCreateDepth) + " deep (does class " + ci.name +
             " create itself in its private section?)",
         range);
  uint32_t parent = self_;
  uint32_t obj = store.add(cls, parent, ci.fields.size());
  ensureScratch();
  // The new object is reachable by an override path when its create is a private initialiser
  // of an object that is (InitOverride).
  bool onPath = initPathOn_ && via >= 0;
  bool savedPathOn = initPathOn_;
  if (onPath) initPath_.push_back(via);
  struct PathGuard {
    Machine& m;
    bool on, saved;
    ~PathGuard() {
      if (on) m.initPath_.pop_back();
      m.initPathOn_ = saved;
    }
  } pathGuard{*this, onPath, savedPathOn};
  initPathOn_ = onPath;
  if (onPath && initOverrides)
    for (const InitOverride& o : *initOverrides)
      if (o.slot >= 0 && static_cast<size_t>(o.slot) < args.size() && o.path == initPath_)
        args[static_cast<size_t>(o.slot)] = o.value;
  for (size_t i = 0; i < args.size(); ++i)
    store.slot(obj, static_cast<int32_t>(i)) = std::move(args[i]);
  created = true;
  // Private initialisers run with self = the new object (7.5 step 6).
  uint32_t savedSelf = self_, savedBase = selfBase_, savedFrame = frame_;
  int32_t savedClass = selfClass_, savedField = curField_;
  frame_ = frame_ + m_->classes[static_cast<size_t>(selfClass_)].localCount;
  self_ = obj;
  selfBase_ = store.objects[obj].base;
  selfClass_ = cls;
  setFrameFor(cls);
  ++createDepth_;
  struct DepthGuard {
    int& d;
    ~DepthGuard() { --d; }
  } guard{createDepth_};
  if (onPath && initRecords)
    for (size_t i = 0; i < ci.paramCount; ++i)
      recordInit(static_cast<int32_t>(i), store.slot(obj, static_cast<int32_t>(i)), range);
  for (const auto& [slot, node] : ci.inits) {
    curField_ = slot;
    Value v = runInit(slot, node);
    store.slot(obj, slot) = std::move(v);
  }
  self_ = savedSelf;
  selfBase_ = store.objects[savedSelf].base;
  frame_ = savedFrame;
  selfClass_ = savedClass;
  curField_ = savedField;
  (void)savedBase;
  return Value::object(obj);
}

// --- expressions ---------------------------------------------------------------------------

Value Machine::evalBinary(const Node& n) {
  Value a = eval(n.a);
  Value b = eval(n.b);
  auto op = static_cast<BinOp>(n.aux);
  if (a.isDouble() && b.isDouble()) {
    double x = a.asDouble(), y = b.asDouble();
    if (guards && n.guardAtom >= 0) guards->push_back({self_, n.guardAtom, x - y});
    switch (op) {
      case BinOp::Add:
        return Value::real(x + y);
      case BinOp::Sub:
        return Value::real(x - y);
      case BinOp::Mul:
        return Value::real(x * y);
      case BinOp::Div:
        return Value::real(x / y);
      case BinOp::Lt:
        return Value::boolean(x < y);
      case BinOp::Gt:
        return Value::boolean(x > y);
      case BinOp::Le:
        return Value::boolean(x <= y);
      case BinOp::Ge:
        return Value::boolean(x >= y);
      default:
        break;
    }
  } else if (guards && n.guardAtom >= 0 && a.isNumber() && b.isNumber()) {
    guards->push_back({self_, n.guardAtom, a.asDouble() - b.asDouble()});
  }
  try {
    return binaryOp(op, a, b, m_->rules);
  } catch (EvalError& e) {
    fail(e.what(), n.range);
  }
}

namespace {
inline bool toNum(const Value& v, Machine::Num& out) {
  if (v.isDouble()) {
    out.d = v.asDouble();
    out.isInt = false;
    return true;
  }
  if (v.isInt()) {
    out.i = v.asInt();
    out.d = static_cast<double>(out.i);
    out.isInt = true;
    return true;
  }
  return false;
}
inline int32_t wrap(int64_t x) {
  return static_cast<int32_t>(static_cast<uint32_t>(static_cast<uint64_t>(x)));
}
// Number op number, as builtins.cpp's arith / scalarDouble (int32 wrap-around for + - *).
inline bool arithNum(BinOp op, const Machine::Num& a, const Machine::Num& b, Machine::Num& out) {
  if (a.isInt && b.isInt && (op == BinOp::Add || op == BinOp::Sub || op == BinOp::Mul)) {
    int64_t x = a.i, y = b.i;
    out.i = wrap(op == BinOp::Add ? x + y : op == BinOp::Sub ? x - y : x * y);
    out.d = out.i;
    out.isInt = true;
    return true;
  }
  out.isInt = false;
  switch (op) {
    case BinOp::Add:
      out.d = a.d + b.d;
      return true;
    case BinOp::Sub:
      out.d = a.d - b.d;
      return true;
    case BinOp::Mul:
      out.d = a.d * b.d;
      return true;
    case BinOp::Div:
      out.d = a.d / b.d;
      return true;
    case BinOp::Pow:  // x*x is the correctly rounded square
      out.d = b.d == 2.0 ? a.d * a.d : std::pow(a.d, b.d);
      return true;
    default:
      return false;
  }
}
}  // namespace

// Leaves inline, anything else through evalNum: saves a call per operand in the hot loops.
#define ACUMEN_NUM_OPERAND(idx, dst)                                                       \
  do {                                                                                     \
    const Node& ln = m_->nodes[static_cast<size_t>(idx)];                                  \
    if (ln.op == NodeOp::SelfSlot) {                                                       \
      if (!toNum(store.slots[selfBase_ + static_cast<uint32_t>(ln.a)], dst)) return false; \
    } else if (ln.op == NodeOp::Const) {                                                   \
      if (!toNum(m_->constants[static_cast<size_t>(ln.a)], dst)) return false;             \
    } else if (!evalNumRoot(idx, dst)) {                                                   \
      return false;                                                                        \
    }                                                                                      \
  } while (0)

// The hottest condition shape, an order comparison of two leaves (fields of self, constants)
// holding numbers, without a guard recorder: evaluated here without a call. Anything else
// goes to evalCond.
inline bool Machine::condFast(int32_t ni, bool& out) {
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  if (n.op == NodeOp::Binary && !guards) {
    const Node& ln = m_->nodes[static_cast<size_t>(n.a)];
    const Node& rn = m_->nodes[static_cast<size_t>(n.b)];
    const Value* a = ln.op == NodeOp::SelfSlot
                         ? &store.slots[selfBase_ + static_cast<uint32_t>(ln.a)]
                     : ln.op == NodeOp::Const ? &m_->constants[static_cast<size_t>(ln.a)]
                                              : nullptr;
    const Value* b = rn.op == NodeOp::SelfSlot
                         ? &store.slots[selfBase_ + static_cast<uint32_t>(rn.a)]
                     : rn.op == NodeOp::Const ? &m_->constants[static_cast<size_t>(rn.a)]
                                              : nullptr;
    if (a && b && a->isNumber() && b->isNumber()) {
      double x = a->asDouble(), y = b->asDouble();  // int32 values are exact in double
      switch (static_cast<BinOp>(n.aux)) {
        case BinOp::Lt:
          out = x < y;
          return true;
        case BinOp::Gt:
          out = x > y;
          return true;
        case BinOp::Le:
          out = x <= y;
          return true;
        case BinOp::Ge:
          out = x >= y;
          return true;
        default:
          break;
      }
    }
  }
  return evalCond(ni, out);
}

bool Machine::evalCond(int32_t ni, bool& out) {
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  switch (n.op) {
    case NodeOp::Const: {
      const Value& v = m_->constants[static_cast<size_t>(n.a)];
      if (!v.isBool()) return false;
      out = v.asBool();
      return true;
    }
    case NodeOp::SelfSlot: {
      const Value& v = store.slots[selfBase_ + static_cast<uint32_t>(n.a)];
      if (!v.isBool()) return false;
      out = v.asBool();
      return true;
    }
    case NodeOp::Local: {
      const Value& v = locals_[frame_ + static_cast<uint32_t>(n.a)];
      if (!v.isBool()) return false;
      out = v.asBool();
      return true;
    }
    case NodeOp::And:
    case NodeOp::Or: {
      if (!(n.flags & kNodeCond)) return false;
      size_t mark = guards ? guards->size() : 0;
      bool a;
      if (!condFast(n.a, a)) return false;
      if (a == (n.op == NodeOp::Or)) {
        out = a;
        return true;
      }
      if (!condFast(n.b, out)) {
        if (guards) guards->resize(mark);
        return false;
      }
      return true;
    }
    case NodeOp::Call:
      if (!(n.flags & kNodeCond)) return false;
      if (!evalCond(m_->argPool[n.argBegin], out)) return false;
      out = !out;
      return true;
    case NodeOp::Binary: {
      if (!(n.flags & kNodeCond)) return false;
      size_t mark = guards ? guards->size() : 0;
      Num a, b;
      bool okA = false, okB = false;
      [&] {
        ACUMEN_NUM_OPERAND(n.a, a);
        okA = true;
        ACUMEN_NUM_OPERAND(n.b, b);
        okB = true;
        return true;
      }();
      if (!okA || !okB) {
        if (guards) guards->resize(mark);
        return false;
      }
      auto op = static_cast<BinOp>(n.aux);
      if (guards && n.guardAtom >= 0) guards->push_back({self_, n.guardAtom, a.d - b.d});
      switch (op) {  // int32 values are exact in double, so order comparisons need no int case
        case BinOp::Lt:
          out = a.d < b.d;
          return true;
        case BinOp::Gt:
          out = a.d > b.d;
          return true;
        case BinOp::Le:
          out = a.d <= b.d;
          return true;
        case BinOp::Ge:
          out = a.d >= b.d;
          return true;
        case BinOp::Eq:
          out = a.isInt == b.isInt && (a.isInt ? a.i == b.i : a.d == b.d);
          return true;
        case BinOp::Neq:
          out = !(a.isInt == b.isInt && (a.isInt ? a.i == b.i : a.d == b.d));
          return true;
        default:
          return false;
      }
    }
    default:
      return false;
  }
}

Value Machine::eval(int32_t ni) {
  if (bindingsOn) [[unlikely]]
    return evalGeneric(ni);  // reads of bound fields substitute (vm_collect.cpp)
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  switch (n.op) {
    case NodeOp::Const:
      return m_->constants[static_cast<size_t>(n.a)];
    case NodeOp::SelfSlot:
      return store.slots[selfBase_ + static_cast<uint32_t>(n.a)];
    default:
      break;
  }
  if (n.op == NodeOp::FieldDyn || n.op == NodeOp::Local) return evalGeneric(ni);
  if (n.flags & kNodeNumeric) {
    Num r;
    if (evalNumRoot(ni, r)) return r.isInt ? Value::integer(r.i) : Value::real(r.d);
  } else if (n.flags & kNodeCond) {
    bool b;
    if (evalCond(ni, b)) return Value::boolean(b);
  }
  if (n.flags & kNodeVec) {
    Num r;
    NumVec v;
    int k = evalAny(ni, r, v);
    if (k == 1) return r.isInt ? Value::integer(r.i) : Value::real(r.d);
    if (k == 2) {
      ValueVec out(v.n);
      for (uint32_t i = 0; i < v.n; ++i)
        out[i] = v.e[i].isInt ? Value::integer(v.e[i].i) : Value::real(v.e[i].d);
      return Value::vector(std::move(out));
    }
  }
  return evalGeneric(ni);
}

// --- straight-line numeric code -------------------------------------------------------------

namespace {
enum FlatCode : uint8_t {
  kFLoadSlot,
  kFLoadField,
  kFAdd,
  kFSub,
  kFMul,
  kFDiv,
  kFPow,
  kFNeg,
  kFCall1,
  kFAbs,
  kFAtan2
};
}

bool Machine::evalNumRoot(int32_t ni, Num& out) {
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  if (n.op == NodeOp::Const) return toNum(m_->constants[static_cast<size_t>(n.a)], out);
  if (n.op == NodeOp::SelfSlot)
    return toNum(store.slots[selfBase_ + static_cast<uint32_t>(n.a)], out);
  if (guards) return evalNum(ni, out);  // guard atoms are recorded by the tree walk only
  if (flatOf_.size() != m_->nodes.size()) flatOf_.assign(m_->nodes.size(), -2);
  int32_t p = flatOf_[static_cast<size_t>(ni)];
  if (p == -2) p = flatOf_[static_cast<size_t>(ni)] = flatCompile(ni);
  if (p >= 0) {
    double d;
    if (flatRun(p, d)) {
      out.d = d;
      out.isInt = false;
      return true;
    }
  }
  return evalNum(ni, out);
}

int32_t Machine::flatCompile(int32_t ni) {
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  if (n.op != NodeOp::Binary && n.op != NodeOp::Neg && n.op != NodeOp::Call) return -1;
  if (!(n.flags & kNodeNumeric)) return -1;
  size_t codeMark = flatCode_.size(), regMark = flatRegs_.size();
  FlatProg prog;
  prog.begin = static_cast<uint32_t>(codeMark);
  bool isInt = false;
  Num c;
  int32_t r = flatEmit(ni, isInt, c);
  if (r < 0 || isInt || flatCode_.size() == codeMark) {  // integer result, or nothing to run
    flatCode_.resize(codeMark);
    flatRegs_.resize(regMark);
    return -1;
  }
  prog.end = static_cast<uint32_t>(flatCode_.size());
  prog.result = static_cast<uint32_t>(r);
  flatProgs_.push_back(prog);
  return static_cast<int32_t>(flatProgs_.size() - 1);
}

// Returns the register holding the node's value (constants: preloaded registers), or -1.
// Integer constants (and integer-only subtrees, folded here exactly as evalNum would compute
// them) are reported through isIntConst; every slot load is a double at run time (guarded), so
// every operation with a slot operand is a double operation, as in evalNum.
int32_t Machine::flatEmit(int32_t ni, bool& isIntConst, Num& cv) {
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  auto newReg = [&](double init) {
    flatRegs_.push_back(init);
    return static_cast<int32_t>(flatRegs_.size() - 1);
  };
  auto emit = [&](uint8_t op, uint8_t fn, int32_t a, int32_t b, int32_t x, int32_t y) {
    int32_t dst = newReg(0.0);
    flatCode_.push_back({op, fn, static_cast<uint32_t>(dst), static_cast<uint32_t>(a),
                         static_cast<uint32_t>(b), x, y});
    return dst;
  };
  isIntConst = false;
  switch (n.op) {
    case NodeOp::Const: {
      if (!toNum(m_->constants[static_cast<size_t>(n.a)], cv)) return -1;
      isIntConst = cv.isInt;
      return newReg(cv.d);
    }
    case NodeOp::SelfSlot:
      return emit(kFLoadSlot, 0, 0, 0, n.a, 0);
    case NodeOp::FieldDyn: {
      const Node& o = m_->nodes[static_cast<size_t>(n.b)];
      if (o.op != NodeOp::SelfSlot) return -1;
      return emit(kFLoadField, 0, 0, 0, o.a, n.a);
    }
    case NodeOp::Neg: {
      if (!(n.flags & kNodeNumeric)) return -1;
      bool ai;
      Num ac;
      int32_t a = flatEmit(n.a, ai, ac);
      if (a < 0) return -1;
      if (ai) {  // an integer constant: fold
        cv.i = wrap(-static_cast<int64_t>(ac.i));
        cv.d = cv.i;
        cv.isInt = isIntConst = true;
        return newReg(cv.d);
      }
      return emit(kFNeg, 0, a, 0, 0, 0);
    }
    case NodeOp::Binary: {
      if (!(n.flags & kNodeNumeric)) return -1;
      auto op = static_cast<BinOp>(n.aux);
      bool ai, bi;
      Num ac, bc;
      int32_t a = flatEmit(n.a, ai, ac);
      if (a < 0) return -1;
      int32_t b = flatEmit(n.b, bi, bc);
      if (b < 0) return -1;
      if (ai && bi) {  // integer constants: fold with evalNum's arithmetic
        if (!arithNum(op, ac, bc, cv)) return -1;
        isIntConst = cv.isInt;
        return newReg(cv.d);
      }
      uint8_t code;
      switch (op) {
        case BinOp::Add:
          code = kFAdd;
          break;
        case BinOp::Sub:
          code = kFSub;
          break;
        case BinOp::Mul:
          code = kFMul;
          break;
        case BinOp::Div:
          code = kFDiv;
          break;
        case BinOp::Pow:
          code = kFPow;
          break;
        default:
          return -1;
      }
      return emit(code, 0, a, b, 0, 0);
    }
    case NodeOp::Call: {
      if (!(n.flags & kNodeNumeric)) return -1;
      auto f = static_cast<Builtin>(n.aux);
      if (f == Builtin::Dot) return -1;
      bool ai;
      Num ac;
      int32_t a = flatEmit(m_->argPool[n.argBegin], ai, ac);
      if (a < 0 || ai) return -1;  // integer arguments: leave to evalNum
      if (f == Builtin::Atan2) {
        bool bi;
        Num bc;
        int32_t b = flatEmit(m_->argPool[n.argBegin + 1], bi, bc);
        if (b < 0 || bi) return -1;
        return emit(kFAtan2, 0, a, b, 0, 0);
      }
      if (n.argCount != 1) return -1;
      if (f == Builtin::Abs) return emit(kFAbs, 0, a, 0, 0, 0);
      return emit(kFCall1, static_cast<uint8_t>(f), a, 0, 0, 0);
    }
    default:
      return -1;
  }
}

bool Machine::flatRun(int32_t pi, double& out) {
  const FlatProg& p = flatProgs_[static_cast<size_t>(pi)];
  double* R = flatRegs_.data();
  const Value* S = store.slots.data() + selfBase_;
  for (uint32_t k = p.begin; k < p.end; ++k) {
    const FlatOp& o = flatCode_[k];
    switch (o.op) {
      case kFLoadSlot: {
        const Value& v = S[o.x];
        if (!v.isDouble()) return false;
        R[o.dst] = v.asDouble();
        break;
      }
      case kFLoadField: {  // the access rules of 7.7 hold, else the tree walk reports them
        const Value& ref = S[o.x];
        if (!ref.isObject()) return false;
        uint32_t obj = ref.objectIndex();
        if (obj >= store.objects.size()) return false;
        const ObjectRec& r = store.objects[obj];
        if (!r.alive || (obj != self_ && r.parent != self_)) return false;
        int32_t slot = m_->classes[static_cast<size_t>(r.cls)].slotByName[static_cast<size_t>(o.y)];
        if (slot < 0) return false;
        const Value& v = store.slots[r.base + static_cast<uint32_t>(slot)];
        if (!v.isDouble()) return false;
        R[o.dst] = v.asDouble();
        break;
      }
      case kFAdd:
        R[o.dst] = R[o.a] + R[o.b];
        break;
      case kFSub:
        R[o.dst] = R[o.a] - R[o.b];
        break;
      case kFMul:
        R[o.dst] = R[o.a] * R[o.b];
        break;
      case kFDiv:
        R[o.dst] = R[o.a] / R[o.b];
        break;
      case kFPow:  // x*x is the correctly rounded square
        R[o.dst] = R[o.b] == 2.0 ? R[o.a] * R[o.a] : std::pow(R[o.a], R[o.b]);
        break;
      case kFNeg:
        R[o.dst] = -R[o.a];
        break;
      case kFAbs:
        R[o.dst] = std::fabs(R[o.a]);
        break;
      case kFAtan2:
        R[o.dst] = std::atan2(R[o.a], R[o.b]);
        break;
      default:
        R[o.dst] = mathDouble(static_cast<Builtin>(o.fn), R[o.a]);
        break;
    }
  }
  out = R[p.result];
  return true;
}

const Value& Machine::fieldRef(const Value& o, int32_t name, const Node& n, Value& tmp) {
  if (o.isObject()) {
    uint32_t obj = o.objectIndex();
    if (obj < store.objects.size() && store.objects[obj].alive &&
        (obj == self_ || store.objects[obj].parent == self_)) {
      const ObjectRec& r = store.objects[obj];
      int32_t slot = m_->classes[static_cast<size_t>(r.cls)].slotByName[static_cast<size_t>(name)];
      if (slot >= 0) return store.slots[r.base + static_cast<uint32_t>(slot)];
    }
  }
  tmp = readField(o, name, n);
  return tmp;
}

bool Machine::leafAny(const Value& x, Num& s, NumVec& v, int& kind) {
  if (toNum(x, s)) {
    kind = 1;
    return true;
  }
  if (!x.isVector()) return false;
  const ValueVec& es = x.elems();
  if (es.size() > kVecMax) return false;
  v.n = static_cast<uint32_t>(es.size());
  for (uint32_t i = 0; i < v.n; ++i)
    if (!toNum(es[i], v.e[i])) return false;
  kind = 2;
  return true;
}

// Mirrors evalGeneric + builtins.cpp (negate, arith, vectorOp, the Vector node) for numbers
// and numeric vectors: vector results are doubles, except a vector literal's elements, which
// keep their kinds. Returns 0 without side effects when anything else turns up.
int Machine::evalAny(int32_t ni, Num& s, NumVec& v) {
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  int kind = 0;
  switch (n.op) {
    case NodeOp::Const:
      return leafAny(m_->constants[static_cast<size_t>(n.a)], s, v, kind) ? kind : 0;
    case NodeOp::SelfSlot:
      return leafAny(store.slots[selfBase_ + static_cast<uint32_t>(n.a)], s, v, kind) ? kind : 0;
    case NodeOp::Local:
      return leafAny(locals_[frame_ + static_cast<uint32_t>(n.a)], s, v, kind) ? kind : 0;
    case NodeOp::FieldDyn: {
      Value o = eval(n.b);
      Value tmp;
      return leafAny(fieldRef(o, n.a, n, tmp), s, v, kind) ? kind : 0;
    }
    case NodeOp::Vector: {
      if (!(n.flags & kNodeVec) || n.argCount > kVecMax) return 0;
      v.n = n.argCount;
      for (uint32_t i = 0; i < n.argCount; ++i)
        if (!evalNum(m_->argPool[n.argBegin + i], v.e[i])) return 0;
      return 2;
    }
    case NodeOp::Neg: {
      if (!(n.flags & (kNodeVec | kNodeNumeric))) return 0;
      kind = evalAny(n.a, s, v);
      if (kind == 1) {
        if (s.isInt) {
          s.i = wrap(-static_cast<int64_t>(s.i));
          s.d = s.i;
        } else {
          s.d = -s.d;
        }
      } else if (kind == 2) {
        for (uint32_t i = 0; i < v.n; ++i) v.e[i] = {-v.e[i].d, 0, false};
      }
      return kind;
    }
    case NodeOp::Binary: {
      if (!(n.flags & kNodeVec)) return (n.flags & kNodeNumeric) && evalNum(ni, s) ? 1 : 0;
      auto op = static_cast<BinOp>(n.aux);
      Num sa, sb;
      NumVec va, vb;
      int ka = evalAny(n.a, sa, va);
      if (ka == 0) return 0;
      int kb = evalAny(n.b, sb, vb);
      if (kb == 0) return 0;
      if (ka == 1 && kb == 1) return arithNum(op, sa, sb, s) ? 1 : 0;
      auto f = [op](double x, double y) {
        switch (op) {
          case BinOp::Add:
            return x + y;
          case BinOp::Sub:
            return x - y;
          case BinOp::Mul:
            return x * y;
          default:
            return x / y;
        }
      };
      if (ka == 2 && kb == 2) {  // only + and - are defined vector-vector
        if (op != BinOp::Add && op != BinOp::Sub) return 0;
        v.n = std::min(va.n, vb.n);
        for (uint32_t i = 0; i < v.n; ++i) v.e[i] = {f(va.e[i].d, vb.e[i].d), 0, false};
        return 2;
      }
      if (op != BinOp::Add && op != BinOp::Sub && op != BinOp::Mul && op != BinOp::Div) return 0;
      if (ka == 2) {
        v.n = va.n;
        for (uint32_t i = 0; i < v.n; ++i) v.e[i] = {f(va.e[i].d, sb.d), 0, false};
      } else {
        v.n = vb.n;
        for (uint32_t i = 0; i < v.n; ++i) v.e[i] = {f(sa.d, vb.e[i].d), 0, false};
      }
      return 2;
    }
    default:
      return (n.flags & kNodeNumeric) && evalNum(ni, s) ? 1 : 0;
  }
}

bool Machine::evalNum(int32_t ni, Num& out) {
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  switch (n.op) {
    case NodeOp::Const:
      return toNum(m_->constants[static_cast<size_t>(n.a)], out);
    case NodeOp::SelfSlot:
      return toNum(store.slots[selfBase_ + static_cast<uint32_t>(n.a)], out);
    case NodeOp::Local:
      return toNum(locals_[frame_ + static_cast<uint32_t>(n.a)], out);
    case NodeOp::FieldDyn: {
      Value o = eval(n.b);
      return toNum(readField(o, n.a, n), out);
    }
    case NodeOp::Neg:
      if (!(n.flags & kNodeNumeric) || !evalNum(n.a, out)) return false;
      if (out.isInt) {
        out.i = wrap(-static_cast<int64_t>(out.i));
        out.d = out.i;
      } else {
        out.d = -out.d;
      }
      return true;
    case NodeOp::Binary: {
      if (!(n.flags & kNodeNumeric)) return false;
      Num a, b;
      ACUMEN_NUM_OPERAND(n.a, a);
      ACUMEN_NUM_OPERAND(n.b, b);
      return arithNum(static_cast<BinOp>(n.aux), a, b, out);
    }
    case NodeOp::Call: {
      if (!(n.flags & kNodeNumeric)) return false;
      auto f = static_cast<Builtin>(n.aux);
      if (f == Builtin::Dot) {  // as builtins.cpp: s = 0.0; s = s + u_i * v_i
        Num s1, s2;
        NumVec u, v;
        if (evalAny(m_->argPool[n.argBegin], s1, u) != 2) return false;
        if (evalAny(m_->argPool[n.argBegin + 1], s2, v) != 2) return false;
        double acc = 0.0;
        for (uint32_t i = 0; i < std::min(u.n, v.n); ++i) acc = acc + u.e[i].d * v.e[i].d;
        out.d = acc;
        out.isInt = false;
        return true;
      }
      Num a;
      if (!evalNum(m_->argPool[n.argBegin], a)) return false;
      if (f == Builtin::Atan2) {
        Num b;
        if (!evalNum(m_->argPool[n.argBegin + 1], b)) return false;
        out.d = std::atan2(a.d, b.d);
        out.isInt = false;
        return true;
      }
      if (f == Builtin::Abs) {
        if (a.isInt) {
          out.i = a.i < 0 ? wrap(-static_cast<int64_t>(a.i)) : a.i;
          out.d = out.i;
          out.isInt = true;
          return true;
        }
        out.d = std::fabs(a.d);
        out.isInt = false;
        return true;
      }
      out.d = mathDouble(f, a.d);
      out.isInt = false;
      return true;
    }
    default:
      return false;
  }
}

Value Machine::evalGeneric(int32_t ni) {
  const Node& n = m_->nodes[static_cast<size_t>(ni)];
  switch (n.op) {
    case NodeOp::Const:
      return m_->constants[static_cast<size_t>(n.a)];
    case NodeOp::SelfSlot:
      if (bindingsOn) return readBound(self_, n.a);
      return store.slots[selfBase_ + static_cast<uint32_t>(n.a)];
    case NodeOp::Self:
      return Value::object(self_);
    case NodeOp::Local:
      return locals_[frame_ + static_cast<uint32_t>(n.a)];
    case NodeOp::FieldDyn: {
      Value o = eval(n.b);
      return readField(o, n.a, n);
    }
    case NodeOp::Binary:
      return evalBinary(n);
    case NodeOp::And:
    case NodeOp::Or: {
      Value a = eval(n.a);
      if (!a.isBool())
        fail("operand of " + std::string(n.op == NodeOp::And ? "&&" : "||") +
                 " is not a boolean: " + shortText(a, store),
             m_->nodes[static_cast<size_t>(n.a)].range);
      if (a.asBool() == (n.op == NodeOp::Or)) return a;
      Value b = eval(n.b);
      if (!b.isBool())  // FIX-8
        fail("operand of " + std::string(n.op == NodeOp::And ? "&&" : "||") +
                 " is not a boolean: " + shortText(b, store),
             m_->nodes[static_cast<size_t>(n.b)].range);
      return b;
    }
    case NodeOp::Neg: {
      Value a = eval(n.a);
      if (a.isDouble()) return Value::real(-a.asDouble());
      try {
        return negate(a, m_->rules);
      } catch (EvalError& e) {
        fail(e.what(), n.range);
      }
    }
    case NodeOp::Call: {
      auto f = static_cast<Builtin>(n.aux);
      if (n.argCount == 1) {
        Value a = eval(m_->argPool[n.argBegin]);
        if (a.isDouble() && f == Builtin::Sqrt) return Value::real(std::sqrt(a.asDouble()));
        try {
          if (f == Builtin::Print && printSink)
            printSink(printText(&a, 1, [&](uint32_t o) { return store.idText(o); }));
          return callBuiltin(f, &a, 1);
        } catch (EvalError& e) {
          fail(e.what(), n.range);
        }
      }
      Value args[4];
      ValueVec more;
      Value* p = args;
      if (n.argCount > 4) {
        more.resize(n.argCount);
        p = more.data();
      }
      for (uint32_t i = 0; i < n.argCount; ++i) p[i] = eval(m_->argPool[n.argBegin + i]);
      try {
        Value r = callBuiltin(f, p, n.argCount);
        if (f == Builtin::Print && printSink)
          printSink(printText(p, n.argCount, [&](uint32_t o) { return store.idText(o); }));
        return r;
      } catch (EvalError& e) {
        fail(e.what(), n.range);
      }
    }
    case NodeOp::Index: {
      Value v = eval(n.a);
      if (m_->rules == OpRules::Acumen2015) {  // m(rows, cols) slices (DIALECT-2015 2.7)
        ValueVec ks(n.argCount);
        for (uint32_t i = 0; i < n.argCount; ++i) ks[i] = eval(m_->argPool[n.argBegin + i]);
        try {
          return indexPath(v, ks.data(), ks.size());
        } catch (EvalError& e) {
          fail(e.what(), n.range);
        }
      }
      for (uint32_t i = 0; i < n.argCount; ++i) {
        Value k = eval(m_->argPool[n.argBegin + i]);
        try {
          v = indexValue(v, k);
        } catch (EvalError& e) {
          fail(e.what(), n.range);
        }
      }
      return v;
    }
    case NodeOp::Vector: {
      ValueVec v;
      v.reserve(n.argCount);
      for (uint32_t i = 0; i < n.argCount; ++i) v.push_back(eval(m_->argPool[n.argBegin + i]));
      checkVectorSize(v, n.range);
      return Value::vector(std::move(v));
    }
    case NodeOp::Range: {
      Value a = eval(n.a);
      Value s;
      if (n.c >= 0) s = eval(n.c);
      Value b = eval(n.b);
      try {
        return rangeValue(a, n.c >= 0 ? &s : nullptr, b);
      } catch (EvalError& e) {
        fail(e.what(), n.range);
      }
    }
    case NodeOp::Sum: {
      Value coll = eval(n.b);
      if (!coll.isVector() && !coll.isList())
        fail(shortText(coll, store) + " is neither a vector nor a list",
             m_->nodes[static_cast<size_t>(n.b)].range);
      Value acc = Value::real(0.0);
      uint32_t slot = frame_ + static_cast<uint32_t>(n.d);
      for (size_t i = 0; i < coll.size(); ++i) {
        locals_[slot] = coll.elems()[i];
        if (n.c >= 0) {
          Value g = eval(n.c);
          if (!g.isBool())
            fail("condition is not a boolean: " + shortText(g, store),
                 m_->nodes[static_cast<size_t>(n.c)].range);
          if (!g.asBool()) continue;
        }
        Value t = eval(n.a);
        if (acc.isDouble() && t.isDouble()) {
          acc = Value::real(acc.asDouble() + t.asDouble());
          continue;
        }
        try {
          acc = binaryOp(BinOp::Add, acc, t, m_->rules);
        } catch (EvalError& e) {
          fail(e.what(), n.range);
        }
      }
      return acc;
    }
    case NodeOp::Let: {
      // All right sides first, in the outer scope; then bind.
      Value small[4];
      ValueVec big;
      Value* vals = small;
      if (n.argCount > 4) {
        big.resize(n.argCount);
        vals = big.data();
      }
      for (uint32_t i = 0; i < n.argCount; ++i) vals[i] = eval(m_->argPool[n.argBegin + i]);
      for (uint32_t i = 0; i < n.argCount; ++i)
        locals_[frame_ + static_cast<uint32_t>(n.d) + i] = std::move(vals[i]);
      return eval(n.a);
    }
    case NodeOp::Create:
      return createObject(n);
    case NodeOp::HasField: {  // HEAD: the object's map has the name (fields and bookkeeping)
      Value o = eval(n.b);
      if (!o.isObject()) fail(shortText(o, store) + " is not an object", n.range);
      uint32_t obj = o.objectIndex();
      const ObjectRec& r = store.objects[obj];
      int32_t slot = m_->classes[static_cast<size_t>(r.cls)].slotByName[static_cast<size_t>(n.a)];
      const std::string& f = m_->nameStrings[static_cast<size_t>(n.a)];
      return Value::boolean(slot >= 0 || slot == kSlotClassName || slot == kSlotParent ||
                            f == "type" || f == "seed1" || f == "seed2" || f == "nextChild");
    }
  }
  return Value();
}

}  // namespace acumen
