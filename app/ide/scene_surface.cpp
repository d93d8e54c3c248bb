#include "app/ide/scene_surface.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QOpenGLWidget>
#include <QPainter>
#include <QProcess>
#include <QSurfaceFormat>
#include <algorithm>
#include <cstring>

#include <osg/MatrixTransform>
#include <osgViewer/Viewer>

#include "render/frame_request.h"
#include "render/scene_graph.h"

namespace acumen::ide {

osg::Matrixd orbitMatrix(const Orbit& o, const scene::Scene& s, const scene::Framing& fit,
                         double aspect, double* distance) {
  const bool fitted = fit.ok && !s.camera.custom;
  scene::CameraPose pose = scene::cameraPose(s.camera);
  osg::Vec3d right(pose.right[0], pose.right[1], pose.right[2]);
  osg::Vec3d up(pose.up[0], pose.up[1], pose.up[2]);
  osg::Vec3d back(pose.back[0], pose.back[1], pose.back[2]);
  osg::Vec3d pivot =
      fitted ? osg::Vec3d(fit.centre[0], fit.centre[1], fit.centre[2]) : osg::Vec3d();
  if (distance)
    *distance = fitted ? render::fitDistance(fit, aspect)
                       : osg::Vec3d(pose.eye[0], pose.eye[1], pose.eye[2]).length();
  return osg::Matrixd::translate(-pivot) * osg::Matrixd::rotate(o.yaw, osg::Vec3d(0, 0, 1)) *
         osg::Matrixd::rotate(o.pitch, right) * osg::Matrixd::translate(pivot) *
         osg::Matrixd::translate(right * o.panX + up * o.panY + back * o.dolly);
}

namespace {

// Brings the graph to the frame: shapes, axes, grid, and the extent the axes and grid are
// sized for (rebuilt only when the fit changes).
void applyFrame(render::SceneGraph& graph, scene::Framing& extent, const FrameSpec& f) {
  graph.update(f.scene);
  graph.setAxesVisible(f.scene.showAxes);
  graph.setGridVisible(f.grid);
  if (f.fit.ok != extent.ok || f.fit.centre != extent.centre || f.fit.radius != extent.radius) {
    graph.setExtent(f.fit);
    extent = f.fit;
  }
}

QString lastWarning(const render::SceneGraph& g) {
  return g.warnings().empty() ? QString() : QString::fromStdString(g.warnings().back());
}

// --- the desktop's OpenGL --------------------------------------------------------------------

class GlSurface final : public QOpenGLWidget, public SceneSurface {
 public:
  explicit GlSurface(QWidget* parent) : QOpenGLWidget(parent) {
    QSurfaceFormat format = QSurfaceFormat::defaultFormat();
    format.setSamples(4);  // multisampled antialiasing (issue 14)
    format.setDepthBufferSize(24);
    setFormat(format);
    // No alpha in the framebuffer: blended shapes leave alpha < 1 behind them, which the
    // window's composition (and QWidget::grab) would show as holes to black.
    setTextureFormat(GL_RGB8);
    setMinimumSize(160, 120);
  }
  ~GlSurface() override {
    makeCurrent();
    release();
    doneCurrent();
  }

  QWidget* widget() override { return this; }
  void showFrame(const FrameSpec& f) override {
    m_frame = f;
    update();
  }
  QImage grab() override {
    QImage img = grabFramebuffer();
    if (!m_viewer || img.isNull()) return {};
    // The frame is opaque: translucent shapes leave alpha < 1 in the buffer.
    return img.convertToFormat(QImage::Format_RGB32);
  }
  // The frame's shapes: the graph takes them at the next paint.
  size_t shapeCount() const override { return m_frame.scene.shapes.size(); }
  QString error() const override { return m_error; }
  double eyeDistance() const override { return m_distance; }
  QString description() const override {
    return m_samples > 1 ? tr("%1, %2x multisampled").arg(m_description).arg(m_samples)
                         : m_description;
  }

