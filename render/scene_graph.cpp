#include "render/scene_graph.h"

#include <algorithm>

#include <cmath>

#include <osg/BlendFunc>
#include <osg/CullFace>
#include <osg/Depth>
#include <osg/LightModel>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/ShadeModel>

#include "render/shape_batch.h"
#include "render/shapes.h"

namespace acumen::render {

using scene::ShapeKind;

osg::Vec4 backgroundColour() {
  return {0.8f, 0.8f, 0.8f, 1.0f};
}

osg::Matrixd viewMatrix(const scene::Camera& c) {
  const scene::CameraPose p = cameraPose(c);
  // World -> eye: the rows of the rotation are the camera axes; OSG multiplies row vectors,
  // so the axes go in as columns.
  osg::Matrixd rot(p.right[0], p.up[0], p.back[0], 0,  //
                   p.right[1], p.up[1], p.back[1], 0,  //
                   p.right[2], p.up[2], p.back[2], 0,  //
                   0, 0, 0, 1);
  return osg::Matrixd::translate(-p.eye[0], -p.eye[1], -p.eye[2]) * rot;
}

double horizontalHalfFov(double aspect) {
  // 45 degrees across a 4:3 (or narrower) viewport, as 10.7 says; a wider viewport keeps the
  // vertical field of a 4:3 one and sees more at the sides ("Hor+"), so that a wide 3D pane
  // does not cut the top and bottom off a scene that a 4:3 frame shows whole.
  const double base = 22.5 * 3.14159265358979323846 / 180.0;
  const double a = aspect > 0 ? aspect : 1.0;
  return a <= 4.0 / 3.0 ? base : std::atan(std::tan(base) * a / (4.0 / 3.0));
}

osg::Matrixd projectionMatrix(double aspect, double zNear, double zFar) {
  const double halfW = std::tan(horizontalHalfFov(aspect)) * zNear;
  const double halfH = halfW / (aspect > 0 ? aspect : 1.0);
  return osg::Matrixd::frustum(-halfW, halfW, -halfH, halfH, zNear, zFar);
}

double fitDistance(const scene::Framing& fit, double aspect) {
  const double halfH = horizontalHalfFov(aspect);
  const double halfV = std::atan(std::tan(halfH) / (aspect > 0 ? aspect : 1.0));
  // 8 % margin: the sphere's outline stays clear of the frame's edge.
  return 1.08 * fit.radius / std::sin(std::min(halfH, halfV));
}

osg::Matrixd viewMatrix(const scene::Camera& c, const scene::Framing* fit, double aspect) {
  if (c.custom || !fit || !fit->ok) return viewMatrix(c);
  const scene::CameraPose p = cameraPose(c);
  const double d = fitDistance(*fit, aspect);
  osg::Matrixd rot(p.right[0], p.up[0], p.back[0], 0,  //
                   p.right[1], p.up[1], p.back[1], 0,  //
                   p.right[2], p.up[2], p.back[2], 0,  //
                   0, 0, 0, 1);
  const osg::Vec3d eye(fit->centre[0] + d * p.back[0], fit->centre[1] + d * p.back[1],
                       fit->centre[2] + d * p.back[2]);
  return osg::Matrixd::translate(-eye) * rot;
}

void applyCamera(osg::Camera& cam, const scene::Camera& c, int width, int height,
                 const scene::Framing* fit) {
  const double aspect = height > 0 ? double(width) / height : 1.0;
  cam.setClearColor(backgroundColour());
  cam.setViewMatrix(viewMatrix(c, fit, aspect));
  // Near and far planes scale with the framed scene (the default camera is ~6.9 units away).
  const double k =
      !c.custom && fit && fit->ok ? std::max(1e-4, fitDistance(*fit, aspect) / 6.9) : 1;
  cam.setProjectionMatrix(projectionMatrix(aspect, 0.05 * k, 500.0 * k));
  cam.setViewport(0, 0, width, height);
}

// How a shape is blended: not at all, as 2013's "transparent", or as a ghost (opacity < 1).
namespace {
enum class Blend : uint8_t { Opaque, Transparent, Ghost };
}  // namespace

struct SceneGraph::Slot {
  osg::ref_ptr<osg::MatrixTransform> xf;
  osg::ref_ptr<osg::Material> material;
  osg::Node* child = nullptr;  // what xf shows now (owned by the factory or by xf)
  ShapeKind kind = ShapeKind::Sphere;
  std::string text;  // Text content / OBJ path the child was built from
  Blend blend = Blend::Opaque;
  bool fresh = true;
  uint64_t seen = 0;
};

namespace {

// 10.6: weak grey ambient (0.3), two white directional lights from the front-left and the
// front-right above, one dim extra light from below-behind. They are given in eye
// coordinates, so every camera sees the scene lit from its own front.
osg::ref_ptr<osg::Group> makeLights(osg::StateSet* ss) {
  osg::ref_ptr<osg::Group> g = new osg::Group;
  struct L {
    osg::Vec4 dir;
    float intensity;
  };
  const L lights[3] = {{{-1.0f, 1.0f, 1.0f, 0.0f}, 0.6f},
                       {{1.0f, 0.8f, 1.0f, 0.0f}, 0.5f},
                       {{0.0f, -1.0f, -0.3f, 0.0f}, 0.15f}};
  for (int i = 0; i < 3; ++i) {
    osg::ref_ptr<osg::Light> l = new osg::Light(i);
    l->setPosition(lights[i].dir);
    const float k = lights[i].intensity;
    l->setDiffuse(osg::Vec4(k, k, k, 1));
    l->setSpecular(osg::Vec4(k, k, k, 1));
    l->setAmbient(osg::Vec4(0, 0, 0, 1));
    osg::ref_ptr<osg::LightSource> src = new osg::LightSource;
    src->setLight(l.get());
    src->setReferenceFrame(osg::LightSource::ABSOLUTE_RF);
    src->setLocalStateSetModes(osg::StateAttribute::ON);
    src->setStateSetModes(*ss, osg::StateAttribute::ON);
    g->addChild(src.get());
  }
  osg::ref_ptr<osg::LightModel> lm = new osg::LightModel;
  lm->setAmbientIntensity(osg::Vec4(0.3f, 0.3f, 0.3f, 1));
  lm->setTwoSided(false);
  ss->setAttributeAndModes(lm.get());
  return g;
}

void setBlend(osg::StateSet* ss, Blend b) {
  if (b == Blend::Ghost) {
    // A ghost keeps the solid's look (smooth, front faces) but is blended and writes no depth,
    // so the solid shapes and other ghosts show through it.
    ss->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
    ss->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false));
    ss->removeAttribute(osg::StateAttribute::SHADEMODEL);
    ss->removeAttribute(osg::StateAttribute::LIGHTMODEL);
    ss->removeMode(GL_CULL_FACE);
    ss->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  } else if (b == Blend::Transparent) {
    // 2013: transparency 0.9, both faces, flat shading (10.6).
    ss->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
    ss->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false));
    ss->setAttributeAndModes(new osg::ShadeModel(osg::ShadeModel::FLAT));
    osg::ref_ptr<osg::LightModel> two = new osg::LightModel;
    two->setAmbientIntensity(osg::Vec4(0.3f, 0.3f, 0.3f, 1));
    two->setTwoSided(true);
    ss->setAttributeAndModes(two.get());
    ss->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    ss->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  } else {
    ss->removeAttribute(osg::StateAttribute::BLENDFUNC);
    ss->removeMode(GL_BLEND);
    ss->removeAttribute(osg::StateAttribute::DEPTH);
    ss->removeAttribute(osg::StateAttribute::SHADEMODEL);
    ss->removeAttribute(osg::StateAttribute::LIGHTMODEL);
    ss->removeMode(GL_CULL_FACE);
    ss->setRenderingHint(osg::StateSet::DEFAULT_BIN);
  }
}

