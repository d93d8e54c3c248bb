// Collect mode of the interpreter, for Reference 2014 and 2015 (DIALECT-2015 3.1): the
// traversal writes nothing (Reference 2014's creations excepted); each active assignment,
// equation and ODE of the local inline expansion (2.4) is recorded with its object, resolved
// target and locals, to be evaluated by the semantics afterwards
// (core/sim/semantics_reference.cpp). Reference 2015's equations act as bindings (3.4): with
// bindingsOn, a read of a bound field evaluates its equation instead of reading the store.
#include <algorithm>

#include "core/eval/vm.h"

namespace acumen {

namespace {

[[noreturn]] void located(std::string msg, SourceRange r, uint32_t self, std::string field) {
  RuntimeError e;
  e.message = std::move(msg);
  e.range = r;
  e.object = self;
  e.field = std::move(field);
  throw Located{e};
}

// Plots a value needs (util/Canonical.scala, yieldsPlots): numbers, strings and booleans one,
// a vector or list the sum of its elements' counts; references, class names and the rest none.
int plotCount(const Value& v) {
  switch (v.kind()) {
    case ValueKind::Int:
    case ValueKind::Double:
    case ValueKind::Bool:
    case ValueKind::String:
      return 1;
    case ValueKind::Vector:
    case ValueKind::List: {
      int n = 0;
      for (const Value& e : v.elems()) n += std::max(0, plotCount(e));
      return n;
    }
    default:
      return -1;
  }
}

const char* scalaTypeName(const Value& v) {
  switch (v.kind()) {
    case ValueKind::Vector:
      return "VVector";
    case ValueKind::List:
      return "VList";
    case ValueKind::ObjRef:
    case ValueKind::None:
      return "VObjId";
    case ValueKind::ClassName:
      return "VClassName";
    case ValueKind::ResultType:
      return "VResultType";
    default:
      return "VLit";
  }
}

}  // namespace

void Machine::beginCollect() {
  beginDiscrete();
  cAssigns.clear();
  cEquations.clear();
  cOdes.clear();
  cCreates.clear();
  cSolves.clear();
  cHyps.clear();
  envPool.clear();
  bindClear();
}

uint32_t Machine::snapshotEnv() {
  uint32_t n = m_->classes[static_cast<size_t>(selfClass_)].localCount;
  uint32_t at = static_cast<uint32_t>(envPool.size());
  for (uint32_t i = 0; i < n; ++i) envPool.push_back(locals_[frame_ + i]);
  return at;
}

const std::vector<int32_t>& Machine::lowerSlots(int32_t cls, int32_t slot) {
  if (lowerSlots_.empty()) lowerSlots_.resize(m_->classes.size());
  auto& perClass = lowerSlots_[static_cast<size_t>(cls)];
  const ClassInfo& c = m_->classes[static_cast<size_t>(cls)];
  if (perClass.empty()) {
    perClass.resize(c.fields.size());
    for (size_t s = 0; s < c.fields.size(); ++s) {
      const Name& f = c.fields[s];
      for (int k = 0; k < f.primes; ++k) {
        int32_t found = kNoSlot;
        for (size_t j = 0; j < c.fields.size(); ++j)
          if (c.fields[j].id == f.id && c.fields[j].primes == k) found = static_cast<int32_t>(j);
        perClass[s].push_back(found);
      }
    }
  }
  return perClass[static_cast<size_t>(slot)];
}

// 3.1: discrete assignments in discrete steps; equations in continuous steps (2014) or every
// step (2015); the ODEs of the inline expansion (2.4) in continuous steps. Targets must be self
// or a child and must exist.
void Machine::collectAssign(const CStmt& s, Phase ph) {
  const bool discrete = s.assign == AssignKind::Discrete;
  if (discrete ? ph != Phase::Discrete : ph == Phase::Discrete && !config.collectEquationsAlways)
    return;
  uint32_t obj = self_;
  int32_t slot = s.slot;
  if (s.op == StmtOp::AssignDyn) {
    obj = evalObject(s.obj, true);
    slot = slotIn(obj, s.name);
    if (slot < 0)
      located("Variable " + m_->nameStrings[static_cast<size_t>(s.name)] + " is not declared.",
              s.targetRange, self_, m_->nameStrings[static_cast<size_t>(s.name)]);
  }
  const uint32_t env = snapshotEnv();
  const uint32_t envCount = static_cast<uint32_t>(envPool.size()) - env;
  Collected c{self_, selfClass_, obj, slot, s.expr, -1, env, envCount, s.range};
  if (discrete) {
    cAssigns.push_back(c);
    return;
  }
  if (s.assign == AssignKind::EqI) {  // written by hand: an ODE as it stands
    if (ph == Phase::Continuous) cOdes.push_back(c);
    return;
  }
  collectEquation(c, s.targetRange, ph);
}

void Machine::collectEquation(const Collected& c, SourceRange targetRange, Phase ph) {
  cEquations.push_back(c);
  if (ph != Phase::Continuous) return;
  // o.x^(n) = e: o.x^(n-1) =[i] e, then o.x^(k) =[i] o.x^(k+1) for k = 0 .. n-2.
  const int32_t cls = store.objects[c.obj].cls;
  const std::vector<int32_t>& lower = lowerSlots(cls, c.slot);
  const size_t n = lower.size();
  for (size_t k = 0; k < n; ++k) {
    if (lower[k] == kNoSlot) {
      const Name& f = m_->classes[static_cast<size_t>(cls)].fields[static_cast<size_t>(c.slot)];
      Name missing{f.id, static_cast<int>(k)};
      located("Variable " + missing.str() + " is not declared.", targetRange, self_, missing.str());
    }
  }
  if (n == 0) return;
  Collected ode = c;
  ode.slot = lower[n - 1];
  cOdes.push_back(ode);
  for (size_t k = 0; k + 1 < n; ++k) {
    ode.slot = lower[k];
    ode.expr = -1;
    ode.srcSlot = lower[k + 1];
    ode.solve = -1;
    cOdes.push_back(ode);
  }
}

// A SolveLinear (implicit, lagrange) is a set of equations, one per unknown, active where an
// equation would be: continuous steps (2014) or every step (2015). An unknown with primes
// gets the inline ODEs of 2.4 (q'' = u gives q' =[i] u, q =[i] q'), so the unknowns of a
// lagrange (the accelerations) are integrated by the step's method like any ODE.
void Machine::collectSolve(const CStmt& s, Phase ph) {
  if (ph == Phase::Discrete && !config.collectEquationsAlways) return;
  if (s.unknownSlots.empty()) return;
  const uint32_t env = snapshotEnv();
  const uint32_t envCount = static_cast<uint32_t>(envPool.size()) - env;
  const int32_t index = static_cast<int32_t>(cSolves.size());
  cSolves.push_back({&s, 0, false, {}});
  for (size_t j = 0; j < s.unknownSlots.size(); ++j) {
    Collected c{self_, selfClass_, self_, s.unknownSlots[j], -1, -1, env, envCount, s.range};
    c.solve = index;
    c.component = static_cast<uint32_t>(j);
    collectEquation(c, s.range, ph);
  }
}

double Machine::solveComponent(const Collected& c) {
  CollectedSolve& cs = cSolves[static_cast<size_t>(c.solve)];
  if (cs.epoch != solveEpoch_) {
    if (cs.busy) {
      RuntimeError e;
      e.message = "Algebraic loop detected while solving the implicit equations of (" +
                  describeObject(c.self) +
                  "): a coefficient of the system reads one of its unknowns";
      e.range = cs.stmt->range;
      e.object = c.self;
      throw e;
    }
    cs.busy = true;
    struct Unbusy {
      bool& b;
      ~Unbusy() { b = false; }
    } unbusy{cs.busy};
    cs.u.resize(cs.stmt->unknownSlots.size());
    const uint64_t at = solveEpoch_;
    solveSystem(*cs.stmt, cs.u.data());
    cs.epoch = at == solveEpoch_ ? at : 0;  // a write meanwhile: do not keep it
  }
  return cs.u[c.component];
}

// Reference 2015: the class, arguments and target are evaluated now, the object made later.
void Machine::collectCreate(const CStmt& s) {
  const Node& n = m_->nodes[static_cast<size_t>(s.expr)];
  CollectedCreate c{};
  c.parent = self_;
  c.cls = createClass(n);
  c.args = static_cast<uint32_t>(envPool.size());
  for (uint32_t i = 0; i < n.argCount; ++i) {
    Value v = eval(m_->argPool[n.argBegin + i]);
    envPool.push_back(std::move(v));
  }
  c.argCount = n.argCount;
  c.targetObj = kNoObject;
  c.targetSlot = -1;
  c.range = n.range;
  if (s.op == StmtOp::CreateAssign) {
    c.targetObj = self_;
    c.targetSlot = s.slot;
    if (s.slot < 0) {
      c.targetObj = evalObject(s.obj, true);
      c.targetSlot = slotIn(c.targetObj, s.name);
      if (c.targetSlot < 0)
        located("Variable " + m_->nameStrings[static_cast<size_t>(s.name)] + " is not declared.",
                s.targetRange, self_, m_->nameStrings[static_cast<size_t>(s.name)]);
    }
  }
  cCreates.push_back(c);
}

uint32_t Machine::performCreate(const CollectedCreate& c) {
  uint32_t savedSelf = self_;
  int32_t savedClass = selfClass_;
  uint32_t savedFrame = frame_;
  self_ = c.parent;
  selfBase_ = store.objects[c.parent].base;
  selfClass_ = store.objects[c.parent].cls;
  frame_ = frameTop_;
  ValueVec args(envPool.begin() + c.args, envPool.begin() + c.args + c.argCount);
  Value ref;
  try {
    ref = instantiate(c.cls, std::move(args), c.range);
  } catch (Located& l) {
    throw l.e;
  }
  self_ = savedSelf;
  selfBase_ = store.objects[savedSelf].base;
  selfClass_ = savedClass;
  frame_ = savedFrame;
  if (c.targetSlot >= 0) checkedWrite(c.targetObj, c.targetSlot, ref, c.range);
  return ref.objectIndex();
}

Value Machine::evalCollected(const Collected& c) {
  const uint32_t savedSelf = self_, savedBase = selfBase_, savedFrame = frame_;
  const int32_t savedClass = selfClass_, savedField = curField_;
  const uint32_t locals = m_->classes[static_cast<size_t>(c.selfClass)].localCount;
  self_ = c.self;
  selfBase_ = store.objects[c.self].base;
  selfClass_ = c.selfClass;
  frame_ = frameTop_;
  frameTop_ += locals;
  setFrameFor(c.selfClass);
  for (uint32_t i = 0; i < c.envCount; ++i) locals_[frame_ + i] = envPool[c.env + i];
  curField_ = c.obj == c.self ? c.slot : -1;
  struct Restore {
    Machine& m;
    uint32_t self, base, frame, locals;
    int32_t cls, field;
    ~Restore() {
      m.self_ = self;
      m.selfBase_ = base;
      m.frame_ = frame;
      m.frameTop_ -= locals;
      m.selfClass_ = cls;
      m.curField_ = field;
    }
  } restore{*this, savedSelf, savedBase, savedFrame, locals, savedClass, savedField};
  try {
    if (c.solve >= 0) return Value::real(solveComponent(c));
    if (c.expr >= 0) return eval(c.expr);
    if (bindingsOn) return readBound(c.obj, c.srcSlot);
    return store.slot(c.obj, c.srcSlot);
  } catch (Located& l) {
    throw l.e;
  }
}

// --- equations as bindings (3.4) ----------------------------------------------------------

void Machine::bindClear() {
  ++solveEpoch_;
  ++bindEpoch_;
  bindings_.clear();
  ensureScratch();
}

void Machine::bindEquation(uint32_t obj, int32_t slot, uint32_t equation) {
  ++solveEpoch_;
  Binding b;
  b.equation = static_cast<int32_t>(equation);
  uint32_t abs = store.objects[obj].base + static_cast<uint32_t>(slot);
  ensureScratch();
  if (bindStamp_[abs] == bindEpoch_) {
    bindings_[bindIdx_[abs]] = std::move(b);
    return;
  }
  bindStamp_[abs] = bindEpoch_;
  bindIdx_[abs] = static_cast<uint32_t>(bindings_.size());
  bindings_.push_back(std::move(b));
}

void Machine::bindValue(uint32_t obj, int32_t slot, Value v) {
  ++solveEpoch_;
  Binding b;
  b.fixed = std::move(v);
  uint32_t abs = store.objects[obj].base + static_cast<uint32_t>(slot);
  ensureScratch();
  if (bindStamp_[abs] == bindEpoch_) {
    bindings_[bindIdx_[abs]] = std::move(b);
    return;
  }
  bindStamp_[abs] = bindEpoch_;
  bindIdx_[abs] = static_cast<uint32_t>(bindings_.size());
  bindings_.push_back(std::move(b));
}

void Machine::bindNewStore() {
  ++solveEpoch_;
  for (Binding& b : bindings_) {
    b.state = 0;
    b.memo = Value();
  }
}

// A bound field's value is its equation's right side on the same store (evaluated once per
// store: the result is the same at every read); an equation that needs itself is a loop.
Value Machine::readBound(uint32_t obj, int32_t slot) {
  const uint32_t abs = store.objects[obj].base + static_cast<uint32_t>(slot);
  if (abs >= bindStamp_.size() || bindStamp_[abs] != bindEpoch_) return store.slots[abs];
  const uint32_t bi = bindIdx_[abs];
  if (bindings_[bi].equation < 0) return bindings_[bi].fixed;
  if (bindings_[bi].state == 2) return bindings_[bi].memo;
  auto describe = [&](uint32_t o, int32_t s) {
    return "(" + describeObject(o) + ")." + fieldName(o, s);
  };
  if (bindings_[bi].state == 1) {
    std::string chain;
    for (const Binding& b : bindings_)
      if (b.state == 1 && b.equation >= 0) {
        const Collected& e = cEquations[static_cast<size_t>(b.equation)];
        chain += (chain.empty() ? "" : " -> ") + describe(e.obj, e.slot);
      }
    const Collected& e = cEquations[static_cast<size_t>(bindings_[bi].equation)];
    RuntimeError err;
    err.message = "Algebraic loop detected while retrieving " + describe(obj, slot) +
                  " (equations being evaluated: " + chain + ")";
    err.range = e.range;
    err.object = e.self;
    err.field = fieldName(obj, slot);
    throw err;
  }
  bindings_[bi].state = 1;
  Value v = evalCollected(cEquations[static_cast<size_t>(bindings_[bi].equation)]);
  bindings_[bi].state = 2;
  bindings_[bi].memo = v;
  return v;
}

// --- writes --------------------------------------------------------------------------------

void Machine::checkedWrite(uint32_t obj, int32_t slot, Value v, SourceRange r) {
  ++solveEpoch_;
  Value& cur = store.slot(obj, slot);
  const ClassInfo& c = m_->classes[static_cast<size_t>(store.objects[obj].cls)];
  const std::string& id = c.fields[static_cast<size_t>(slot)].id;
  if (id != "_3D" && id != "_3DView" && id != "_plot" && id != "device" &&
      plotCount(cur) != plotCount(v)) {
    auto text = [&](const Value& x) {
      return formatValue(x, [&](uint32_t o) { return store.idText(o); });
    };
    RuntimeError e;
    e.message = "Can not change value of (" + store.idText(obj) + ":" + c.name + ")." +
                fieldName(obj, slot) + " from " + text(cur) + " of type " + scalaTypeName(cur) +
                " to " + text(v) + " of type " + scalaTypeName(v) +
                ". These values require a different number of plots.";
    e.range = r;
    e.object = obj;
    e.field = fieldName(obj, slot);
    throw e;
  }
  cur = std::move(v);
}

}  // namespace acumen
