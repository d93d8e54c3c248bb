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
  int factor = 1;  // supersampling: the GL buffer is factor x factor larger
  osg::Node* shown = nullptr;
  Image image;
  std::string error;

  // Re-binding the same context costs a buffer re-validation per frame; only switch when
  // another renderer's context is current.
  bool makeCurrent() {
    if (OSMesaGetCurrentContext() == ctx) return true;
    return OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, width * factor,
                             height * factor) == GL_TRUE;
  }
};

OffscreenRenderer::OffscreenRenderer(int width, int height, int samples)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    d.error = "image size must be between 1x1 and 16384x16384";
    return;
  }
  d.width = width;
  d.height = height;
  // Antialiasing (issue 14): OSMesa's buffer has no multisampling and its framebuffer objects
  // refuse multisampled attachments (GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT), so each pixel is
  // the mean of factor x factor samples of a larger buffer (4 samples for samples >= 2).
  d.factor = samples >= 2 && width * 2 <= 16384 && height * 2 <= 16384 ? 2 : 1;
  d.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!d.ctx) {
    d.error = "cannot create an OSMesa context";
    return;
  }
  d.buffer.assign(static_cast<size_t>(width) * height * 4 * d.factor * d.factor, 0);
  if (!d.makeCurrent()) {
    d.error = "cannot make the OSMesa context current";
    return;
  }
  d.viewer = new osgViewer::Viewer;
  d.viewer->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
  d.viewer->setUpViewerAsEmbeddedInWindow(0, 0, width * d.factor, height * d.factor);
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

const Image& OffscreenRenderer::render(osg::Node* node, const scene::Camera& camera,
                                       const scene::Framing* fit) {
  Impl& d = *impl_;
  if (!ok()) return d.image;
  d.makeCurrent();
  if (node != d.shown) {
    d.viewer->setSceneData(node);
    d.shown = node;
  }
  applyCamera(*d.viewer->getCamera(), camera, d.width * d.factor, d.height * d.factor, fit);
  d.viewer->frame();
  glFinish();
  const size_t row = static_cast<size_t>(d.width) * 4;
  if (d.factor == 1) {
    for (int y = 0; y < d.height; ++y)
      std::memcpy(d.image.rgba.data() + y * row, d.buffer.data() + (d.height - 1 - y) * row, row);
    return d.image;
  }
  // Box filter of factor x factor samples; the GL buffer is bottom row first.
  const int f = d.factor, bw = d.width * f, n = f * f;
  for (int y = 0; y < d.height; ++y) {
    uint8_t* out = d.image.rgba.data() + y * row;
    const int by = (d.height - 1 - y) * f;
    for (int x = 0; x < d.width; ++x) {
      unsigned sum[4] = {0, 0, 0, 0};
      for (int sy = 0; sy < f; ++sy) {
        const uint8_t* p = d.buffer.data() + (static_cast<size_t>(by + sy) * bw + x * f) * 4;
        for (int sx = 0; sx < f; ++sx, p += 4)
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
      }
      for (int c = 0; c < 4; ++c) out[x * 4 + c] = static_cast<uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return d.image;
}

const Image& OffscreenRenderer::render(SceneGraph& graph, const scene::Scene& s,
                                       const scene::Framing* fit) {
  graph.update(s);
  return render(graph.root(), s.camera, fit);
}

}  // namespace acumen::render
