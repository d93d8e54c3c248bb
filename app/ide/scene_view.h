// The _3D tab (spec 10.9, 11.10): the frame of the current output row drawn by the same render
// layer as the CLI (render/scene_graph.h + render/offscreen.h, OSMesa), shown in a widget, with
// orbit (left drag), pan (right or Shift drag), zoom (wheel), Fit (Home), and a playback bar:
// play/pause, stop, speed 0.1x-10x, loop, axes, grid, a slider that scrubs to any frame, time
// label, export of the current frame (PNG) and of frames at a chosen rate (PNGs and a video).
// Without `_3DView` the camera frames everything the run shows (issue 14).
#pragma once

#include <QElapsedTimer>
#include <QImage>
#include <QWidget>
#include <memory>

#include "core/scene/bounds.h"
#include "core/scene/scene.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QSlider;
class QTimer;
class QToolButton;

namespace acumen::render {
class OffscreenRenderer;
class SceneGraph;
}  // namespace acumen::render
namespace osg {
class MatrixTransform;
}

namespace acumen::ide {

class RunController;
class SceneCanvas;

class SceneView : public QWidget {
  Q_OBJECT
 public:
  explicit SceneView(RunController* runner, QWidget* parent = nullptr);
  ~SceneView() override;

  void reset();        // a new run
  void refresh();      // more rows arrived
  void runFinished();  // the run ended: frame everything it showed (unless the user moved)
  bool hasFrames() const;
  int frameCount() const { return m_frames; }
  int currentFrame() const { return m_frame; }
  double currentTime() const { return m_time; }
  void seekFrame(int frame);
  void seekTime(double t);  // the frame nearest t (scene::nearestRow)
  void play();
  void pause();
  bool isPlaying() const;
  void setSpeed(double factor);
  double speed() const { return m_speed; }
  void resetCamera();  // Fit (Home): the user's orbit/pan/zoom undone, the run framed again
  // The sphere the default camera frames (over every frame of the run); not ok (with a reason
  // shown under the view) when there is nothing finite to frame or `_3DView` sets the camera.
  const scene::Framing& framing() const { return m_fit; }
  void setGridVisible(bool on);
  bool gridVisible() const;
  // Frame-exact export (as acumen-cli render --frames/--video): frame k shows the row nearest
  // t0 + k/fps, up to the end of the run, drawn at the view's size. Writes frame_00000.png...
  // into `dir`, and `dir`/video.mp4 when `video` (needs ffmpeg). Returns the frames written;
  // -1 with `error` on failure.
  int exportFrames(const QString& dir, double fps, bool video, QString* error);
  // The frame as drawn now (what Export PNG writes). Empty if nothing could be drawn.
  QImage currentImage() const;
  QString lastError() const { return m_error; }
  size_t shapeCount() const;
  SceneCanvas* canvas() const { return m_canvas; }
  QSlider* slider() const { return m_slider; }

 signals:
  void timeChanged(double t);
  void sceneError(const QString& message);

 private:
  friend class SceneCanvas;
  void renderFrame();
  void advance();
  void updateLabels();
  void updateFraming();
  void exportFrame();
  void exportAll();

  RunController* m_runner;
  SceneCanvas* m_canvas;
  QSlider* m_slider;
  QToolButton* m_playButton;
  QComboBox* m_speedBox;
  QCheckBox* m_loop;
  QCheckBox* m_axes;
  QCheckBox* m_grid;
  QLabel* m_timeLabel;
  QLabel* m_info;
  QTimer* m_timer;
  QElapsedTimer m_clock;
  int m_frames = 0;
  int m_frame = 0;
  double m_position = 0;  // fractional frame during playback
  double m_time = 0;
  double m_endTime = 0;
  double m_speed = 1;
  QString m_error;
  scene::Scene m_scene;
  scene::Framing m_fit;
  bool m_userMoved = false;  // orbit/pan/zoom since the last fit: the end of a run keeps it
};

// Draws the image and turns mouse drags into camera moves.
class SceneCanvas : public QWidget {
  Q_OBJECT
 public:
  explicit SceneCanvas(SceneView* owner);
  ~SceneCanvas() override;
  QImage draw(const scene::Scene& s, QSize size, const scene::Framing& fit, std::string* error);
  void resetCamera();
  const QImage& image() const { return m_image; }
  size_t shapeCount() const;

 protected:
  void paintEvent(QPaintEvent*) override;
  void resizeEvent(QResizeEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;

 private:
  friend class SceneView;
  SceneView* m_owner;
  std::unique_ptr<render::OffscreenRenderer> m_renderer;
  std::unique_ptr<render::SceneGraph> m_graph;
  osg::MatrixTransform* m_user = nullptr;  // owned by the OSG graph (ref-counted)
  QImage m_image;
  QPoint m_last;
  Qt::MouseButtons m_buttons;
  bool m_pan = false;
  double m_yaw = 0, m_pitch = 0, m_dolly = 0;
  double m_panX = 0, m_panY = 0;  // world units
  double m_distance = 6.9;        // eye to orbit centre in the last frame drawn
  scene::Framing m_extent;        // what the axes and the grid were last sized for
};

}  // namespace acumen::ide