osg::Matrixd shapeMatrix(const scene::Shape& s) {
  const osg::Vec3d k = ShapeFactory::unitScale(s);
  const scene::Mat3 r = scene::shapeRotation(s.angles);
  // OSG multiplies row vectors: row i of the matrix is the image of basis vector i.
  osg::Matrixd rot(r[0][0], r[1][0], r[2][0], 0,  //
                   r[0][1], r[1][1], r[2][1], 0,  //
                   r[0][2], r[1][2], r[2][2], 0,  //
                   0, 0, 0, 1);
  return osg::Matrixd::scale(k) * rot *
         osg::Matrixd::translate(s.position[0], s.position[1], s.position[2]);
}

}  // namespace

SceneGraph::SceneGraph()
    : root_(new osg::Group),
      fixed_(new osg::Switch),
      shapes_(new osg::Group),
      factory_(std::make_unique<ShapeFactory>()) {
  osg::StateSet* ss = root_->getOrCreateStateSet();
  ss->setMode(GL_LIGHTING, osg::StateAttribute::ON);
  ss->setMode(GL_NORMALIZE, osg::StateAttribute::ON);  // unit shapes are scaled per shape
  ss->setMode(GL_DEPTH_TEST, osg::StateAttribute::ON);
  root_->addChild(makeLights(ss).get());
  axesScale_ = new osg::MatrixTransform;
  axesScale_->addChild(factory_->axes().get());
  fixed_->addChild(axesScale_.get(), true);
  fixed_->addChild(factory_->unitCube().get(), true);
  root_->addChild(fixed_.get());
  grid_ = new osg::Switch;
  grid_->setNewChildDefaultValue(false);  // the grid is optional, off until asked for
  root_->addChild(grid_.get());
  root_->addChild(shapes_.get());
  // The batches: one material whose ambient and diffuse follow each shape's colour
  // (GL_COLOR_MATERIAL), otherwise the per-shape material of updateSlot().
  for (int b = 0; b < 3; ++b) {
    batches_[b] = new ShapeBatch;
    batches_[b]->setUnits(factory_->batchUnits());
    batches_[b]->setSorted(b != static_cast<int>(Blend::Opaque));
    batches_[b]->setNodeMask(0);
    osg::StateSet* bs = batches_[b]->getOrCreateStateSet();
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, 1.0f));
    m->setShininess(osg::Material::FRONT_AND_BACK, 30.0f);
    bs->setAttributeAndModes(m.get());
    setBlend(bs, static_cast<Blend>(b));
    shapes_->addChild(batches_[b].get());
  }
}

