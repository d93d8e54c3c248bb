// Output rows -> Scenes (spec 10.1, 10.9): every row is one frame, holding the shapes of every
// object's `_3D` and the camera of Main's `_3DView`. Validation errors (10.10) carry the
// source position of the `_3D` assignment, the simulated time and the object.
//
// Works on a streaming row (acumen-cli render) and on a stored Trace (the IDE's 3D view).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/eval/program.h"
#include "core/scene/frame_time.h"
#include "core/scene/scene.h"
#include "core/sim/trace.h"

namespace acumen::scene {

class FrameBuilder {
 public:
  // `objDirectory`: the `_3D` folder OBJ files are read from (beside the model).
  FrameBuilder(const CompiledModel& model, std::string objDirectory);

  // Fills `out` (cleared first; capacity kept) with the frame of `row`. False + `diag` on the
  // first invalid `_3D` / `_3DView`.
  bool build(const sim::RowView& row, Scene& out, Diagnostic& diag);
  bool build(const sim::Trace& trace, size_t row, Scene& out, Diagnostic& diag);
  // Validates the `_3D` and `_3DView` values of `row` by build()'s rules without keeping the
  // frame (`acumen-cli run --check-3d`). A value that is, bit for bit, the last one this object
  // passed with is not checked again (a `_3D` that never changes is checked once, and an
  // unchanged vector is recognised by its shared storage in O(1)): whether a value is valid
  // depends on the value alone, not on the time or the object.
  bool check(const sim::RowView& row, Diagnostic& diag);
  // How many `_3D`/`_3DView` values check() validated (the rest were unchanged): its test.
  size_t checkedValues() const { return checkedValues_; }

  // Where a class assigns `_3D` (or `_3DView`): the first such assignment in its body, else its
  // declaration in the private section; empty when the class has no such field. An error is
  // reported at the assignment whose right-hand side (a vector literal) has the shape of the
  // offending value, when there are several (e.g. in the branches of an `if`).
  SourceRange assignmentRange(int classIndex, bool view) const;

 private:
  struct Assignment {
    SourceRange range;
    int32_t expr;  // node of the right-hand side, or -1 for the declaration
  };
  struct ClassRanges {
    std::vector<Assignment> shape, view;  // every assignment, in source order
  };
  SourceRange bestRange(const std::vector<Assignment>& as, const Value& v) const;
  const CompiledModel& model_;
  std::string objDirectory_;
  std::vector<ClassRanges> ranges_;
  SceneContext ctx_;
  // `id` makes the object's id for a message: it is formatted only when the value is invalid.
  using IdText = std::function<std::string()>;
  bool one(const Value& v, uint32_t storeIndex, const IdText& id, int classIndex, double time,
           Scene& out, Diagnostic& diag);
  bool view(const Value& v, const IdText& id, double time, Scene& out, Diagnostic& diag);
  // check(): the `_3D` and `_3DView` slot of each class (kNoSlot: none), the values last found
  // valid per store index, and a scratch frame.
  std::vector<int32_t> shapeSlot_, viewSlot_;
  std::vector<Value> lastShape_, lastView_;
  Scene scratch_;
  size_t checkedValues_ = 0;
};

}  // namespace acumen::scene
