// Frames per second of the quadcopter scene at 640x480 offscreen: our whole path (the `_3D`
// values of a row -> Scene -> SceneGraph update -> OSMesa frame -> RGBA read-back) against a
// raw OSG + OSMesa loop that draws the same shapes with hand-placed transforms and reads the
// same pixels. Prints both rates and the ratio (ours / raw; 1.0 means no overhead).
//
// The frames are the output rows of examples/quadcopter.acm (body, four rotors, four thrust
// arrows; its `_3DView` camera), simulated first with Traditional; neither side is timed on
// the simulation. Without the example file, a hand-built hover-and-tilt of the same shapes is
// used instead.
#include <GL/osmesa.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/LightModel>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/ShadeModel>
#include <osg/ShapeDrawable>
#include <osgViewer/Viewer>

#include "core/scene/frames.h"
#include "core/scene/scene.h"
#include "core/sim/pipeline.h"
#include "core/sim/simulation.h"
#include "core/sim/trace.h"
#include "render/offscreen.h"
#include "render/scene_graph.h"
#include "render/shapes.h"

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

scene::Camera gCamera;  // the model's `_3DView` (constant in quadcopter.acm)

// The quadcopter example's rows: per row, every object's `_3D` entries in one list.
std::vector<Value> modelFrames(size_t maxFrames) {
  std::vector<Value> frames;
  SourceFile src;
  std::string err;
  if (!SourceFile::load(std::string(ACUMEN_SOURCE_DIR) + "/examples/quadcopter.acm", src, &err))
    return frames;
  Diagnostics d;
  std::optional<CompiledModel> model = compile(src, d);
  const sim::Semantics* sem = sim::registry().find("traditional");
  if (!model || !sem) return frames;
  sim::Trace trace;
  sim::Simulation simulation(*model, *sem);
  simulation.addListener(&trace);
  if (simulation.run() != sim::RunStatus::Finished) return frames;
  std::vector<sim::Trace::SceneItem> items;
  Diagnostic diag;
  size_t entries = 0;
  for (size_t row = 0; row < trace.rowCount() && frames.size() < maxFrames; ++row) {
    trace.sceneValues(row, items);
    ValueVec all;
    for (const auto& it : items) {
      const ValueVec& es = it.value->elems();
      if (es.empty()) continue;
      if (es[0].isVector())
        all.insert(all.end(), es.begin(), es.end());
      else
        all.push_back(*it.value);
    }
    if (all.empty() || (entries && all.size() != entries)) continue;
    entries = all.size();
    if (const Value* v = trace.view3D(row)) scene::parseView(*v, {}, gCamera, diag);
    frames.push_back(Value::vector(std::move(all)));
  }
  return frames;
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
    s.camera = gCamera;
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
double rawFps(const std::vector<Value>& frames, uint64_t* checksum, bool sameGeometry) {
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

  osg::ref_ptr<osg::ShapeDrawable> ball =
      new osg::ShapeDrawable(new osg::Sphere(osg::Vec3(), 1), hints.get());

  // sameGeometry: the unit shapes of render/shapes.h (with their screen-size LOD) instead of
  // fixed tessellations, so that only the pipeline's overhead is compared.
  render::ShapeFactory factory;
  auto unit = [&](const std::string& kind) -> osg::Node* {
    if (sameGeometry)
      return factory.unitShape(kind == "Box"      ? scene::ShapeKind::Box
                               : kind == "Cone"   ? scene::ShapeKind::Cone
                               : kind == "Sphere" ? scene::ShapeKind::Sphere
                                                  : scene::ShapeKind::Cylinder);
    return kind == "Box"      ? static_cast<osg::Node*>(box.get())
           : kind == "Cone"   ? cone.get()
           : kind == "Sphere" ? ball.get()
                              : cyl.get();
  };

  const size_t n = frames[0].size();
  std::vector<osg::ref_ptr<osg::MatrixTransform>> xf(n);
  for (size_t k = 0; k < n; ++k) {
    const ValueVec& e = frames[0].elems()[k].elems();
    xf[k] = new osg::MatrixTransform;
    const std::string& kind = e[0].str();
    xf[k]->addChild(unit(kind));
    osg::ref_ptr<osg::Material> m = new osg::Material;
    const ValueVec& c = e[3].elems();
    const bool glass = e.size() == 6 && e[5].isString() && e[5].str() == "transparent";
    auto clamp01 = [](double x) { return static_cast<float>(std::min(1.0, std::max(0.0, x))); };
    const osg::Vec4 col(clamp01(c[0].asDouble()), clamp01(c[1].asDouble()),
                        clamp01(c[2].asDouble()), glass ? 0.1f : 1.0f);
    if (glass) {
      osg::StateSet* gs = xf[k]->getOrCreateStateSet();
      gs->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
      gs->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false));
      gs->setAttributeAndModes(new osg::ShadeModel(osg::ShadeModel::FLAT));
      gs->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
      gs->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
    }
    m->setDiffuse(osg::Material::FRONT_AND_BACK, col);
    m->setAmbient(osg::Material::FRONT_AND_BACK, col);
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, 1));
    m->setShininess(osg::Material::FRONT_AND_BACK, 30.0f);
    xf[k]->getOrCreateStateSet()->setAttributeAndModes(m.get());
    root->addChild(xf[k].get());
  }
  viewer->setSceneData(root.get());
  render::applyCamera(*viewer->getCamera(), gCamera, kW, kH);
  viewer->realize();

  auto one = [&](const Value& v) {
    for (size_t k = 0; k < n; ++k) {
      const ValueVec& e = v.elems()[k].elems();
      const ValueVec& p = e[1].elems();
      const ValueVec scalar{e[2]};
      const ValueVec& z = e[2].isVector() ? e[2].elems() : scalar;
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
  std::vector<Value> frames = modelFrames(static_cast<size_t>(n));
  const char* source = "examples/quadcopter.acm";
  if (frames.empty()) {
    source = "hand-built quadcopter (examples/quadcopter.acm not usable)";
    for (int k = 0; k < n; ++k) frames.push_back(quadcopter3D(k * 0.02));
  }
  // The machine is shared: interleave three rounds and keep each side's best rate.
  uint64_t a = 0, b = 0, c = 0;
  double raw = 0, rawSame = 0, ours = 0;
  for (int round = 0; round < 3; ++round) {
    a = b = c = 0;
    raw = std::max(raw, rawFps(frames, &a, false));
    rawSame = std::max(rawSame, rawFps(frames, &c, true));
    ours = std::max(ours, oursFps(frames, &b));
  }
  std::printf("%s: %zu frames of %zu shapes at %dx%d, OSMesa (llvmpipe), best of 3\n", source,
              frames.size(), frames[0].size(), kW, kH);
  std::printf("  raw OSG loop, fixed tessellation : %8.1f fps\n", raw);
  std::printf("  raw OSG loop, our unit shapes    : %8.1f fps\n", rawSame);
  std::printf("  acumen render (values -> pixels) : %8.1f fps\n", ours);
  std::printf("  ratio ours/raw: %.3f (fixed tessellation), %.3f (same geometry)\n", ours / raw,
              ours / rawSame);
  std::printf("  checksums %llu %llu %llu\n", static_cast<unsigned long long>(a),
              static_cast<unsigned long long>(c), static_cast<unsigned long long>(b));
  return 0;
}
