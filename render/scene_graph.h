// Scene -> OpenSceneGraph subgraph, updated in place from frame to frame (spec 10.6-10.9).
// Independent of any GL context: the offscreen renderer (offscreen.h) and the IDE's
// QOpenGLWidget host the same graph.
//
// Hosting rules for any viewer:
//  * add root() as the scene data; turn off the viewer's own headlight
//    (view.setLightingMode(osg::View::NO_LIGHT)): the graph carries the lights of 10.6;
//  * set the camera with applyCamera() every frame (the `_3DView` may change per frame);
//    mouse rotation/zoom (10.7) can be put on top by post-multiplying the view matrix,
//    see viewMatrix().
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <osg/Camera>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/Matrixd>
#include <osg/Switch>

#include "core/scene/bounds.h"
#include "core/scene/scene.h"

namespace acumen::render {

class ShapeFactory;  // shapes.h
class ShapeBatch;    // shape_batch.h

// Background of 10.6 (light grey).
osg::Vec4 backgroundColour();
// Model -> eye transform of the frame's camera (10.7). For the default camera this is the
// rigid equivalent of q = Rx(-3.5pi/8) * 0.35 * Rz(pi/10) * p with the eye at q = (0,0,2.414).
osg::Matrixd viewMatrix(const scene::Camera& c);
// The camera that frames the run (issue 14): for the default camera (no `_3DView`), the same
// viewing direction, looking at the centre of `fit` from the distance at which its sphere fits
// the narrower field of view with a margin. `_3DView` cameras and a `fit` that is not ok are
// left as they are.
osg::Matrixd viewMatrix(const scene::Camera& c, const scene::Framing* fit, double aspect);
// How far the fitted eye is from the fit's centre, for a width/height ratio.
double fitDistance(const scene::Framing& fit, double aspect);
// Half the horizontal field of view: 22.5 degrees up to 4:3; wider viewports keep the
// vertical field of 4:3 (see scene_graph.cpp).
double horizontalHalfFov(double aspect);
// Perspective with a 45-degree horizontal field of view for the given width/height ratio.
osg::Matrixd projectionMatrix(double aspect, double zNear = 0.05, double zFar = 500.0);
// Sets view, projection and clear colour of `cam` for a viewport of width x height pixels
// (framed by `fit` when given, see above).
void applyCamera(osg::Camera& cam, const scene::Camera& c, int width, int height,
                 const scene::Framing* fit = nullptr);

class SceneGraph {
 public:
  SceneGraph();
  ~SceneGraph();
  SceneGraph(const SceneGraph&) = delete;
  SceneGraph& operator=(const SceneGraph&) = delete;

  // Root to hand to a viewer: lights, the fixed elements (10.8) and the shapes.
  osg::Group* root() const { return root_.get(); }

  // Makes the graph show `s`: shapes with a new id appear, shapes whose id is gone disappear,
  // existing shapes are updated in place (their nodes are reused). Returns false if some
  // shape could not be built (e.g. an OBJ that osgDB cannot parse); such shapes are left out
  // and the reason is in warnings().
  bool update(const scene::Scene& s);

  void setAxesVisible(bool on);
  bool axesVisible() const;
  // Axes long enough for the scene (1.25 times its farthest reach from the origin, at least
  // the 10 of 10.8 for scenes within it) and a ground grid under it, spaced 1, 2 or 5 times a
  // power of ten so that about ten lines cross the scene. A fit that is not ok restores 10.8.
  void setExtent(const scene::Framing& fit);
  void setGridVisible(bool on);
  bool gridVisible() const;
  double axesLength() const { return axesLength_; }
  double gridSpacing() const { return gridSpacing_; }

  // A frame with at least this many Box, Cylinder, Cone and Sphere shapes draws them through
  // three ShapeBatch drawables (opaque, "transparent", ghosts) instead of a node per shape:
  // the same pixels, without a MatrixTransform, StateSet and Material per shape (issue 17:
  // 10^6 shapes). Text and OBJ shapes always have their own nodes. 0 batches every frame.
  static constexpr size_t kDefaultBatchThreshold = 2000;
  void setBatchThreshold(size_t n) { batchThreshold_ = n; }
  // Whether the last update() drew its unit shapes in batches.
  bool batched() const { return batched_; }

  size_t shapeCount() const { return nodes_.size() + batchedCount_; }
  // The node of a shape currently shown (nullptr if none, or if it is drawn in a batch), for
  // tests that check node reuse.
  const osg::MatrixTransform* nodeOf(scene::ShapeId id) const;
  // How many batched shapes the last frame drew (the rest were culled as OSG would cull their
  // nodes: outside the view or smaller than 2 pixels), for the tests.
  size_t batchedDrawnLastFrame() const;

  // Non-fatal problems so far (missing font -> fallback, unreadable OBJ ...), each once.
  const std::vector<std::string>& warnings() const;

 private:
  struct Slot;
  void updateSlot(Slot& slot, const scene::Shape& shape);

  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Switch> fixed_;
  osg::ref_ptr<osg::MatrixTransform> axesScale_;
  osg::ref_ptr<osg::Switch> grid_;
  double axesLength_ = 10, gridSpacing_ = 1;
  osg::ref_ptr<osg::Group> shapes_;
  std::unique_ptr<ShapeFactory> factory_;
  std::unordered_map<uint64_t, std::unique_ptr<Slot>> nodes_;
  uint64_t generation_ = 0;
  osg::ref_ptr<ShapeBatch> batches_[3];  // by Blend: opaque, transparent, ghost
  size_t batchThreshold_ = kDefaultBatchThreshold;
  size_t batchedCount_ = 0;
  bool batched_ = false;
};

}  // namespace acumen::render