SceneGraph::~SceneGraph() = default;

void SceneGraph::setAxesVisible(bool on) {
  if (on)
    fixed_->setAllChildrenOn();
  else
    fixed_->setAllChildrenOff();
}

bool SceneGraph::axesVisible() const {
  return fixed_->getValue(0);
}

void SceneGraph::setExtent(const scene::Framing& fit) {
  double reach = 0;
  if (fit.ok)
    for (int i = 0; i < 3; ++i) reach = std::max(reach, std::fabs(fit.centre[i]) + fit.radius);
  axesLength_ = fit.ok && 1.25 * reach > 10 ? 1.25 * reach : 10.0;
  axesScale_->setMatrix(osg::Matrixd::scale(osg::Vec3d(1, 1, 1) * (axesLength_ / 10.0)));
  const bool on = gridVisible();
  grid_->removeChildren(0, grid_->getNumChildren());
  if (!fit.ok) return;
  // About ten lines across the scene: 1, 2 or 5 times a power of ten.
  const double raw = 2 * fit.radius / 10;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  gridSpacing_ = raw / p < 2 ? p : raw / p < 5 ? 2 * p : 5 * p;
  // On the ground (z = 0) when the scene reaches down to it, else just under the scene.
  const double lowest = fit.centre[2] - fit.radius;
  const double z = lowest <= 0 && fit.centre[2] + fit.radius >= 0 ? 0.0 : lowest;
  grid_->addChild(factory_->grid(fit.centre[0], fit.centre[1], z, fit.radius * 1.5, gridSpacing_),
                  on);
}

void SceneGraph::setGridVisible(bool on) {
  grid_->setNewChildDefaultValue(on);
  if (on)
    grid_->setAllChildrenOn();
  else
    grid_->setAllChildrenOff();
}

bool SceneGraph::gridVisible() const {
  return grid_->getNewChildDefaultValue();
}

size_t SceneGraph::batchedDrawnLastFrame() const {
  size_t n = 0;
  for (const auto& b : batches_) n += b->drawnLastFrame();
  return n;
}

const osg::MatrixTransform* SceneGraph::nodeOf(scene::ShapeId id) const {
  auto it = nodes_.find(id.key());
  return it == nodes_.end() ? nullptr : it->second->xf.get();
}

const std::vector<std::string>& SceneGraph::warnings() const {
  return factory_->warnings();
}

