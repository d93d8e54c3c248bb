// Frames per second of the quadcopter scene at 640x480 offscreen: our whole path (the `_3D`
// values of a row -> Scene -> SceneGraph update -> OSMesa frame -> RGBA read-back) against a
// raw OSG + OSMesa loop that draws the same shapes with hand-placed transforms and reads the
// same pixels. Prints both rates and the ratio (ours / raw; 1.0 means no overhead).
//
// The quadcopter's `_3D` is the one of the paper's model (a body box, four rotor cylinders and
// four thrust arrows, each a cylinder and a cone), animated here by a hover-and-tilt motion so
// that the bench does not depend on the engine.
#include <GL/osmesa.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <osg/LightModel>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/ShapeDrawable>
#include <osgViewer/Viewer>

#include "core/scene/scene.h"
#include "render/offscreen.h"
#include "render/scene_graph.h"

using namespace acumen;

namespace {

constexpr int kW = 640, kH = 480;
constexpr double kPi = 3.14159265358979323846;

Value num(double d) {
  return Value::real(d);
}
Value v3(double a, double b, double c) {
  return Value::vector({num(a), num(b), num(c)});
}
Value entry(const char* k, scene::Vec3 p, Value size, scene::Vec3 c, scene::Vec3 a) {
  return Value::vector({Value::string(k), v3(p[0], p[1], p[2]), std::move(size),
                        v3(c[0], c[1], c[2]), v3(a[0], a[1], a[2])});
}

// The quadcopter's `_3D` at time t: position p, roll/pitch/yaw, four thrusts.
Value quadcopter3D(double t) {
  const scene::Vec3 p{0.3 * std::sin(0.5 * t), 0.2 * std::cos(0.3 * t), 0.5 + 0.1 * std::sin(t)};
  const double roll = 0.2 * std::sin(0.7 * t), pitch = 0.15 * std::cos(0.9 * t), yaw = 0.1 * t;
  const scene::Mat3 r = scene::shapeRotation({roll, pitch, yaw});
  ValueVec es;
  es.push_back(entry("Box", p, v3(0.3, 0.3, 0.06), {0.2, 0.2, 0.2}, {roll, pitch, yaw}));
  const double arm = 0.35;
  const scene::Vec3 offs[4] = {{arm, 0, 0}, {0, arm, 0}, {-arm, 0, 0}, {0, -arm, 0}};
  for (int k = 0; k < 4; ++k) {
    const scene::Vec3 o = scene::mul(r, offs[k]);
    const scene::Vec3 c{p[0] + o[0], p[1] + o[1], p[2] + o[2]};
    const double thrust = 0.25 + 0.05 * std::sin(3 * t + k);
    const scene::Vec3 up = scene::mul(r, scene::Vec3{0, 0, 1});
    es.push_back(entry("Cylinder", c, Value::vector({num(0.12), num(0.01)}), {1, 0.1, 0.1},
                       {roll + kPi / 2, pitch, yaw}));
    const scene::Vec3 mid{c[0] + up[0] * thrust / 2, c[1] + up[1] * thrust / 2,
                          c[2] + up[2] * thrust / 2};
    es.push_back(entry("Cylinder", mid, Value::vector({num(0.01), num(thrust)}), {0, 0.6, 0},
                       {roll + kPi / 2, pitch, yaw}));
    const scene::Vec3 tip{c[0] + up[0] * (thrust + 0.03), c[1] + up[1] * (thrust + 0.03),
                          c[2] + up[2] * (thrust + 0.03)};
    es.push_back(entry("Cone", tip, Value::vector({num(0.025), num(0.06)}), {0, 0.6, 0},
                       {roll + kPi / 2, pitch, yaw}));
  }
  return Value::vector(std::move(es));
}

double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// Ours: Values -> Scene -> SceneGraph -> OffscreenRenderer (with read-back).
double oursFps(const std::vector<Value>& frames, uint64_t* checksum) {
  render::OffscreenRenderer r(kW, kH);
  if (!r.ok()) {
    std::fprintf(stderr, "render_bench: %s\n", r.error().c_str());
    std::exit(1);
  }
  render::SceneGraph g;
  scene::Scene s;
  scene::SceneContext ctx;
  ctx.objectName = "#0.1 (QuadCopter)";
  Diagnostic d;
  auto one = [&](const Value& v) {
    s.clear();
    if (!scene::appendShapes(v, 1, ctx, s.shapes, d)) {
      std::fprintf(stderr, "render_bench: %s\n", d.message.c_str());
      std::exit(1);
    }
    return &r.render(g, s);
  };
  one(frames[0]);  // warm-up: GL objects compiled
  const auto t0 = std::chrono::steady_clock::now();
  const render::Image* last = nullptr;
  for (const Value& v : frames) *checksum += (last = one(v))->rgba[kW * kH * 2 + kW * 2];
  const double fps = frames.size() / seconds(t0);
  if (const char* dump = std::getenv("RENDER_BENCH_DUMP"))
    render::writePng(*last, std::string(dump) + "/ours.png");
  return fps;
}

// Raw: the same geometry built once by hand, transforms set per frame from the same numbers,
// one OSMesa context, viewer.frame(), read the buffer.
double rawFps(const std::vector<Value>& frames, uint64_t* checksum) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  std::vector<uint8_t> buf(kW * kH * 4), out(kW * kH * 4);
  OSMesaMakeCurrent(ctx, buf.data(), GL_UNSIGNED_BYTE, kW, kH);
  osg::ref_ptr<osgViewer::Viewer> viewer = new osgViewer::Viewer;
  viewer->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
  viewer->setUpViewerAsEmbeddedInWindow(0, 0, kW, kH);
  viewer->setLightingMode(osg::View::NO_LIGHT);

