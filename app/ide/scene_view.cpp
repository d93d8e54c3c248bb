#include "app/ide/scene_view.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QProcess>
#include <QProgressDialog>
#include <QShortcut>
#include <QSlider>
#include <QStandardPaths>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include <osg/MatrixTransform>

#include "app/ide/icons.h"
#include "app/ide/run_controller.h"
#include "core/scene/frame_time.h"
#include "render/offscreen.h"
#include "render/scene_graph.h"

namespace acumen::ide {
namespace {

constexpr double kSpeeds[] = {0.1, 0.25, 0.5, 1, 2, 4, 10};
constexpr int kTickMs = 33;

}  // namespace

// --- SceneCanvas -----------------------------------------------------------------------------

SceneCanvas::SceneCanvas(SceneView* owner) : QWidget(owner), m_owner(owner) {
  setMinimumSize(160, 120);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setCursor(Qt::OpenHandCursor);
  setFocusPolicy(Qt::StrongFocus);
  setToolTip(
      tr("Drag: orbit   Right or Shift drag: pan   Wheel: zoom   Double-click or Home: fit"));
}

SceneCanvas::~SceneCanvas() {
  if (m_user) m_user->unref();
}

size_t SceneCanvas::shapeCount() const {
  return m_graph ? m_graph->shapeCount() : 0;
}

void SceneCanvas::resetCamera() {
  m_yaw = m_pitch = m_dolly = m_panX = m_panY = 0;
}

QImage SceneCanvas::draw(const scene::Scene& s, QSize size, const scene::Framing& fit,
                         std::string* error) {
  size = size.expandedTo(QSize(16, 16));
  if (!m_renderer || m_renderer->width() != size.width() || m_renderer->height() != size.height()) {
    // A new context for a new size; the graph's GL objects belong to the old one, so the
    // graph is rebuilt as well (cheap: it is refilled from the scene below).
    if (m_user) m_user->unref();
    m_user = nullptr;
    m_graph.reset();
    m_renderer = std::make_unique<render::OffscreenRenderer>(size.width(), size.height());
    if (!m_renderer->ok()) {
      if (error) *error = m_renderer->error();
      m_renderer.reset();
      return {};
    }
    m_graph = std::make_unique<render::SceneGraph>();
    m_user = new osg::MatrixTransform;
    m_user->ref();
    m_user->addChild(m_graph->root());
    m_extent = scene::Framing{};
  }
  if (!m_graph->update(s) && error && !m_graph->warnings().empty())
    *error = m_graph->warnings().back();
  m_graph->setAxesVisible(s.showAxes);
  m_graph->setGridVisible(m_owner->gridVisible());
  if (fit.ok != m_extent.ok || fit.centre != m_extent.centre || fit.radius != m_extent.radius) {
    m_graph->setExtent(fit);
    m_extent = fit;
  }
  // The user's orbit, pan and zoom act on the world, seen by the frame's own camera; the orbit
  // turns about the framed centre (the origin for `_3DView` cameras, as in 2013).
  const bool fitted = fit.ok && !s.camera.custom;
  const double aspect = double(size.width()) / size.height();
  scene::CameraPose pose = scene::cameraPose(s.camera);
  osg::Vec3d right(pose.right[0], pose.right[1], pose.right[2]);
  osg::Vec3d up(pose.up[0], pose.up[1], pose.up[2]);
  osg::Vec3d back(pose.back[0], pose.back[1], pose.back[2]);
  osg::Vec3d pivot =
      fitted ? osg::Vec3d(fit.centre[0], fit.centre[1], fit.centre[2]) : osg::Vec3d();
  m_distance = fitted ? render::fitDistance(fit, aspect)
                      : osg::Vec3d(pose.eye[0], pose.eye[1], pose.eye[2]).length();
  osg::Matrixd m = osg::Matrixd::translate(-pivot) *
                   osg::Matrixd::rotate(m_yaw, osg::Vec3d(0, 0, 1)) *
                   osg::Matrixd::rotate(m_pitch, right) * osg::Matrixd::translate(pivot) *
                   osg::Matrixd::translate(right * m_panX + up * m_panY + back * m_dolly);
  m_user->setMatrix(m);
  const render::Image& img = m_renderer->render(m_user, s.camera, &fit);
  // RGBX: the frame is opaque; blended translucent shapes leave alpha < 1 in the buffer,
  // which must not let stale widget contents show through.
  QImage out(img.rgba.data(), img.width, img.height, img.width * 4, QImage::Format_RGBX8888);
  return out.copy();
}

void SceneCanvas::paintEvent(QPaintEvent*) {
  QPainter p(this);
  if (m_image.isNull()) {
    p.fillRect(rect(), QColor(0xcc, 0xcc, 0xcc));
    p.setPen(QColor(0x50, 0x50, 0x50));
    QString text = m_owner->m_error.isEmpty()
                       ? tr("No 3D frames yet.\nGive an object a _3D field and press Run.")
                       : m_owner->m_error;
    p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, text);
    return;
  }
  p.drawImage(rect(), m_image);
}

