// Geometry for the shapes of spec 10.4 and the fixed elements of 10.8. Unit shapes are shared
// between all shapes of a kind; the per-shape transform scales them (GL_NORMALIZE is on).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <osg/Geometry>
#include <osg/Node>
#include <osg/ref_ptr>
#include <osgText/Font>

#include "core/scene/scene.h"
#include "render/shape_batch.h"

namespace acumen::render {

// Debian fonts-dejavu-core.
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

class ShapeFactory {
 public:
  explicit ShapeFactory(std::string fontPath = kDefaultFontPath);

  // Unit geometry in the local frame of 10.4, to be scaled by unitScale():
  //   Box: cube of edge 1; Cylinder: radius 1, y from -1/2 to 1/2; Cone: base radius 1 at
  //   y = -1/2, apex at y = +1/2; Sphere: radius 1.
  osg::Node* unitShape(scene::ShapeKind k);
  // The same four unit shapes (Box, Cylinder, Cone, Sphere) as a ShapeBatch draws them.
  const BatchUnit* batchUnits();
  // The scale that turns the unit shape into the shape of `s` (Text and OBJ: s uniform).
  static osg::Vec3d unitScale(const scene::Shape& s);

  // Text of em size 1 starting at the origin along +x, upright along +y, depth 0.2 along z.
  osg::ref_ptr<osg::Node> text(const std::string& content);
  // OBJ file with its materials, centred and fitted in the cube -1..1. Cached by path.
  // nullptr (and a warning) when osgDB cannot read it.
  osg::Node* obj(const std::string& path);

  // Axes -10..10 (x dark red, y dark green, z dark blue, translucent), 10.8.
  osg::ref_ptr<osg::Node> axes();
  // The translucent white unit cube at the origin, 10.8.
  osg::ref_ptr<osg::Node> unitCube();
  // A ground grid in the plane z = `z`: lines `spacing` apart covering the square of half
  // side `half` around (cx, cy), snapped to multiples of `spacing`; unlit, thin, translucent.
  osg::ref_ptr<osg::Node> grid(double cx, double cy, double z, double half, double spacing);

  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void warnOnce(const std::string& w);
  osg::ref_ptr<osg::Node> unit_[4];
  BatchUnit batch_[4];
  std::map<std::string, osg::ref_ptr<osg::Node>> objs_;
  osg::ref_ptr<osgText::Font> font_;
  std::string fontPath_;
  bool fontTried_ = false;
  std::vector<std::string> warnings_;
};

}  // namespace acumen::render