  osg::ref_ptr<osg::Group> root = new osg::Group;
  osg::StateSet* ss = root->getOrCreateStateSet();
  ss->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
  ss->setMode(GL_LIGHTING, osg::StateAttribute::ON);
  const osg::Vec4 dirs[3] = {{-1, 1, 1, 0}, {1, 0.8f, 1, 0}, {0, -1, -0.3f, 0}};
  const float ks[3] = {0.6f, 0.5f, 0.15f};
  for (int i = 0; i < 3; ++i) {
    osg::ref_ptr<osg::Light> l = new osg::Light(i);
    l->setPosition(dirs[i]);
    l->setDiffuse(osg::Vec4(ks[i], ks[i], ks[i], 1));
    l->setSpecular(osg::Vec4(ks[i], ks[i], ks[i], 1));
    l->setAmbient(osg::Vec4(0, 0, 0, 1));
    osg::ref_ptr<osg::LightSource> src = new osg::LightSource;
    src->setLight(l.get());
    src->setReferenceFrame(osg::LightSource::ABSOLUTE_RF);
    src->setStateSetModes(*ss, osg::StateAttribute::ON);
    root->addChild(src.get());
  }
  osg::ref_ptr<osg::LightModel> lm = new osg::LightModel;
  lm->setAmbientIntensity(osg::Vec4(0.3f, 0.3f, 0.3f, 1));
  ss->setAttributeAndModes(lm.get());
  root->addChild(render::SceneGraph().root()->getChild(1));  // the same axes and cube

  osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
  hints->setDetailRatio(1.0f);
  osg::ref_ptr<osg::ShapeDrawable> box = new osg::ShapeDrawable(new osg::Box(osg::Vec3(), 1));
  auto* cylShape = new osg::Cylinder(osg::Vec3(), 1, 1);
  cylShape->setRotation(osg::Quat(-kPi / 2, osg::X_AXIS));
  osg::ref_ptr<osg::ShapeDrawable> cyl = new osg::ShapeDrawable(cylShape, hints.get());
  auto* coneShape = new osg::Cone(osg::Vec3(0, -0.25f, 0), 1, 1);
  coneShape->setRotation(osg::Quat(-kPi / 2, osg::X_AXIS));
  osg::ref_ptr<osg::ShapeDrawable> cone = new osg::ShapeDrawable(coneShape, hints.get());

