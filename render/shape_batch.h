// Many unit shapes drawn by one osg::Drawable (issue 17: `_3D` with 10^6 shapes).
//
// The node-per-shape graph (a MatrixTransform, a StateSet and a Material per shape) costs about
// 2.5 KB and a cull-traversal step per shape, and OSG sorts a million state sets every frame.
// A ShapeBatch keeps, per shape, only its matrix, colour and bound (about 90 bytes) and draws
// them itself, reproducing what OSG's cull traversal does with the per-shape nodes:
//  * the culling of a MatrixTransform: outside the view frustum's sides, or smaller on screen
//    than the camera's small-feature pixel size (OSG's default: 2 pixels);
//  * the level of detail of the shared round unit shapes (osg::LOD, PIXEL_SIZE_ON_SCREEN),
//    chosen per shape from its own model-view matrix;
//  * for blended batches, the back-to-front order of OSG's transparent bin (by the eye depth of
//    each shape's centre).
// Each shape is then drawn with the same model-view matrix and the same shared geometry as a
// node would be; its colour comes through GL_COLOR_MATERIAL (ambient and diffuse, as the
// per-shape Material sets them), so the pixels are those of the node-per-shape graph.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <osg/BoundingSphere>
#include <osg/Drawable>
#include <osg/Geometry>
#include <osg/Matrixd>

namespace acumen::render {

// The unit geometry of one kind as the batch draws it: the levels of its LOD (one level with
// the range [0, inf) for the Box), without a colour array, and the bound of the unit node the
// per-shape graph would cull and choose a level with.
struct BatchUnit {
  struct Level {
    osg::ref_ptr<osg::Geometry> geometry;
    float minPixels = 0, maxPixels = 0;
  };
  std::vector<Level> levels;
  osg::BoundingSphere bound;
  bool lod = false;  // choose a level by pixel size (false: always levels[0])
};

class ShapeBatch : public osg::Drawable {
 public:
  ShapeBatch();
  ShapeBatch(const ShapeBatch& other, const osg::CopyOp& op = osg::CopyOp::SHALLOW_COPY);
  META_Object(acumen, ShapeBatch);

  // `units[k]` for the four unit kinds (Box, Cylinder, Cone, Sphere); the batch keeps its own
  // references to their geometry (the viewer may release GL objects after the factory went).
  void setUnits(const BatchUnit* units) { std::copy(units, units + 4, units_.begin()); }
  // Blended batches are drawn back to front.
  void setSorted(bool on) { sorted_ = on; }

  void clear();
  // One shape: unit kind 0..3, its local -> world matrix (OSG row-vector convention) and its
  // RGBA colour.
  void add(int kind, const osg::Matrixd& m, const osg::Vec4& colour);
  // Call after the last add() of a frame.
  void finish();
  size_t size() const { return shapes_.size(); }

  // Shapes drawn by the last draw (the rest were culled), for the tests.
  size_t drawnLastFrame() const { return drawn_; }

  void drawImplementation(osg::RenderInfo& renderInfo) const override;
  // The unit geometries are not in the graph: their display lists go with the batch's.
  void releaseGLObjects(osg::State* state = nullptr) const override;
  void resizeGLObjectBuffers(unsigned int maxSize) override;
  osg::BoundingBox computeBoundingBox() const override;

 private:
  struct Instance {
    double m[12];     // rows 0..2: images of the local axes; row 3: translation
    float colour[4];  // RGBA
    float centre[3];  // world bound (as Transform::computeBound makes it)
    float radius;
    uint8_t kind;
  };
  std::array<BatchUnit, 4> units_;
  std::vector<Instance> shapes_;
  osg::BoundingBox box_;
  bool sorted_ = false;
  mutable size_t drawn_ = 0;
  // Per-frame scratch: the shapes that survived culling with their level (and depth).
  struct Visible {
    uint32_t index;
    uint32_t level;
    float depth;
  };
  mutable std::vector<Visible> visible_;
};

}  // namespace acumen::render