void SceneCanvas::resizeEvent(QResizeEvent*) {
  if (m_owner->hasFrames()) QTimer::singleShot(0, m_owner, [o = m_owner] { o->renderFrame(); });
}

void SceneCanvas::mousePressEvent(QMouseEvent* e) {
  m_last = e->position().toPoint();
  m_pan = e->button() == Qt::RightButton || e->button() == Qt::MiddleButton ||
          (e->modifiers() & Qt::ShiftModifier);
  setCursor(Qt::ClosedHandCursor);
}

void SceneCanvas::mouseMoveEvent(QMouseEvent* e) {
  if (!e->buttons()) return;
  QPoint d = e->position().toPoint() - m_last;
  m_last = e->position().toPoint();
  if (m_pan) {
    // World units per pixel in the plane of the orbit centre (45 degrees across the width).
    double scale = 2 * std::max(1e-9, m_distance - m_dolly) * 0.41421356 / std::max(1, width());
    m_panX += d.x() * scale;
    m_panY -= d.y() * scale;
  } else {
    m_yaw += d.x() * 0.01;
    m_pitch = std::clamp(m_pitch + d.y() * 0.01, -1.5, 1.5);
  }
  m_owner->m_userMoved = true;
  m_owner->renderFrame();
}

void SceneCanvas::mouseReleaseEvent(QMouseEvent*) {
  setCursor(Qt::OpenHandCursor);
}

void SceneCanvas::wheelEvent(QWheelEvent* e) {
  // Moves the world toward the eye (dolly); stops short of passing through the orbit centre.
  double step = e->angleDelta().y() / 120.0 * 0.15;
  double dist = m_distance;
  m_dolly =
      std::clamp(m_dolly + step * std::max(0.05 * dist, dist - m_dolly), -50.0 * dist, 0.97 * dist);
  m_owner->m_userMoved = true;
  m_owner->renderFrame();
}

void SceneCanvas::mouseDoubleClickEvent(QMouseEvent*) {
  m_owner->resetCamera();
}

// --- SceneView -------------------------------------------------------------------------------