  const size_t n = frames[0].size();
  std::vector<osg::ref_ptr<osg::MatrixTransform>> xf(n);
  for (size_t k = 0; k < n; ++k) {
    const ValueVec& e = frames[0].elems()[k].elems();
    xf[k] = new osg::MatrixTransform;
    const std::string& kind = e[0].str();
    xf[k]->addChild(kind == "Box" ? box.get() : kind == "Cone" ? cone.get() : cyl.get());
    osg::ref_ptr<osg::Material> m = new osg::Material;
    const ValueVec& c = e[3].elems();
    const osg::Vec4 col(c[0].asDouble(), c[1].asDouble(), c[2].asDouble(), 1);
    m->setDiffuse(osg::Material::FRONT_AND_BACK, col);
    m->setAmbient(osg::Material::FRONT_AND_BACK, col);
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, 1));
    m->setShininess(osg::Material::FRONT_AND_BACK, 30.0f);
    xf[k]->getOrCreateStateSet()->setAttributeAndModes(m.get());
    root->addChild(xf[k].get());
  }
  viewer->setSceneData(root.get());
  render::applyCamera(*viewer->getCamera(), scene::Camera{}, kW, kH);
  viewer->realize();

  auto one = [&](const Value& v) {
    for (size_t k = 0; k < n; ++k) {
      const ValueVec& e = v.elems()[k].elems();
      const ValueVec& p = e[1].elems();
      const ValueVec& z = e[2].elems();  // every size here is a vector
      const ValueVec& a = e[4].elems();
      osg::Vec3d sc = z.size() == 3 ? osg::Vec3d(z[0].asDouble(), z[1].asDouble(), z[2].asDouble())
                      : z.size() == 2
                          ? osg::Vec3d(z[0].asDouble(), z[1].asDouble(), z[0].asDouble())
                          : osg::Vec3d(1, 1, 1) * z[0].asDouble();
      // Rz(az) * Ry(-ay) * Rx(ax), written for OSG's row vectors: Rx first.
      const osg::Matrixd rot = osg::Matrixd::rotate(a[0].asDouble(), osg::X_AXIS) *
                               osg::Matrixd::rotate(-a[1].asDouble(), osg::Y_AXIS) *
                               osg::Matrixd::rotate(a[2].asDouble(), osg::Z_AXIS);
      xf[k]->setMatrix(osg::Matrixd::scale(sc) * rot *
                       osg::Matrixd::translate(p[0].asDouble(), p[1].asDouble(), p[2].asDouble()));
    }
    viewer->frame();
    glFinish();
    for (int y = 0; y < kH; ++y)
      std::memcpy(out.data() + y * kW * 4, buf.data() + (kH - 1 - y) * kW * 4, kW * 4);
    return out[kW * kH * 2 + kW * 2];
  };
  one(frames[0]);
  const auto t0 = std::chrono::steady_clock::now();
  for (const Value& v : frames) *checksum += one(v);
  const double fps = frames.size() / seconds(t0);
  if (const char* dump = std::getenv("RENDER_BENCH_DUMP")) {  // last frames, to compare by eye
    render::Image img(kW, kH);
    img.rgba = out;
    render::writePng(img, std::string(dump) + "/raw.png");
  }
  viewer = nullptr;
  OSMesaDestroyContext(ctx);
  return fps;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 200;
  std::vector<Value> frames;
  for (int k = 0; k < n; ++k) frames.push_back(quadcopter3D(k * 0.02));
  uint64_t a = 0, b = 0;
  const double raw = rawFps(frames, &a);
  const double ours = oursFps(frames, &b);
  std::printf("quadcopter scene, %d frames at %dx%d, OSMesa (llvmpipe)\n", n, kW, kH);
  std::printf("  raw OSG loop : %8.1f fps\n", raw);
  std::printf("  acumen render: %8.1f fps\n", ours);
  std::printf("  ratio ours/raw: %.3f  (checksums %llu %llu)\n", ours / raw,
              static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
  return 0;
}
