#include "render/scene_graph.h"

#include <cmath>

#include <osg/BlendFunc>
#include <osg/CullFace>
#include <osg/Depth>
#include <osg/LightModel>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/ShadeModel>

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

osg::Matrixd projectionMatrix(double aspect, double zNear, double zFar) {
  // 45 degrees horizontally, whatever the shape of the viewport (10.7).
  const double halfW = std::tan(22.5 * 3.14159265358979323846 / 180.0) * zNear;
  const double halfH = halfW / (aspect > 0 ? aspect : 1.0);
  return osg::Matrixd::frustum(-halfW, halfW, -halfH, halfH, zNear, zFar);
}

void applyCamera(osg::Camera& cam, const scene::Camera& c, int width, int height) {
  cam.setClearColor(backgroundColour());
  cam.setViewMatrix(viewMatrix(c));
  cam.setProjectionMatrix(projectionMatrix(height > 0 ? double(width) / height : 1.0));
  cam.setViewport(0, 0, width, height);
}

struct SceneGraph::Slot {
  osg::ref_ptr<osg::MatrixTransform> xf;
  osg::ref_ptr<osg::Material> material;
  osg::Node* child = nullptr;  // what xf shows now (owned by the factory or by xf)
  ShapeKind kind = ShapeKind::Sphere;
  std::string text;  // Text content / OBJ path the child was built from
  bool transparent = false;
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

void setTransparent(osg::StateSet* ss, bool on) {
  if (on) {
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
  fixed_->addChild(factory_->fixedElements().get(), true);
  root_->addChild(fixed_.get());
  root_->addChild(shapes_.get());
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

  // OBJ keeps its file's materials: the entry's colour and "transparent" are ignored (10.4).
  const bool useMaterial = s.kind != ShapeKind::OBJ;
  const bool transparent = useMaterial && s.transparent;
  osg::StateSet* ss = slot.xf->getOrCreateStateSet();
  if (useMaterial) {
    const float a = transparent ? 0.1f : 1.0f;
    const osg::Vec4 c(float(s.colour[0]), float(s.colour[1]), float(s.colour[2]), a);
    slot.material->setDiffuse(osg::Material::FRONT_AND_BACK, c);
    slot.material->setAmbient(osg::Material::FRONT_AND_BACK, c);
    slot.material->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, a));
    if (!ss->getAttribute(osg::StateAttribute::MATERIAL))
      ss->setAttributeAndModes(slot.material.get());
  } else if (ss->getAttribute(osg::StateAttribute::MATERIAL)) {
    ss->removeAttribute(osg::StateAttribute::MATERIAL);
  }
  if (slot.fresh || transparent != slot.transparent) setTransparent(ss, transparent);
  slot.transparent = transparent;
  slot.fresh = false;
}

bool SceneGraph::update(const scene::Scene& s) {
  ++generation_;
  bool ok = true;
  for (const scene::Shape& shape : s.shapes) {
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
  if (removed) {
    shapes_->removeChildren(0, shapes_->getNumChildren());
    for (auto& [key, slot] : nodes_) shapes_->addChild(slot->xf.get());
  }
  setAxesVisible(s.showAxes);
  return ok;
}

}  // namespace acumen::render