SceneView::SceneView(RunController* runner, QWidget* parent) : QWidget(parent), m_runner(runner) {
  m_canvas = new SceneCanvas(this);
  m_slider = new QSlider(Qt::Horizontal);
  m_slider->setRange(0, 0);
  m_slider->setToolTip(tr("Drag to move to any frame"));
  auto tool = [this](const QString& tip, QStyle::StandardPixmap icon) {
    auto* b = new QToolButton;
    b->setToolTip(tip);
    if (icon != QStyle::SP_CustomBase) b->setIcon(style()->standardIcon(icon));
    b->setAutoRaise(true);
    return b;
  };
  m_playButton = tool(tr("Play / Pause (Space)"), QStyle::SP_MediaPlay);
  m_playButton->setShortcut(QKeySequence(Qt::Key_Space));
  QToolButton* stopButton =
      tool(tr("Stop playback and go back to the first frame"), QStyle::SP_MediaStop);
  QToolButton* home = tool(tr("Fit: frame the whole run and undo orbit, pan and zoom (Home)"),
                           QStyle::SP_CustomBase);
  home->setIcon(drawnIcon(DrawnIcon::FitScene));
  // Home frames the scene while the 3D view has the focus (in the editor it is Home).
  auto* fitKey = new QShortcut(QKeySequence(Qt::Key_Home), this, nullptr, nullptr,
                               Qt::WidgetWithChildrenShortcut);
  connect(fitKey, &QShortcut::activated, this, &SceneView::resetCamera);
  home->setObjectName(QStringLiteral("fitButton"));
  QToolButton* png = tool(tr("Export this frame as PNG"), QStyle::SP_DialogSaveButton);
  QToolButton* all = tool(
      tr("Export frames at a chosen rate (PNG sequence, and a video when ffmpeg is installed)"),
      QStyle::SP_CustomBase);
  all->setIcon(drawnIcon(DrawnIcon::FilmStrip));
  m_speedBox = new QComboBox;
  for (double s : kSpeeds) m_speedBox->addItem(QStringLiteral("%1x").arg(s), s);
  m_speedBox->setCurrentIndex(3);
  m_speedBox->setToolTip(tr("Playback speed (1x: the whole run takes endTime seconds)"));
  m_loop = new QCheckBox(tr("Loop"));
  m_axes = new QCheckBox(tr("Axis"));
  m_axes->setChecked(true);
  m_grid = new QCheckBox(tr("Grid"));
  m_grid->setToolTip(tr("A ground grid under the scene, spaced to its size"));
  m_timeLabel = new QLabel;
  m_timeLabel->setMinimumWidth(110);
  m_info = new QLabel;
  m_info->setStyleSheet(QStringLiteral("color: #808080"));

  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(2, 0, 2, 0);
  bar->addWidget(m_axes);
  bar->addWidget(m_grid);
  bar->addWidget(m_playButton);
  bar->addWidget(stopButton);
  bar->addWidget(m_speedBox);
  bar->addWidget(m_loop);
  bar->addWidget(m_slider, 1);
  bar->addWidget(m_timeLabel);
  bar->addWidget(home);
  bar->addWidget(png);
  bar->addWidget(all);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  layout->addWidget(m_canvas, 1);
  layout->addLayout(bar);
  layout->addWidget(m_info);

  m_timer = new QTimer(this);
  m_timer->setInterval(kTickMs);
  connect(m_timer, &QTimer::timeout, this, &SceneView::advance);
  connect(m_playButton, &QToolButton::clicked, this, [this] { isPlaying() ? pause() : play(); });
  connect(stopButton, &QToolButton::clicked, this, [this] {
    pause();
    seekFrame(0);
  });
  connect(home, &QToolButton::clicked, this, &SceneView::resetCamera);
  connect(png, &QToolButton::clicked, this, &SceneView::exportFrame);
  connect(all, &QToolButton::clicked, this, &SceneView::exportAll);
  connect(m_slider, &QSlider::valueChanged, this, [this](int v) {
    if (v != m_frame) seekFrame(v);
  });
  connect(m_speedBox, &QComboBox::currentIndexChanged, this, [this](int i) {
    m_speed = m_speedBox->itemData(i).toDouble();
    updateLabels();
  });
  connect(m_axes, &QCheckBox::toggled, this, [this] { renderFrame(); });
  connect(m_grid, &QCheckBox::toggled, this, [this] { renderFrame(); });
  updateLabels();
}

SceneView::~SceneView() = default;

