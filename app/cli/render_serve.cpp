// acumen-cli-render serve: the IDE's software 3D path (app/ide/scene_surface.h). Reads frame
// requests (render/frame_request.h) on stdin, draws each with OSMesa exactly as `render` does
// (same scene graph, same antialiasing), writes the pixels to stdout; ends at end of input.
// A process of its own because the IDE links the system's GL, whose entry points OSMesa's
// would shadow (render/CMakeLists.txt). Not listed in --help: only the IDE starts it.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <osg/MatrixTransform>

#include "app/cli/command.h"
#include "render/frame_request.h"
#include "render/offscreen.h"
#include "render/scene_graph.h"

namespace acumen::cli {
namespace {

bool readAll(int fd, char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

bool writeAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

bool reply(uint32_t w, uint32_t h, const std::string& error, const uint8_t* pixels) {
  const uint32_t head[3] = {w, h, static_cast<uint32_t>(error.size())};
  if (!writeAll(1, reinterpret_cast<const char*>(head), sizeof head)) return false;
  if (!writeAll(1, error.data(), error.size())) return false;
  return !pixels || writeAll(1, reinterpret_cast<const char*>(pixels), size_t(w) * h * 4);
}

// The graph lives as long as the renderer (its GL objects belong to the renderer's context);
// both are rebuilt when the size changes.
struct Server {
  std::unique_ptr<render::OffscreenRenderer> renderer;
  std::unique_ptr<render::SceneGraph> graph;
  osg::ref_ptr<osg::MatrixTransform> world;
  scene::Framing extent;

  std::string prepare(int w, int h) {
    if (renderer && renderer->width() == w && renderer->height() == h) return {};
    graph.reset();
    renderer = std::make_unique<render::OffscreenRenderer>(w, h);
    if (!renderer->ok()) {
      std::string why = renderer->error();
      renderer.reset();
      return why;
    }
    graph = std::make_unique<render::SceneGraph>();
    world = new osg::MatrixTransform;
    world->addChild(graph->root());
    extent = scene::Framing{};
    return {};
  }

  bool serve(const render::FrameRequest& r) {
    std::string why = prepare(r.width, r.height);
    if (!why.empty()) return reply(0, 0, why, nullptr);
    graph->update(r.scene);
    graph->setAxesVisible(r.scene.showAxes);
    graph->setGridVisible(r.grid);
    if (r.fit.ok != extent.ok || r.fit.centre != extent.centre || r.fit.radius != extent.radius) {
      graph->setExtent(r.fit);
      extent = r.fit;
    }
    world->setMatrix(osg::Matrixd(r.world.data()));
    const render::Image& img = renderer->render(world.get(), r.scene.camera, &r.fit);
    return reply(uint32_t(img.width), uint32_t(img.height), {}, img.rgba.data());
  }
};

int runServe(const std::vector<std::string>&) {
  Server server;
  std::string buf, error;
  render::FrameRequest request;
  for (;;) {
    uint32_t n = 0;
    if (!readAll(0, reinterpret_cast<char*>(&n), sizeof n)) return 0;  // the IDE closed
    if (n > (1u << 30)) return 1;
    buf.resize(n);
    if (!readAll(0, buf.data(), n)) return 1;
    if (!render::decodeRequest(buf, request, &error)) {
      if (!reply(0, 0, error, nullptr)) return 1;
      continue;
    }
    if (!server.serve(request)) return 1;
  }
}

const RegisterCommand reg{{"serve", "", runServe}};

}  // namespace
}  // namespace acumen::cli