 protected:
  void initializeGL() override {
    // A new context (first show, or the widget moved to another window): the graph's GL
    // objects belonged to the old one, so the viewer and the graph are made afresh.
    connect(
        context(), &QOpenGLContext::aboutToBeDestroyed, this,
        [this] {
          makeCurrent();
          release();
          doneCurrent();
        },
        Qt::DirectConnection);
    const int w = std::max(1, int(width() * devicePixelRatioF()));
    const int h = std::max(1, int(height() * devicePixelRatioF()));
    m_viewer = new osgViewer::Viewer;
    m_viewer->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
    m_window = m_viewer->setUpViewerAsEmbeddedInWindow(0, 0, w, h);
    m_viewer->setLightingMode(osg::View::NO_LIGHT);  // the scene graph has its own lights
    m_viewer->setKeyEventSetsDone(0);
    m_viewer->setReleaseContextAtEndOfFrameHint(false);
    osg::Camera* cam = m_viewer->getCamera();
    cam->setClearMask(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    // Qt has bound the widget's framebuffer object: OSG draws into it, not into GL_BACK.
    cam->setDrawBuffer(GL_COLOR_ATTACHMENT0);
    cam->setReadBuffer(GL_COLOR_ATTACHMENT0);
    m_graph = std::make_unique<render::SceneGraph>();
    m_world = new osg::MatrixTransform;
    m_world->addChild(m_graph->root());
    m_viewer->setSceneData(m_world.get());
    m_viewer->realize();
    m_extent = scene::Framing{};
    QOpenGLFunctions* gl = context()->functions();
    auto str = [gl](GLenum e) {
      const GLubyte* s = gl->glGetString(e);
      return s ? QString::fromLatin1(reinterpret_cast<const char*>(s)) : QString();
    };
    m_description = QStringLiteral("OpenGL %1: %2").arg(str(GL_VERSION), str(GL_RENDERER));
    m_samples = -1;  // read at the first paint, when the widget's framebuffer is bound
  }
  void resizeGL(int, int) override {
    if (!m_window) return;
    const int w = std::max(1, int(width() * devicePixelRatioF()));
    const int h = std::max(1, int(height() * devicePixelRatioF()));
    m_window->resized(0, 0, w, h);
    m_viewer->getCamera()->setViewport(0, 0, w, h);
  }
  void paintGL() override {
    if (!m_viewer) return;
    const int w = std::max(1, int(width() * devicePixelRatioF()));
    const int h = std::max(1, int(height() * devicePixelRatioF()));
    applyFrame(*m_graph, m_extent, m_frame);
    m_error = lastWarning(*m_graph);
    m_world->setMatrix(
        orbitMatrix(m_frame.orbit, m_frame.scene, m_frame.fit, double(w) / h, &m_distance));
    osg::Camera* cam = m_viewer->getCamera();
    cam->setViewport(0, 0, w, h);
    render::applyCamera(*cam, m_frame.scene.camera, w, h, &m_frame.fit);
    m_viewer->frame();
    if (m_samples < 0) {
      GLint samples = 0;
      context()->functions()->glGetIntegerv(GL_SAMPLES, &samples);
      m_samples = samples;
    }
  }

 private:
  void release() {
    // With the context current: OSG deletes its GL objects as the viewer and graph go.
    if (m_window) m_window->close();
    m_viewer = nullptr;
    m_window = nullptr;
    m_world = nullptr;
    m_graph.reset();
  }

  osg::ref_ptr<osgViewer::Viewer> m_viewer;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> m_window;
  osg::ref_ptr<osg::MatrixTransform> m_world;
  std::unique_ptr<render::SceneGraph> m_graph;
  scene::Framing m_extent;
  FrameSpec m_frame;
  QString m_error, m_description;
  double m_distance = 6.9;
  int m_samples = -1;
};

// --- the software path: OSMesa in the helper process -----------------------------------------

QString findRenderHelper(QString* looked) {
  const QString name = QStringLiteral("acumen-cli-render");
  const QString dir = QCoreApplication::applicationDirPath();
  const QStringList candidates = {
      QDir(dir).filePath(name),  // beside the IDE
      QDir::cleanPath(dir + QStringLiteral("/" ACUMEN_RENDER_HELPER_REL "/") + name),  // install
      QStringLiteral(ACUMEN_BUILD_RENDER_HELPER),  // this build tree
  };
  for (const QString& c : candidates) {
    if (c.isEmpty()) continue;
    QFileInfo fi(c);
    if (fi.isFile() && fi.isExecutable()) return fi.absoluteFilePath();
    if (looked) *looked += (looked->isEmpty() ? QString() : QStringLiteral(", ")) + c;
  }
  return {};
}

class ImageSurface final : public QWidget, public SceneSurface {
 public:
  explicit ImageSurface(QWidget* parent) : QWidget(parent) {
    setAttribute(Qt::WA_OpaquePaintEvent);
    setMinimumSize(160, 120);
  }
  ~ImageSurface() override {
    if (m_helper.state() != QProcess::NotRunning) {
      m_helper.closeWriteChannel();
      if (!m_helper.waitForFinished(2000)) m_helper.kill();
    }
  }

  QWidget* widget() override { return this; }
  void showFrame(const FrameSpec& f) override {
    m_frame = f;
    m_image = draw(f, size() * devicePixelRatioF());
    update();
  }
  QImage grab() override {
    if (m_image.isNull() || m_image.size() != size() * devicePixelRatioF())
      m_image = draw(m_frame, size() * devicePixelRatioF());
    return m_image;
  }
  size_t shapeCount() const override { return m_shapes; }
  QString error() const override { return m_error; }
  double eyeDistance() const override { return m_distance; }
  QString description() const override {
    return QStringLiteral("software (OSMesa in %1)").arg(QFileInfo(m_program).fileName());
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    if (m_image.isNull()) {
      p.fillRect(rect(), QColor(0xcc, 0xcc, 0xcc));
      p.setPen(QColor(0x50, 0x50, 0x50));
      p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, m_error);
      return;
    }
    p.drawImage(rect(), m_image);
  }
  void resizeEvent(QResizeEvent*) override {
    if (!m_frame.scene.shapes.empty() || !m_image.isNull()) showFrame(m_frame);
  }

