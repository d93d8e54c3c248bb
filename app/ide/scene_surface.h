// Where the 3D view draws (issue 14 item 1). Two surfaces show the same render/ scene graph:
//  * GlSurface: a QOpenGLWidget hosting an osgViewer::Viewer on a GraphicsWindowEmbedded,
//    drawing with the desktop's OpenGL (the GPU where there is one, llvmpipe under Xvfb), 4x
//    multisampled;
//  * ImageSurface: the software path, for machines without usable GL or when chosen
//    (`acumen --software-3d`): each frame is drawn with OSMesa by the helper process
//    `acumen-cli-render serve` (render/frame_request.h) and shown as an image. The IDE cannot
//    call OSMesa itself: it links the system's GL, and both export the GL entry points that
//    OpenSceneGraph calls (render/CMakeLists.txt).
#pragma once

#include <QImage>
#include <QString>
#include <QWidget>
#include <memory>

#include <osg/Matrixd>

#include "core/scene/bounds.h"
#include "core/scene/scene.h"

namespace acumen::ide {

// The user's orbit, pan and zoom, on top of the frame's own camera.
struct Orbit {
  double yaw = 0, pitch = 0, dolly = 0;
  double panX = 0, panY = 0;  // world units
};

// The world transform for `o` (the orbit turns about the framed centre, or the origin for
// `_3DView` cameras as in 2013); `distance` gets the eye's distance to that centre.
osg::Matrixd orbitMatrix(const Orbit& o, const scene::Scene& s, const scene::Framing& fit,
                         double aspect, double* distance);

// Everything one frame needs.
struct FrameSpec {
  scene::Scene scene;
  scene::Framing fit;
  Orbit orbit;
  bool grid = false;
};

class SceneSurface {
 public:
  virtual ~SceneSurface() = default;
  virtual QWidget* widget() = 0;
  // Shows `f`: the image surface draws at once, the GL surface at its next paint.
  virtual void showFrame(const FrameSpec& f) = 0;
  // What the view shows, drawn now at the widget's size in device pixels (the GL surface
  // reads its framebuffer back); null when nothing could be drawn (see error()).
  virtual QImage grab() = 0;
  virtual size_t shapeCount() const = 0;
  virtual QString error() const = 0;        // the last problem; empty when fine
  virtual double eyeDistance() const = 0;   // eye to orbit centre in the last frame drawn
  virtual QString description() const = 0;  // e.g. "OpenGL: llvmpipe (LLVM 15.0.6, 256 bits)"
};

enum class Renderer { Auto, OpenGL, Software };
// The surface to use: OpenGL when the system can make a context of OpenGL 2.0 or later (Auto),
// else the software path, with the reason in `why`.
Renderer chooseRenderer(Renderer wanted, QString* why);
// The surface, owned by its widget (a child of `parent`).
SceneSurface* makeSurface(Renderer r, QWidget* parent);

}  // namespace acumen::ide
