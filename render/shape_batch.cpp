#include "render/shape_batch.h"

#include <algorithm>
#include <cmath>

#include <osg/Camera>
#include <osg/CullSettings>
#include <osg/CullingSet>
#include <osg/Polytope>
#include <osg/State>
#include <osg/Viewport>

namespace acumen::render {

ShapeBatch::ShapeBatch() {
  // The contents change from frame to frame: a display list would be rebuilt every time.
  setSupportsDisplayList(false);
  setUseDisplayList(false);
  setDataVariance(osg::Object::DYNAMIC);
}

ShapeBatch::ShapeBatch(const ShapeBatch& other, const osg::CopyOp& op)
    : osg::Drawable(other, op),
      units_(other.units_),
      shapes_(other.shapes_),
      box_(other.box_),
      sorted_(other.sorted_) {}

void ShapeBatch::clear() {
  shapes_.clear();
  box_.init();
}

void ShapeBatch::add(int kind, const osg::Matrixd& m, const osg::Vec4& colour) {
  Instance in{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 3; ++c) in.m[r * 3 + c] = m(r, c);
  for (int c = 0; c < 4; ++c) in.colour[c] = colour[c];
  // The bound of a MatrixTransform over the unit node (osg::Transform::computeBound).
  const osg::BoundingSphere& u = units_[kind].bound;
  const osg::Vec3d c = osg::Vec3d(u.center()) * m;
  double r2 = 0;
  for (int a = 0; a < 3; ++a) {
    osg::Vec3d d = u.center();
    d[a] += u.radius();
    r2 = std::max(r2, (d * m - c).length2());
  }
  const float radius = static_cast<float>(std::sqrt(r2));
  for (int a = 0; a < 3; ++a) in.centre[a] = static_cast<float>(c[a]);
  in.radius = radius;
  in.kind = static_cast<uint8_t>(kind);
  shapes_.push_back(in);
  box_.expandBy(osg::BoundingSphere(osg::Vec3(in.centre[0], in.centre[1], in.centre[2]), radius));
}

void ShapeBatch::finish() {
  dirtyBound();
}

void ShapeBatch::releaseGLObjects(osg::State* state) const {
  osg::Drawable::releaseGLObjects(state);
  for (const BatchUnit& u : units_)
    for (const BatchUnit::Level& l : u.levels) l.geometry->releaseGLObjects(state);
}

void ShapeBatch::resizeGLObjectBuffers(unsigned int maxSize) {
  osg::Drawable::resizeGLObjectBuffers(maxSize);
  for (BatchUnit& u : units_)
    for (BatchUnit::Level& l : u.levels) l.geometry->resizeGLObjectBuffers(maxSize);
}

osg::BoundingBox ShapeBatch::computeBoundingBox() const {
  return box_;
}

namespace {

osg::Matrixd matrixOf(const double* m) {
  return osg::Matrixd(m[0], m[1], m[2], 0, m[3], m[4], m[5], 0, m[6], m[7], m[8], 0, m[9], m[10],
                      m[11], 1);
}

}  // namespace

void ShapeBatch::drawImplementation(osg::RenderInfo& renderInfo) const {
  drawn_ = 0;
  if (shapes_.empty()) return;
  osg::State& state = *renderInfo.getState();
  const osg::Viewport* vp = state.getCurrentViewport();
  if (!vp) return;
  const osg::Matrixd view = state.getModelViewMatrix();
  const osg::Matrixd proj = state.getProjectionMatrix();
  const osg::Camera* cam = renderInfo.getCurrentCamera();
  const unsigned mode = cam ? cam->getCullingMode() : osg::CullSettings::DEFAULT_CULLING;
  const float smallPixels = cam ? cam->getSmallFeatureCullingPixelSize() : 2.0f;
  const float lodScale = cam ? cam->getLODScale() : 1.0f;
  const bool frustumCull = (mode & osg::CullSettings::VIEW_FRUSTUM_CULLING) != 0;
  const bool smallCull = (mode & osg::CullSettings::SMALL_FEATURE_CULLING) != 0;

  // The culling set of the group the shapes hang in: frustum and pixel-size vector in world
  // coordinates (osg::CullStack::pushProjectionMatrix / pushModelViewMatrix).
  osg::Polytope frustum;
  frustum.setToUnitFrustum((mode & osg::CullSettings::NEAR_PLANE_CULLING) != 0,
                           (mode & osg::CullSettings::FAR_PLANE_CULLING) != 0);
  frustum.transformProvidingInverse(view * proj);
  const osg::Vec4 worldPsv = osg::CullingSet::computePixelSizeVector(*vp, proj, view);

  visible_.clear();
  for (size_t i = 0; i < shapes_.size(); ++i) {
    const Instance& in = shapes_[i];
    const osg::BoundingSphere bs(osg::Vec3(in.centre[0], in.centre[1], in.centre[2]), in.radius);
    // osgUtil::CullVisitor::apply(Transform&): isCulled(node) in the parent's frame.
    if (frustumCull && !frustum.contains(bs)) continue;
    if (smallCull && (bs.center() * worldPsv) * smallPixels > bs.radius()) continue;
    const BatchUnit& unit = units_[in.kind];
    const osg::Matrixd mv = matrixOf(in.m) * view;
    uint32_t level = 0;
    if (unit.lod) {
      // apply(LOD&): culled by its own bound in the shape's frame, then the level whose pixel
      // range holds the bound's size on screen (osg::LOD::traverse, PIXEL_SIZE_ON_SCREEN).
      const osg::Vec4 psv = osg::CullingSet::computePixelSizeVector(*vp, proj, mv);
      const float centreDot = unit.bound.center() * psv;
      if (smallCull && centreDot * smallPixels > unit.bound.radius()) continue;
      const float pixels =
          lodScale != 0 ? std::fabs(unit.bound.radius() / centreDot) / lodScale : 1e30f;
      level = static_cast<uint32_t>(unit.levels.size());
      for (uint32_t l = 0; l < unit.levels.size(); ++l)
        if (unit.levels[l].minPixels <= pixels && pixels < unit.levels[l].maxPixels) {
          level = l;
          break;
        }
      if (level == unit.levels.size()) continue;
    }
    float depth = 0;
    if (sorted_) {
      // The eye depth of the drawable's centre, as the transparent bin sorts (CullVisitor).
      const osg::Vec3 c = unit.levels[level].geometry->getBoundingBox().center();
      depth = static_cast<float>(-(c[0] * mv(0, 2) + c[1] * mv(1, 2) + c[2] * mv(2, 2) + mv(3, 2)));
    }
    visible_.push_back({static_cast<uint32_t>(i), level, depth});
  }
  if (sorted_)
    std::sort(visible_.begin(), visible_.end(),
              [](const Visible& a, const Visible& b) { return a.depth > b.depth; });

  for (const Visible& v : visible_) {
    const Instance& in = shapes_[v.index];
    state.applyModelViewMatrix(matrixOf(in.m) * view);
    state.Color(in.colour[0], in.colour[1], in.colour[2], in.colour[3]);
    units_[in.kind].levels[v.level].geometry->draw(renderInfo);
  }
  drawn_ = visible_.size();
  state.applyModelViewMatrix(view);
  state.Color(1, 1, 1, 1);
}

}  // namespace acumen::render