void SceneGraph::updateSlot(Slot& slot, const scene::Shape& s) {
  const bool kindChanged = slot.fresh || slot.kind != s.kind;
  const bool textual = s.kind == ShapeKind::Text || s.kind == ShapeKind::OBJ;
  if (kindChanged || (textual && slot.text != s.text)) {
    osg::ref_ptr<osg::Node> child;
    if (s.kind == ShapeKind::Text)
      child = factory_->text(s.text);
    else if (s.kind == ShapeKind::OBJ)
      child = factory_->obj(s.text);
    else
      child = factory_->unitShape(s.kind);
    slot.xf->removeChildren(0, slot.xf->getNumChildren());
    if (child) slot.xf->addChild(child.get());
    slot.child = child.get();
    slot.kind = s.kind;
    slot.text = textual ? s.text : std::string();
  }
  slot.xf->setMatrix(shapeMatrix(s));

  // OBJ keeps its file's materials: the entry's colour and "transparent" are ignored (10.4),
  // except in a ghost (opacity < 1: a compared run in the IDE), whose colour and opacity
  // override the file's materials so that the copy is tinted like every other ghost.
  const bool objGhost = s.kind == ShapeKind::OBJ && !s.transparent && s.opacity < 1.0f;
  const bool useMaterial = s.kind != ShapeKind::OBJ || objGhost;
  const float a = !useMaterial ? 1.0f : s.transparent ? 0.1f : std::clamp(s.opacity, 0.0f, 1.0f);
  const Blend blend = !useMaterial || a >= 1.0f ? Blend::Opaque
                      : s.transparent           ? Blend::Transparent
                                                : Blend::Ghost;
  osg::StateSet* ss = slot.xf->getOrCreateStateSet();
  if (useMaterial) {
    const osg::Vec4 c(float(s.colour[0]), float(s.colour[1]), float(s.colour[2]), a);
    slot.material->setDiffuse(osg::Material::FRONT_AND_BACK, c);
    slot.material->setAmbient(osg::Material::FRONT_AND_BACK, c);
    slot.material->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, a));
    const osg::StateAttribute::OverrideValue mode =
        objGhost ? osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE
                 : osg::StateAttribute::ON;
    const osg::StateSet::RefAttributePair* now =
        ss->getAttributePair(osg::StateAttribute::MATERIAL);
    if (!now || now->second != mode) ss->setAttributeAndModes(slot.material.get(), mode);
  } else if (ss->getAttribute(osg::StateAttribute::MATERIAL)) {
    ss->removeAttribute(osg::StateAttribute::MATERIAL);
  }
  if (slot.fresh || blend != slot.blend) setBlend(ss, blend);
  slot.blend = blend;
  slot.fresh = false;
}

namespace {
bool isUnitKind(ShapeKind k) {
  return k != ShapeKind::Text && k != ShapeKind::OBJ;
}
}  // namespace

bool SceneGraph::update(const scene::Scene& s) {
  ++generation_;
  bool ok = true;
  size_t units = 0;
  for (const scene::Shape& shape : s.shapes) units += isUnitKind(shape.kind);
  // In batch mode the unit shapes' nodes are not marked seen, so they go below.
  batched_ = units > 0 && units >= batchThreshold_;
  for (auto& b : batches_) b->clear();
  batchedCount_ = 0;
  for (const scene::Shape& shape : s.shapes) {
    if (batched_ && isUnitKind(shape.kind)) {
      const float a = shape.transparent ? 0.1f : std::clamp(shape.opacity, 0.0f, 1.0f);
      const Blend blend = a >= 1.0f           ? Blend::Opaque
                          : shape.transparent ? Blend::Transparent
                                              : Blend::Ghost;
      const osg::Vec4 c(float(shape.colour[0]), float(shape.colour[1]), float(shape.colour[2]), a);
      batches_[static_cast<int>(blend)]->add(static_cast<int>(shape.kind), shapeMatrix(shape), c);
      ++batchedCount_;
      continue;
    }
    std::unique_ptr<Slot>& slot = nodes_[shape.id.key()];
    if (!slot) {
      slot = std::make_unique<Slot>();
      slot->xf = new osg::MatrixTransform;
      slot->xf->setDataVariance(osg::Object::DYNAMIC);
      slot->material = new osg::Material;
      slot->material->setShininess(osg::Material::FRONT_AND_BACK, 30.0f);
      shapes_->addChild(slot->xf.get());
    }
    updateSlot(*slot, shape);
    if (!slot->child) ok = false;
    slot->seen = generation_;
  }
  // Shapes not in this frame disappear. The child list is rebuilt once rather than searched
  // per removed shape, so terminating an object with many shapes stays linear.
  size_t removed = 0;
  for (auto it = nodes_.begin(); it != nodes_.end();) {
    if (it->second->seen != generation_) {
      it = nodes_.erase(it);
      ++removed;
    } else {
      ++it;
    }
  }
  for (auto& b : batches_) {
    b->finish();
    b->setNodeMask(b->size() ? ~0u : 0u);
  }
  if (removed) {
    shapes_->removeChildren(0, shapes_->getNumChildren());
    for (auto& b : batches_) shapes_->addChild(b.get());
    for (auto& [key, slot] : nodes_) shapes_->addChild(slot->xf.get());
  }
  setAxesVisible(s.showAxes);
  return ok;
}

}  // namespace acumen::render