bool SceneView::hasFrames() const {
  return m_frames > 0;
}
size_t SceneView::shapeCount() const {
  return m_canvas->shapeCount();
}
bool SceneView::isPlaying() const {
  return m_timer->isActive();
}

void SceneView::reset() {
  pause();
  m_frames = 0;
  m_frame = 0;
  m_position = 0;
  m_error.clear();
  m_canvas->m_image = QImage();
  m_slider->setRange(0, 0);
  m_fit = scene::Framing{};
  m_userMoved = false;
  m_canvas->resetCamera();
  refresh();
  m_canvas->update();
}

void SceneView::refresh() {
  int frames = 0;
  double t0 = 0, t1 = 0;
  {
    RunData::Reader r(m_runner->data());
    if (r && r->hasScene() && r->rowCount() > 0) {
      frames = r->rowCount();
      t0 = r->time(0);
      t1 = r->time(frames - 1);
    }
  }
  bool first = m_frames == 0 && frames > 0;
  if (frames < m_frames) {  // results were cleared
    m_frame = 0;
    m_position = 0;
    m_canvas->m_image = QImage();
  }
  m_frames = frames;
  m_endTime = t1 - t0;
  m_slider->blockSignals(true);
  m_slider->setRange(0, std::max(0, frames - 1));
  m_slider->setValue(m_frame);
  m_slider->blockSignals(false);
  if (frames == 0 || m_fit.ok || m_fit.why.empty())
    m_info->setText(frames ? tr("%1 frames").arg(frames) : QString());
  if (first) updateFraming();  // the first frames framed at once; all of them at the end
  if (first || (frames > 0 && m_canvas->m_image.isNull())) renderFrame();
  if (frames == 0) m_canvas->update();
  updateLabels();
}

void SceneView::runFinished() {
  refresh();
  if (!m_userMoved && m_frames > 0) {
    updateFraming();
    renderFrame();
  }
}

void SceneView::updateFraming() {
  scene::Bounds b;
  {
    RunData::Reader r(m_runner->data());
    if (!r) return;
    b = r->sceneBounds();
  }
  m_fit = scene::framingOf(b);
  if (!m_fit.ok) {
    m_info->setText(
        tr("%1 frames. Default camera: %2.").arg(m_frames).arg(QString::fromStdString(m_fit.why)));
  }
}

void SceneView::setGridVisible(bool on) {
  m_grid->setChecked(on);
}

bool SceneView::gridVisible() const {
  return m_grid->isChecked();
}

void SceneView::seekFrame(int frame) {
  if (m_frames == 0) return;
  m_frame = std::clamp(frame, 0, m_frames - 1);
  m_position = m_frame;
  m_slider->blockSignals(true);
  m_slider->setValue(m_frame);
  m_slider->blockSignals(false);
  renderFrame();
}

void SceneView::seekTime(double t) {
  int frame = 0;
  {
    RunData::Reader r(m_runner->data());
    if (!r || r->rowCount() == 0) return;
    frame =
        static_cast<int>(scene::nearestRow(static_cast<size_t>(r->rowCount()), t,
                                           [&](size_t k) { return r->time(static_cast<int>(k)); }));
  }
  seekFrame(frame);
}

void SceneView::renderFrame() {
  if (m_frames == 0) return;
  std::string error;
  bool ok = false;
  {
    RunData::Reader r(m_runner->data());
    if (r && m_frame < r->rowCount()) {
      ok = r->sceneAt(m_frame, m_scene, &error);
      m_time = r->time(m_frame);
    }
  }
  if (!ok) {
    QString msg = QString::fromStdString(error);
    if (msg != m_error && !msg.isEmpty()) emit sceneError(msg);
    m_error = msg;
    m_canvas->m_image = QImage();
    m_canvas->update();
    return;
  }
  m_scene.showAxes = m_axes->isChecked();
  QSize px = m_canvas->size() * m_canvas->devicePixelRatioF();
  std::string renderError;
  m_canvas->m_image = m_canvas->draw(m_scene, px, m_fit, &renderError);
  if (m_canvas->m_image.isNull()) m_error = QString::fromStdString(renderError);
  m_canvas->update();
  updateLabels();
  emit timeChanged(m_time);
}

