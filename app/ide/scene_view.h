// The _3D tab (spec 10.9, 11.10): the frame of the current output row drawn by the same render
// layer as the CLI (render/scene_graph.h + render/offscreen.h, OSMesa), shown in a widget, with
// orbit (left drag), pan (right or Shift drag), zoom (wheel), reset view, and a playback bar:
// play/pause, stop, speed 0.1x-10x, loop, axes, a slider that scrubs to any frame, time label,
// export of the current frame (PNG) and of all frames (numbered PNGs, or a video with ffmpeg).
#pragma once

#include <QElapsedTimer>
#include <QImage>
#include <QWidget>
#include <memory>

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

  void reset();    // a new run
  void refresh();  // more rows arrived
  bool hasFrames() const;
  int frameCount() const { return m_frames; }
  int currentFrame() const { return m_frame; }
  double currentTime() const { return m_time; }
  void seekFrame(int frame);
  void seekTime(double t);  // the last frame at or before t
  void play();
  void pause();
  bool isPlaying() const;
  void setSpeed(double factor);
  double speed() const { return m_speed; }
  void resetCamera();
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
  void exportFrame();
  void exportAll();

  RunController* m_runner;
  SceneCanvas* m_canvas;
  QSlider* m_slider;
  QToolButton* m_playButton;
  QComboBox* m_speedBox;
  QCheckBox* m_loop;
  QCheckBox* m_axes;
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
};

// Draws the image and turns mouse drags into camera moves.
class SceneCanvas : public QWidget {
  Q_OBJECT
 public:
  explicit SceneCanvas(SceneView* owner);
  ~SceneCanvas() override;
  QImage draw(const scene::Scene& s, QSize size, std::string* error);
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
  double m_panX = 0, m_panY = 0;
};

}  // namespace acumen::ide
