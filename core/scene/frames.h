// Output rows -> Scenes (spec 10.1, 10.9): every row is one frame, holding the shapes of every
// object's `_3D` and the camera of Main's `_3DView`. Validation errors (10.10) carry the
// source position of the `_3D` assignment, the simulated time and the object.
//
// Works on a streaming row (acumen-cli render) and on a stored Trace (the IDE's 3D view).
#pragma once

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
  bool one(const Value& v, uint32_t storeIndex, const std::string& id, const std::string& cls,
           double time, Scene& out, Diagnostic& diag);
  bool view(const Value& v, const std::string& id, double time, Scene& out, Diagnostic& diag);
};

}  // namespace acumen::scene
