#include "render/shapes.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <osg/BlendFunc>
#include <osg/ComputeBoundsVisitor>
#include <osg/Depth>
#include <osg/Geode>
#include <osg/LOD>
#include <osg/LineWidth>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/ShapeDrawable>
#include <osgDB/Options>
#include <osgDB/ReadFile>
#include <osgText/Text3D>
#include <osgText/Text>

namespace acumen::render {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;

osg::ref_ptr<osg::TessellationHints> hints(float detail) {
  osg::ref_ptr<osg::TessellationHints> h = new osg::TessellationHints;
  h->setDetailRatio(detail);
  return h;
}

// OSG's cylinders and cones stand on local z; 10.4 puts their axis on local y.
const osg::Quat kZToY(-kHalfPi, osg::X_AXIS);

osg::ref_ptr<osg::ShapeDrawable> makeUnitDrawable(scene::ShapeKind k, float detail) {
  osg::ref_ptr<osg::ShapeDrawable> d;
  switch (k) {
    case scene::ShapeKind::Box:
      d = new osg::ShapeDrawable(new osg::Box(osg::Vec3(), 1.0f));
      break;
    case scene::ShapeKind::Cylinder: {
      auto* c = new osg::Cylinder(osg::Vec3(), 1.0f, 1.0f);
      c->setRotation(kZToY);
      d = new osg::ShapeDrawable(c, hints(detail));
      break;
    }
    case scene::ShapeKind::Cone: {
      // osg::Cone's centre is its centre of mass, a quarter of the height above the base;
      // 10.4 centres the cone at the mid-point of its axis.
      auto* c = new osg::Cone(osg::Vec3(0, -0.25f, 0), 1.0f, 1.0f);
      c->setRotation(kZToY);
      d = new osg::ShapeDrawable(c, hints(detail));
      break;
    }
    default:
      d = new osg::ShapeDrawable(new osg::Sphere(osg::Vec3(), 1.0f), hints(detail));
      break;
  }
  d->setColor(osg::Vec4(1, 1, 1, 1));
  return d;
}

// Round shapes get a level of detail by their size on screen, so that thousands of small
// spheres stay cheap while a large one keeps a smooth silhouette. The LOD node is shared by
// every shape of the kind; OSG chooses the level per instance while culling.
osg::ref_ptr<osg::Node> makeUnit(scene::ShapeKind k) {
  if (k == scene::ShapeKind::Box) return makeUnitDrawable(k, 1.0f);
  osg::ref_ptr<osg::LOD> lod = new osg::LOD;
  lod->setRangeMode(osg::LOD::PIXEL_SIZE_ON_SCREEN);
  const struct {
    float detail, minPx, maxPx;
  } levels[] = {{0.3f, 0, 12}, {0.6f, 12, 40}, {1.0f, 40, 160}, {2.0f, 160, 1e9f}};
  for (const auto& l : levels) lod->addChild(makeUnitDrawable(k, l.detail).get(), l.minPx, l.maxPx);
  return lod;
}

// The geometry of a unit drawable without its (white) colour array, sharing its vertices and
// normals: the batch gives each shape its colour through GL_COLOR_MATERIAL.
osg::ref_ptr<osg::Geometry> colourless(osg::Node* n) {
  auto* d = n->asGeometry();
  if (!d) return nullptr;
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry(*d, osg::CopyOp::SHALLOW_COPY);
  g->setColorArray(nullptr);
  return g;
}

}  // namespace

ShapeFactory::ShapeFactory(std::string fontPath) : fontPath_(std::move(fontPath)) {}

void ShapeFactory::warnOnce(const std::string& w) {
  for (const std::string& x : warnings_)
    if (x == w) return;
  warnings_.push_back(w);
}

osg::Node* ShapeFactory::unitShape(scene::ShapeKind k) {
  const int i = static_cast<int>(k);
  if (i > 3) return nullptr;
  if (!unit_[i]) unit_[i] = makeUnit(k);
  return unit_[i].get();
}

const BatchUnit* ShapeFactory::batchUnits() {
  if (!batch_[0].levels.empty()) return batch_;
  for (int i = 0; i < 4; ++i) {
    osg::Node* unit = unitShape(static_cast<scene::ShapeKind>(i));
    BatchUnit& b = batch_[i];
    b.bound = unit->getBound();
    if (auto* lod = dynamic_cast<osg::LOD*>(unit)) {
      b.lod = true;
      for (unsigned c = 0; c < lod->getNumChildren(); ++c)
        b.levels.push_back(
            {colourless(lod->getChild(c)), lod->getMinRange(c), lod->getMaxRange(c)});
    } else {
      b.levels.push_back({colourless(unit), 0.0f, 1e30f});
    }
  }
  return batch_;
}

osg::Vec3d ShapeFactory::unitScale(const scene::Shape& s) {
  const scene::Vec3& z = s.size;
  switch (s.kind) {
    case scene::ShapeKind::Box:
      return {z[0], z[1], z[2]};
    case scene::ShapeKind::Cylinder:
    case scene::ShapeKind::Cone:
      return {z[0], z[1], z[0]};
    default:
      return {z[0], z[0], z[0]};
  }
}

