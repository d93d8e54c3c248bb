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

bool FrameBuilder::one(const Value& v, uint32_t storeIndex, const std::string& id,
                       const std::string& cls, double time, Scene& out, Diagnostic& diag) {
  ctx_.time = time;
  const int ci = model_.classIndex(cls);
  ctx_.range = assignmentRange(ci, false);
  ctx_.objectName = "object " + id + " : " + cls;
  if (appendShapes(v, storeIndex, ctx_, out.shapes, diag)) return true;
  if (ci >= 0 && static_cast<size_t>(ci) < ranges_.size())
    diag.range = bestRange(ranges_[ci].shape, v);
  return false;
}

bool FrameBuilder::view(const Value& v, const std::string& id, double time, Scene& out,
                        Diagnostic& diag) {
  ctx_.time = time;
  ctx_.range = assignmentRange(model_.mainClass, true);
  ctx_.objectName = "object " + id + " : Main";
  if (parseView(v, ctx_, out.camera, diag)) return true;
  if (model_.mainClass >= 0 && static_cast<size_t>(model_.mainClass) < ranges_.size())
    diag.range = bestRange(ranges_[model_.mainClass].view, v);
  return false;
}

bool FrameBuilder::build(const sim::RowView& row, Scene& out, Diagnostic& diag) {
  const bool axes = out.showAxes;
  out.clear();
  out.showAxes = axes;
  out.time = row.time();
  for (size_t i = 0; i < row.objectCount(); ++i) {
    const std::string& cls = row.className(i);
    if (cls == "Simulator") continue;
    if (const Value* v = row.field(i, "_3D"))
      if (!one(*v, row.objectIndex(i), row.objectId(i), cls, row.time(), out, diag)) return false;
    if (cls == "Main")
      if (const Value* v = row.field(i, "_3DView"))
        if (!view(*v, row.objectId(i), row.time(), out, diag)) return false;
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
        if (!one(*v, o.storeIndex, o.id, o.className, out.time, out, diag)) return false;
    if (o.column3DView >= 0 && o.className == "Main")
      if (const Value* v = trace.value(row, static_cast<size_t>(o.column3DView)))
        if (!view(*v, o.id, out.time, out, diag)) return false;
  }
  return true;
}

}  // namespace acumen::scene
