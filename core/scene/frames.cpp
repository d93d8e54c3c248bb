#include "core/scene/frames.h"

namespace acumen::scene {

namespace {

// The first statement assigning `slot` (discrete or continuous), searching nested bodies.
bool findAssignment(const std::vector<CStmt>& body, int32_t slot, SourceRange& out) {
  for (const CStmt& s : body) {
    if ((s.op == StmtOp::AssignSelf || s.op == StmtOp::CreateAssign) && s.slot == slot) {
      out = s.range;
      return true;
    }
    if (findAssignment(s.body, slot, out) || findAssignment(s.elseBody, slot, out)) return true;
    for (const auto& c : s.cases)
      if (findAssignment(c, slot, out)) return true;
  }
  return false;
}

int32_t slotOf(const CompiledModel& m, const ClassInfo& c, const char* field) {
  const int32_t id = m.nameId(Name{field, 0});
  if (id < 0 || static_cast<size_t>(id) >= c.slotByName.size()) return kNoSlot;
  return c.slotByName[id];
}

SourceRange rangeFor(const CompiledModel& m, const ClassInfo& c, const char* field) {
  const int32_t slot = slotOf(m, c, field);
  if (slot < 0) return {};
  SourceRange r;
  if (findAssignment(c.body, slot, r)) return r;
  if (static_cast<size_t>(slot) < c.fieldRanges.size()) return c.fieldRanges[slot];
  return {};
}

}  // namespace

FrameBuilder::FrameBuilder(const CompiledModel& model, std::string objDirectory)
    : model_(model), objDirectory_(std::move(objDirectory)) {
  ranges_.reserve(model.classes.size());
  for (const ClassInfo& c : model.classes)
    ranges_.push_back({rangeFor(model, c, "_3D"), rangeFor(model, c, "_3DView")});
  ctx_.objDirectory = objDirectory_;
}

SourceRange FrameBuilder::assignmentRange(int classIndex, bool view) const {
  if (classIndex < 0 || static_cast<size_t>(classIndex) >= ranges_.size()) return {};
  return view ? ranges_[classIndex].view : ranges_[classIndex].shape;
}

bool FrameBuilder::one(const Value& v, uint32_t storeIndex, const std::string& id,
                       const std::string& cls, double time, Scene& out, Diagnostic& diag) {
  ctx_.time = time;
  ctx_.range = assignmentRange(model_.classIndex(cls), false);
  ctx_.objectName = "object " + id + " : " + cls;
  return appendShapes(v, storeIndex, ctx_, out.shapes, diag);
}

bool FrameBuilder::view(const Value& v, const std::string& id, double time, Scene& out,
                        Diagnostic& diag) {
  ctx_.time = time;
  ctx_.range = assignmentRange(model_.mainClass, true);
  ctx_.objectName = "object " + id + " : Main";
  return parseView(v, ctx_, out.camera, diag);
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
