#include "core/scene/frames.h"

namespace acumen::scene {

namespace {

// Every statement assigning `slot` (discrete or continuous), searching nested bodies.
template <class Out>
void findAssignments(const std::vector<CStmt>& body, int32_t slot, Out& out) {
  forEachStmt(body, [&](const CStmt& s) {
    if ((s.op == StmtOp::AssignSelf || s.op == StmtOp::CreateAssign) && s.slot == slot)
      out.push_back({s.range, s.expr});
  });
}

int32_t slotOf(const CompiledModel& m, const ClassInfo& c, const char* field) {
  const int32_t id = m.nameId(Name{field, 0});
  if (id < 0) return kNoSlot;
  return c.slotByName[static_cast<size_t>(id)];
}

template <class Out>
void assignmentsFor(const CompiledModel& m, const ClassInfo& c, const char* field, Out& out) {
  const int32_t slot = slotOf(m, c, field);
  if (slot < 0) return;
  findAssignments(c.body, slot, out);
  if (out.empty() && static_cast<size_t>(slot) < c.fieldRanges.size())
    out.push_back({c.fieldRanges[slot], -1});
}

// How well a right-hand side's literal form fits a value: vector literals of the value's
// length, with a first element of the same form.
int fit(const CompiledModel& m, int32_t expr, const Value& v) {
  if (expr < 0 || static_cast<size_t>(expr) >= m.nodes.size()) return 0;
  const Node& n = m.nodes[expr];
  if (n.op != NodeOp::Vector) return 0;
  if (!v.isVector()) return -1;
  int score = v.size() == n.argCount ? 2 : -1;
  if (n.argCount > 0 && v.size() > 0 && n.argBegin < m.argPool.size() &&
      static_cast<size_t>(m.argPool[n.argBegin]) < m.nodes.size()) {
    const Node& first = m.nodes[m.argPool[n.argBegin]];
    const Value& e = v.elems()[0];
    if ((first.op == NodeOp::Vector) == e.isVector()) ++score;
    if (first.op == NodeOp::Vector && e.isVector() && e.size() == first.argCount) ++score;
  }
  return score;
}

}  // namespace

FrameBuilder::FrameBuilder(const CompiledModel& model, std::string objDirectory)
    : model_(model), objDirectory_(std::move(objDirectory)) {
  ranges_.reserve(model.classes.size());
  for (const ClassInfo& c : model.classes) {
    ClassRanges r;
    assignmentsFor(model, c, "_3D", r.shape);
    assignmentsFor(model, c, "_3DView", r.view);
    ranges_.push_back(std::move(r));
    // As a row is drawn: the simulator has no shapes, only Main's `_3DView` is the camera.
    const bool main = static_cast<int32_t>(ranges_.size() - 1) == model.mainClass;
    shapeSlot_.push_back(c.isSimulator ? kNoSlot : slotOf(model, c, "_3D"));
    viewSlot_.push_back(main ? slotOf(model, c, "_3DView") : kNoSlot);
  }
  ctx_.objDirectory = objDirectory_;
}

SourceRange FrameBuilder::assignmentRange(int classIndex, bool view) const {
  if (classIndex < 0 || static_cast<size_t>(classIndex) >= ranges_.size()) return {};
  const std::vector<Assignment>& as = view ? ranges_[classIndex].view : ranges_[classIndex].shape;
  return as.empty() ? SourceRange{} : as.front().range;
}

SourceRange FrameBuilder::bestRange(const std::vector<Assignment>& as, const Value& v) const {
  if (as.empty()) return {};
  const Assignment* best = &as.front();
  int bestFit = fit(model_, best->expr, v);
  for (const Assignment& a : as) {
    const int f = fit(model_, a.expr, v);
    if (f > bestFit) best = &a, bestFit = f;
  }
  return best->range;
}

bool FrameBuilder::one(const Value& v, uint32_t storeIndex, const IdText& id, int ci, double time,
                       Scene& out, Diagnostic& diag) {
  ctx_.time = time;
  ctx_.range = assignmentRange(ci, false);
  ctx_.objectName.clear();
  if (appendShapes(v, storeIndex, ctx_, out.shapes, diag)) return true;
  // Invalid: again with the object's name for the message (the valid path formats nothing).
  const std::string cls = ci >= 0 ? model_.classes[static_cast<size_t>(ci)].name : "?";
  ctx_.objectName = "object " + id() + " : " + cls;
  appendShapes(v, storeIndex, ctx_, out.shapes, diag);
  if (ci >= 0 && static_cast<size_t>(ci) < ranges_.size())
    diag.range = bestRange(ranges_[ci].shape, v);
  return false;
}

bool FrameBuilder::view(const Value& v, const IdText& id, double time, Scene& out,
                        Diagnostic& diag) {
  ctx_.time = time;
  ctx_.range = assignmentRange(model_.mainClass, true);
  ctx_.objectName.clear();
  if (parseView(v, ctx_, out.camera, diag)) return true;
  ctx_.objectName = "object " + id() + " : Main";
  parseView(v, ctx_, out.camera, diag);
  if (model_.mainClass >= 0 && static_cast<size_t>(model_.mainClass) < ranges_.size())
    diag.range = bestRange(ranges_[model_.mainClass].view, v);
  return false;
}

bool FrameBuilder::build(const sim::RowView& row, Scene& out, Diagnostic& diag) {
  const bool axes = out.showAxes;
  out.clear();
  out.showAxes = axes;
  out.time = row.time();
  const Store& st = row.store();
  for (size_t i = 0; i < row.objectCount(); ++i) {
    const uint32_t o = row.objectIndex(i);
    const int32_t ci = st.objects[o].cls;
    const IdText id = [&row, o] { return row.idOf(o); };
    if (const int32_t slot = shapeSlot_[static_cast<size_t>(ci)]; slot >= 0)
      if (!one(st.slot(o, slot), o, id, ci, row.time(), out, diag)) return false;
    if (const int32_t slot = viewSlot_[static_cast<size_t>(ci)]; slot >= 0)
      if (!view(st.slot(o, slot), id, row.time(), out, diag)) return false;
  }
  return true;
}

bool FrameBuilder::check(const sim::RowView& row, Diagnostic& diag) {
  const Store& st = row.store();
  for (size_t i = 0; i < row.objectCount(); ++i) {
    const uint32_t o = row.objectIndex(i);
    const int32_t ci = st.objects[o].cls;
    const int32_t shapeSlot = shapeSlot_[static_cast<size_t>(ci)];
    const int32_t viewSlot = viewSlot_[static_cast<size_t>(ci)];
    if (shapeSlot < 0 && viewSlot < 0) continue;
    const IdText id = [&row, o] { return row.idOf(o); };
    auto changed = [o](std::vector<Value>& last, const Value& v) {
      if (last.size() <= o) last.resize(o + 1, Value::none());
      return !Value::sameBits(last[o], v);
    };
    if (shapeSlot >= 0) {
      const Value& v = st.slot(o, shapeSlot);
      if (changed(lastShape_, v)) {
        ++checkedValues_;
        scratch_.shapes.clear();
        if (!one(v, o, id, ci, row.time(), scratch_, diag)) return false;
        lastShape_[o] = v;
      }
    }
    if (viewSlot >= 0) {
      const Value& v = st.slot(o, viewSlot);
      if (changed(lastView_, v)) {
        ++checkedValues_;
        if (!view(v, id, row.time(), scratch_, diag)) return false;
        lastView_[o] = v;
      }
    }
  }
  return true;
}

bool FrameBuilder::build(const sim::Trace& trace, size_t row, Scene& out, Diagnostic& diag) {
  const bool axes = out.showAxes;
  out.clear();
  out.showAxes = axes;
  out.time = trace.time(row);
  const std::vector<sim::Trace::ObjectInfo>& objs = trace.objects();
  for (const sim::Trace::ObjectInfo& o : objs) {
    if (row < o.firstRow || row >= o.endRow || o.className == "Simulator") continue;
    if (o.column3D >= 0)
      if (const Value* v = trace.value(row, static_cast<size_t>(o.column3D)))
        if (!one(
                *v, o.storeIndex, [&o] { return o.id; }, model_.classIndex(o.className), out.time,
                out, diag))
          return false;
    if (o.column3DView >= 0 && o.className == "Main")
      if (const Value* v = trace.value(row, static_cast<size_t>(o.column3DView)))
        if (!view(
                *v, [&o] { return o.id; }, out.time, out, diag))
          return false;
  }
  return true;
}

}  // namespace acumen::scene
