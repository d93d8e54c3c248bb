#include "render/offscreen.h"

#include <cstring>
#include <vector>

#include <GL/osmesa.h>
#include <osgViewer/Viewer>

namespace acumen::render {

struct OffscreenRenderer::Impl {
  int width = 0;
  int height = 0;
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> buffer;  // OSMesa's colour buffer, bottom row first
  osg::ref_ptr<osgViewer::Viewer> viewer;
  osg::Node* shown = nullptr;
  Image image;
  std::string error;

  // Re-binding the same context costs a buffer re-validation per frame; only switch when
  // another renderer's context is current.
  bool makeCurrent() {
    if (OSMesaGetCurrentContext() == ctx) return true;
    return OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, width, height) == GL_TRUE;
  }
};

OffscreenRenderer::OffscreenRenderer(int width, int height) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    d.error = "image size must be between 1x1 and 16384x16384";
    return;
  }
  d.width = width;
  d.height = height;
  d.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!d.ctx) {
    d.error = "cannot create an OSMesa context";
    return;
  }
  d.buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  if (!d.makeCurrent()) {
    d.error = "cannot make the OSMesa context current";
    return;
  }
  d.viewer = new osgViewer::Viewer;
  d.viewer->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
  d.viewer->setUpViewerAsEmbeddedInWindow(0, 0, width, height);
  d.viewer->setLightingMode(osg::View::NO_LIGHT);  // the scene graph has its own lights
  d.viewer->getCamera()->setClearMask(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  d.viewer->realize();
  d.image = Image(width, height);
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& d = *impl_;
  if (d.ctx) {
    // OSG releases its GL objects when the viewer goes: the context must be current.
    d.makeCurrent();
    d.viewer = nullptr;
    OSMesaDestroyContext(d.ctx);
  }
}

bool OffscreenRenderer::ok() const {
  return impl_->error.empty();
}
const std::string& OffscreenRenderer::error() const {
  return impl_->error;
}
int OffscreenRenderer::width() const {
  return impl_->width;
}
int OffscreenRenderer::height() const {
  return impl_->height;
}

void OffscreenRenderer::drawOnly() {
  Impl& d = *impl_;
  if (!ok()) return;
  d.makeCurrent();
  d.viewer->frame();
  glFinish();
}

const Image& OffscreenRenderer::render(osg::Node* node, const scene::Camera& camera) {
  Impl& d = *impl_;
  if (!ok()) return d.image;
  d.makeCurrent();
  if (node != d.shown) {
    d.viewer->setSceneData(node);
    d.shown = node;
  }
  applyCamera(*d.viewer->getCamera(), camera, d.width, d.height);
  d.viewer->frame();
  glFinish();
  const size_t row = static_cast<size_t>(d.width) * 4;
  for (int y = 0; y < d.height; ++y)
    std::memcpy(d.image.rgba.data() + y * row, d.buffer.data() + (d.height - 1 - y) * row, row);
  return d.image;
}

const Image& OffscreenRenderer::render(SceneGraph& graph, const scene::Scene& s) {
  graph.update(s);
  return render(graph.root(), s.camera);
}

}  // namespace acumen::render