osg::ref_ptr<osg::Node> ShapeFactory::text(const std::string& content) {
  if (!fontTried_) {
    fontTried_ = true;
    if (std::ifstream(fontPath_).good()) font_ = osgText::readRefFontFile(fontPath_);
    if (!font_)
      warnOnce("font " + fontPath_ +
               " not found (Debian package fonts-dejavu-core); text uses OSG's built-in font");
  }
  if (font_) {
    osg::ref_ptr<osgText::Text3D> t = new osgText::Text3D;
    t->setFont(font_.get());
    t->setCharacterSize(1.0f);
    t->setCharacterDepth(0.2f);
    t->setAxisAlignment(osgText::TextBase::XY_PLANE);
    t->setAlignment(osgText::TextBase::LEFT_BASE_LINE);
    t->setText(content, osgText::String::ENCODING_UTF8);
    return t;
  }
  // Fallback: flat text in the same plane, with the built-in bitmap font.
  osg::ref_ptr<osgText::Text> t = new osgText::Text;
  t->setCharacterSize(1.0f);
  t->setAxisAlignment(osgText::TextBase::XY_PLANE);
  t->setAlignment(osgText::TextBase::LEFT_BASE_LINE);
  t->setText(content, osgText::String::ENCODING_UTF8);
  return t;
}

osg::Node* ShapeFactory::obj(const std::string& path) {
  auto it = objs_.find(path);
  if (it != objs_.end()) return it->second.get();
  // "noRotation": the OBJ's own axes are the shape's local frame, like every other kind.
  osg::ref_ptr<osgDB::Options> opt = new osgDB::Options("noRotation generateFacetNormals");
  osg::ref_ptr<osg::Node> model = osgDB::readRefNodeFile(path, opt.get());
  osg::ref_ptr<osg::Node> fitted;
  if (model) {
    osg::ComputeBoundsVisitor cbv;
    model->accept(cbv);
    const osg::BoundingBox& bb = cbv.getBoundingBox();
    const double half =
        std::max({bb.xMax() - bb.xMin(), bb.yMax() - bb.yMin(), bb.zMax() - bb.zMin()}) / 2.0;
    if (bb.valid() && half > 0) {
      // Centred and scaled uniformly to fit the cube from -1 to 1 (10.4).
      osg::ref_ptr<osg::MatrixTransform> fit =
          new osg::MatrixTransform(osg::Matrixd::translate(-bb.center()) *
                                   osg::Matrixd::scale(1 / half, 1 / half, 1 / half));
      fit->addChild(model.get());
      fitted = fit;
    }
  }
  if (!fitted) warnOnce("the OBJ file " + path + " cannot be read as a model");
  objs_[path] = fitted;
  return fitted.get();
}

osg::ref_ptr<osg::Node> ShapeFactory::axes() {
  // Three axis lines from -10 to +10, unlit and translucent.
  osg::ref_ptr<osg::Geometry> axes = new osg::Geometry;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
  const osg::Vec4 colours[3] = {{0.5f, 0, 0, 0.6f}, {0, 0.45f, 0, 0.6f}, {0, 0, 0.5f, 0.6f}};
  for (int i = 0; i < 3; ++i) {
    osg::Vec3 d;
    d[i] = 10.0f;
    v->push_back(-d);
    v->push_back(d);
    c->push_back(colours[i]);
    c->push_back(colours[i]);
  }
  axes->setVertexArray(v.get());
  axes->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
  axes->addPrimitiveSet(new osg::DrawArrays(GL_LINES, 0, 6));
  osg::StateSet* as = axes->getOrCreateStateSet();
  as->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
  as->setAttributeAndModes(new osg::LineWidth(1.5f));
  as->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
  as->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  return axes;
}

osg::ref_ptr<osg::Node> ShapeFactory::grid(double cx, double cy, double z, double half,
                                           double spacing) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  const double x0 = std::floor((cx - half) / spacing) * spacing;
  const double y0 = std::floor((cy - half) / spacing) * spacing;
  const int n = std::min(400, static_cast<int>(std::ceil(2 * half / spacing)) + 1);
  const double x1 = x0 + n * spacing, y1 = y0 + n * spacing;
  for (int i = 0; i <= n; ++i) {
    const double x = x0 + i * spacing, y = y0 + i * spacing;
    v->push_back(osg::Vec3(float(x), float(y0), float(z)));
    v->push_back(osg::Vec3(float(x), float(y1), float(z)));
    v->push_back(osg::Vec3(float(x0), float(y), float(z)));
    v->push_back(osg::Vec3(float(x1), float(y), float(z)));
  }
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
  c->push_back(osg::Vec4(0.35f, 0.35f, 0.35f, 0.45f));
  g->setVertexArray(v.get());
  g->setColorArray(c.get(), osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(GL_LINES, 0, static_cast<GLsizei>(v->size())));
  osg::StateSet* ss = g->getOrCreateStateSet();
  ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
  ss->setAttributeAndModes(new osg::LineWidth(1.0f));
  ss->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
  ss->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  return g;
}

osg::ref_ptr<osg::Node> ShapeFactory::unitCube() {
  // The translucent white cube of edge 1 at the origin.
  osg::ref_ptr<osg::ShapeDrawable> cube = new osg::ShapeDrawable(new osg::Box(osg::Vec3(), 1.0f));
  osg::StateSet* cs = cube->getOrCreateStateSet();
  osg::ref_ptr<osg::Material> m = new osg::Material;
  m->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(1, 1, 1, 0.2f));
  m->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(1, 1, 1, 0.2f));
  m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.3f, 0.3f, 0.3f, 0.2f));
  m->setShininess(osg::Material::FRONT_AND_BACK, 20.0f);
  cs->setAttributeAndModes(m.get());
  cs->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
  cs->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false));
  cs->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
  cs->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  return cube;
}

}  // namespace acumen::render
