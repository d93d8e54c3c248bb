// Offscreen rendering without a display: an OSMesa context (llvmpipe) hosting
// osgViewer::GraphicsWindowEmbedded with a single-threaded viewer. Edges are antialiased with
// 4 samples per pixel (a 2x2 supersampled buffer averaged on read-back; OSMesa offers no
// multisampled buffers).
#pragma once

#include <memory>
#include <string>

#include "core/scene/scene.h"
#include "render/image.h"
#include "render/scene_graph.h"

namespace osg {
class Node;
}

namespace acumen::render {

class OffscreenRenderer {
 public:
  // Creates the OSMesa context and the viewer. Check ok(); error() says why it failed.
  // `samples` >= 2: antialiasing with 4 samples per pixel (the default); 1: none.
  OffscreenRenderer(int width, int height, int samples = kDefaultSamples);
  static constexpr int kDefaultSamples = 4;
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  bool ok() const;
  const std::string& error() const;
  int width() const;
  int height() const;

  // Draws `node` seen by `camera` (framed by `fit` when given, see applyCamera) and returns
  // the frame (valid until the next call).
  const Image& render(osg::Node* node, const scene::Camera& camera,
                      const scene::Framing* fit = nullptr);
  // Updates `graph` to `s`, then draws it with the scene's camera.
  const Image& render(SceneGraph& graph, const scene::Scene& s,
                      const scene::Framing* fit = nullptr);

  // Draws one more frame of whatever was drawn last, without reading it back (benchmarks).
  void drawOnly();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace acumen::render