 private:
  bool startHelper() {
    if (m_helper.state() == QProcess::Running) return true;
    QString looked;
    m_program = findRenderHelper(&looked);
    if (m_program.isEmpty()) {
      m_error = tr("The software 3D renderer acumen-cli-render is not installed (looked at %1).")
                    .arg(looked);
      return false;
    }
    m_helper.setProgram(m_program);
    m_helper.setArguments({QStringLiteral("serve")});
    m_helper.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    m_helper.start();
    if (!m_helper.waitForStarted(5000)) {
      m_error = tr("Cannot start %1: %2").arg(m_program, m_helper.errorString());
      return false;
    }
    return true;
  }

  bool readExactly(char* p, qint64 n) {
    while (n > 0) {
      if (m_helper.bytesAvailable() == 0 && !m_helper.waitForReadyRead(30000)) return false;
      const qint64 k = m_helper.read(p, n);
      if (k < 0) return false;
      p += k;
      n -= k;
    }
    return true;
  }

  QImage draw(const FrameSpec& f, QSize size) {
    size = size.expandedTo(QSize(16, 16));
    if (!startHelper()) return {};
    render::FrameRequest req;
    req.width = size.width();
    req.height = size.height();
    req.grid = f.grid;
    req.fit = f.fit;
    req.scene = f.scene;
    const osg::Matrixd m =
        orbitMatrix(f.orbit, f.scene, f.fit, double(size.width()) / size.height(), &m_distance);
    std::copy(m.ptr(), m.ptr() + 16, req.world.begin());
    render::encodeRequest(req, m_buffer);
    const auto n = static_cast<uint32_t>(m_buffer.size());
    m_helper.write(reinterpret_cast<const char*>(&n), sizeof n);
    m_helper.write(m_buffer.data(), qint64(m_buffer.size()));
    uint32_t head[3] = {0, 0, 0};
    if (!readExactly(reinterpret_cast<char*>(head), sizeof head)) return helperFailed();
    QByteArray why(static_cast<qsizetype>(head[2]), Qt::Uninitialized);
    if (head[2] && !readExactly(why.data(), head[2])) return helperFailed();
    if (head[2]) {
      m_error = QString::fromUtf8(why);
      return {};
    }
    // RGBX: the frame is opaque (translucent shapes leave alpha < 1 in the buffer).
    QImage img(static_cast<int>(head[0]), static_cast<int>(head[1]), QImage::Format_RGBX8888);
    for (int y = 0; y < img.height(); ++y)
      if (!readExactly(reinterpret_cast<char*>(img.scanLine(y)), qint64(head[0]) * 4))
        return helperFailed();
    m_shapes = f.scene.shapes.size();
    m_error.clear();
    return img;
  }

  QImage helperFailed() {
    m_error = tr("The software 3D renderer stopped (%1).").arg(m_helper.errorString());
    m_helper.kill();
    m_helper.waitForFinished(1000);
    return {};
  }

  QProcess m_helper;
  QString m_program;
  std::string m_buffer;
  FrameSpec m_frame;
  QImage m_image;
  QString m_error;
  size_t m_shapes = 0;
  double m_distance = 6.9;
};

}  // namespace

Renderer chooseRenderer(Renderer wanted, QString* why) {
  if (wanted == Renderer::Software) {
    if (why) *why = QObject::tr("software rendering was chosen");
    return Renderer::Software;
  }
  // Probe once: a context, made current on an offscreen surface, reporting 2.0 or later.
  static const QString failure = [] {
    QOpenGLContext ctx;
    QSurfaceFormat format = QSurfaceFormat::defaultFormat();
    ctx.setFormat(format);
    if (!ctx.create()) return QObject::tr("no OpenGL context can be created on this display");
    QOffscreenSurface surface;
    surface.setFormat(ctx.format());
    surface.create();
    if (!ctx.makeCurrent(&surface)) return QObject::tr("the OpenGL context cannot be made current");
    const QSurfaceFormat got = ctx.format();
    QString r;
    if (got.majorVersion() < 2)
      r = QObject::tr("OpenGL %1.%2 is too old (2.0 is needed)")
              .arg(got.majorVersion())
              .arg(got.minorVersion());
    ctx.doneCurrent();
    return r;
  }();
  if (failure.isEmpty()) return Renderer::OpenGL;
  if (why) *why = failure;
  return Renderer::Software;
}

SceneSurface* makeSurface(Renderer r, QWidget* parent) {
  if (r == Renderer::Software) return new ImageSurface(parent);
  return new GlSurface(parent);
}

}  // namespace acumen::ide
