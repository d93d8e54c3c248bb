// The _3D tab (spec 10.9, 11.10): the frame of the current output row drawn by the same scene
// graph as the CLI (render/scene_graph.h) on a SceneSurface (scene_surface.h: the desktop's
// OpenGL in a QOpenGLWidget, or OSMesa images where there is no GL), with
// orbit (left drag), pan (right or Shift drag), zoom (wheel), Fit (Home), and a playback bar:
// play/pause, stop, speed 0.1x-10x, loop, axes, grid, a slider that scrubs to any frame, time
// label, export of the current frame (PNG) and of frames at a chosen rate (PNGs and a video).
// Without `_3DView` the camera frames everything the run shows (issue 14). While comparing
// semantics the other runs are drawn as ghosted copies in the same scene (setComparison).
#pragma once

#include <QColor>
#include <QElapsedTimer>
#include <QImage>
#include <QVector>
#include <QWidget>
#include <memory>

#include "app/ide/scene_surface.h"
#include "core/scene/bounds.h"
#include "core/scene/scene.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QSlider;
class QStackedLayout;
class QTimer;
class QToolButton;

namespace acumen::ide {

class RunController;

class SceneView : public QWidget {
  Q_OBJECT
 public:
  // `renderer`: Auto picks OpenGL when the system has it, else the software path with a
  // message under the view (see lastError/rendererDescription).
  explicit SceneView(RunController* runner, QWidget* parent = nullptr,
                     Renderer renderer = defaultRenderer());
  // The renderer new views use (main.cpp sets Software for --software-3d).
  static Renderer defaultRenderer();
  static void setDefaultRenderer(Renderer r);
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
  size_t shapeCount() const;  // shapes drawn, ghosts included
  QWidget* canvas() const { return m_surface->widget(); }
  QSlider* slider() const { return m_slider; }
  bool usesOpenGL() const { return m_renderer == Renderer::OpenGL; }
  // "OpenGL 4.5 ...: llvmpipe ..." or "software (OSMesa ...)", and why when it fell back.
  QString rendererDescription() const;

  // Compare with... (issue 14 item 4): the runs of the other semantics drawn in the same scene
  // as ghosted copies (translucent, tinted in the run's plot colour) at the main run's time
  // cursor, with a legend over the view. A run that ended early (an error) shows no ghost past
  // its last row. An empty list ends the comparison.
  struct Ghost {
    QString label;
    QColor colour;
    const RunController* runner = nullptr;
  };
  void setComparison(const QString& primaryLabel, const QColor& primaryColour,
                     const QVector<Ghost>& ghosts);
  int ghostCount() const { return static_cast<int>(m_ghosts.size()); }
  QLabel* legend() const { return m_legend; }
  QLabel* info() const { return m_info; }  // under the view: frames, the default camera's why
  // A compared run has new rows or ended: redraw (coalesced) and, at its end, frame again.
  void ghostsChanged(bool finished);
  // How a ghost's shapes are drawn: the colour mixed toward the run's colour, and blended.
  static constexpr double kGhostTint = 0.75;
  static constexpr float kGhostOpacity = 0.55f;

 signals:
  void timeChanged(double t);
  void sceneError(const QString& message);

 private:
  bool eventFilter(QObject* o, QEvent* e) override;
  void renderFrame();
  void addGhosts();
  void updateLegend();
  void showPlaceholder();
  void advance();
  void updateLabels();
  void updateFraming();
  void exportFrame();
  void exportAll();

  RunController* m_runner;
  Renderer m_renderer;
  QString m_rendererWhy;    // why the software path is used; empty for OpenGL
  SceneSurface* m_surface;  // owned by its widget, a child of this view
  QLabel* m_placeholder;    // "No 3D frames yet" or the error, in place of the surface
  QStackedLayout* m_stack;
  QLabel* m_legend;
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
  bool m_drawn = false;      // a frame is on the surface
  Orbit m_orbit;
  QPoint m_last;
  bool m_pan = false;
  QString m_primaryLabel;
  QColor m_primaryColour;
  QVector<Ghost> m_ghosts;
  size_t m_ghostShapes = 0;
  QTimer* m_ghostTimer;
};

}  // namespace acumen::ide