void SceneView::play() {
  if (m_frames == 0) return;
  if (m_frame >= m_frames - 1) seekFrame(0);
  m_clock.start();
  m_timer->start();
  m_playButton->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
}

void SceneView::pause() {
  m_timer->stop();
  m_playButton->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
}

void SceneView::setSpeed(double factor) {
  int best = 0;
  for (int i = 0; i < m_speedBox->count(); ++i)
    if (std::abs(kSpeeds[i] - factor) < std::abs(kSpeeds[best] - factor)) best = i;
  m_speedBox->setCurrentIndex(best);
}

void SceneView::resetCamera() {
  m_canvas->resetCamera();
  m_userMoved = false;
  updateFraming();
  renderFrame();
}

// 10.9: frames at a uniform rate, the whole animation taking endTime seconds at 1x.
void SceneView::advance() {
  double dt = m_clock.restart() / 1000.0;
  if (m_frames <= 1) return;
  double duration = m_endTime > 0 ? m_endTime : 1.0;
  m_position += dt * m_speed * (m_frames - 1) / duration;
  if (m_position >= m_frames - 1) {
    if (m_loop->isChecked()) {
      m_position = 0;
    } else {
      m_position = m_frames - 1;
      pause();
    }
  }
  int frame = static_cast<int>(m_position);
  if (frame != m_frame) {
    double keep = m_position;
    seekFrame(frame);
    m_position = keep;
  }
}

void SceneView::updateLabels() {
  m_timeLabel->setText(tr("Time: %1").arg(m_time, 0, 'f', 2));
}

QImage SceneView::currentImage() const {
  return m_canvas->image();
}

void SceneView::exportFrame() {
  if (m_canvas->image().isNull()) return;
  QString path = QFileDialog::getSaveFileName(this, tr("Export frame"),
                                              QStringLiteral("frame_%1.png").arg(m_time, 0, 'f', 2),
                                              tr("PNG images (*.png)"));
  if (!path.isEmpty() && !m_canvas->image().save(path, "PNG"))
    QMessageBox::warning(this, tr("Acumen"), tr("Cannot write %1").arg(path));
}

int SceneView::exportFrames(const QString& dir, double fps, bool video, QString* error) {
  auto fail = [&](const QString& why) {
    if (error) *error = why;
    return -1;
  };
  if (m_frames == 0) return fail(tr("there are no frames"));
  if (!(fps > 0) || fps > 10000) return fail(tr("the frame rate must be between 0 and 10000"));
  if (!QDir().mkpath(dir)) return fail(tr("cannot create %1").arg(dir));
  QString ffmpeg = video ? QStandardPaths::findExecutable(QStringLiteral("ffmpeg")) : QString();
  if (video && ffmpeg.isEmpty())
    return fail(tr("a video needs ffmpeg (Debian package ffmpeg); the PNG frames need not"));
  double t0 = 0, t1 = 0;
  {
    RunData::Reader r(m_runner->data());
    if (!r || r->rowCount() == 0) return fail(tr("there are no frames"));
    t0 = r->time(0);
    t1 = r->time(r->rowCount() - 1);
  }
  pause();
  const int keep = m_frame;
  // As acumen-cli render --fps: frame k at t0 + k/fps, up to the end of the run.
  const int count = static_cast<int>(std::floor((t1 - t0) * fps + 1e-9)) + 1;
  std::unique_ptr<QProgressDialog> progress;
  if (!qEnvironmentVariableIsSet("ACUMEN_NO_DIALOGS")) {
    progress =
        std::make_unique<QProgressDialog>(tr("Writing frames..."), tr("Cancel"), 0, count, this);
    progress->setWindowModality(Qt::WindowModal);
  }
  int written = 0;
  QString why;
  for (int k = 0; k < count; ++k) {
    if (progress && progress->wasCanceled()) {
      why = tr("cancelled");
      break;
    }
    seekTime(t0 + k / fps);
    QString file =
        QDir(dir).filePath(QStringLiteral("frame_%1.png").arg(k, 5, 10, QLatin1Char('0')));
    if (m_canvas->image().isNull() || !m_canvas->image().save(file, "PNG")) {
      why = m_canvas->image().isNull() ? m_error : tr("cannot write %1").arg(file);
      break;
    }
    ++written;
    if (progress) progress->setValue(k + 1);
  }
  seekFrame(keep);
  if (written < count)
    return fail(tr("wrote %1 of %2 frames: %3").arg(written).arg(count).arg(why));
  if (video) {
    int rc = QProcess::execute(
        ffmpeg, {QStringLiteral("-y"), QStringLiteral("-loglevel"), QStringLiteral("error"),
                 QStringLiteral("-framerate"), QString::number(fps, 'g', 10), QStringLiteral("-i"),
                 QDir(dir).filePath(QStringLiteral("frame_%05d.png")), QStringLiteral("-pix_fmt"),
                 QStringLiteral("yuv420p"), QStringLiteral("-vf"),
                 QStringLiteral("pad=ceil(iw/2)*2:ceil(ih/2)*2"),
                 QDir(dir).filePath(QStringLiteral("video.mp4"))});
    if (rc != 0) return fail(tr("ffmpeg failed to make the video (exit %1)").arg(rc));
  }
  return written;
}

void SceneView::exportAll() {
  if (m_frames == 0) return;
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Export frames"));
  auto* form = new QFormLayout(&dialog);
  auto* fps = new QDoubleSpinBox;
  fps->setRange(0.1, 240);
  fps->setDecimals(1);
  fps->setValue(25);
  fps->setSuffix(tr(" frames per simulated second"));
  form->addRow(tr("Rate:"), fps);
  auto* video = new QCheckBox(tr("Also make video.mp4 (ffmpeg)"));
  const bool haveFfmpeg = !QStandardPaths::findExecutable(QStringLiteral("ffmpeg")).isEmpty();
  video->setEnabled(haveFfmpeg);
  video->setChecked(haveFfmpeg);
  if (!haveFfmpeg) video->setToolTip(tr("Install ffmpeg (Debian package ffmpeg) to get a video"));
  form->addRow(video);
  auto* count = new QLabel;
  auto updateCount = [this, fps, count] {
    RunData::Reader r(m_runner->data());
    if (!r || r->rowCount() == 0) return;
    double span = r->time(r->rowCount() - 1) - r->time(0);
    count->setText(tr("%1 frames; at %2 fps the video lasts as long as the run (%3 s)")
                       .arg(static_cast<int>(std::floor(span * fps->value() + 1e-9)) + 1)
                       .arg(fps->value())
                       .arg(span, 0, 'g', 4));
  };
  updateCount();
  connect(fps, &QDoubleSpinBox::valueChanged, &dialog, updateCount);
  form->addRow(count);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  form->addRow(buttons);
  if (dialog.exec() != QDialog::Accepted) return;
  QString dir = QFileDialog::getExistingDirectory(this, tr("Folder for the frames"));
  if (dir.isEmpty()) return;
  QString error;
  int n = exportFrames(dir, fps->value(), video->isChecked(), &error);
  if (n < 0)
    QMessageBox::warning(this, tr("Acumen"), tr("Export failed: %1").arg(error));
  else
    QMessageBox::information(this, tr("Acumen"),
                             tr("Wrote %1 frames to %2%3.")
                                 .arg(n)
                                 .arg(dir)
                                 .arg(video->isChecked() ? tr(" and video.mp4") : QString()));
}

}  // namespace acumen::ide
