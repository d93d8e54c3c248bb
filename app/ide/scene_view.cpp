#include "app/ide/scene_view.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QProcess>
#include <QProgressDialog>
#include <QSlider>
#include <QStandardPaths>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include <osg/MatrixTransform>

#include "app/ide/run_controller.h"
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
  setToolTip(tr("Drag: orbit   Right or Shift drag: pan   Wheel: zoom   Double-click: reset"));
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

QImage SceneCanvas::draw(const scene::Scene& s, QSize size, std::string* error) {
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
  }
  if (!m_graph->update(s) && error && !m_graph->warnings().empty())
    *error = m_graph->warnings().back();
  m_graph->setAxesVisible(s.showAxes);
  // The user's orbit, pan and zoom act on the world, seen by the frame's own camera.
  scene::CameraPose pose = scene::cameraPose(s.camera);
  osg::Vec3d right(pose.right[0], pose.right[1], pose.right[2]);
  osg::Vec3d up(pose.up[0], pose.up[1], pose.up[2]);
  osg::Vec3d back(pose.back[0], pose.back[1], pose.back[2]);
  osg::Matrixd m = osg::Matrixd::rotate(m_yaw, osg::Vec3d(0, 0, 1)) *
                   osg::Matrixd::rotate(m_pitch, right) *
                   osg::Matrixd::translate(right * m_panX + up * m_panY + back * m_dolly);
  m_user->setMatrix(m);
  const render::Image& img = m_renderer->render(m_user, s.camera);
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
    double scale = 2.4 / std::max(1, height());
    m_panX += d.x() * scale;
    m_panY -= d.y() * scale;
  } else {
    m_yaw += d.x() * 0.01;
    m_pitch = std::clamp(m_pitch + d.y() * 0.01, -1.5, 1.5);
  }
  m_owner->renderFrame();
}

void SceneCanvas::mouseReleaseEvent(QMouseEvent*) {
  setCursor(Qt::OpenHandCursor);
}

void SceneCanvas::wheelEvent(QWheelEvent* e) {
  // Moves the world toward the eye (dolly); stops short of passing through it.
  double step = e->angleDelta().y() / 120.0 * 0.15;
  scene::CameraPose pose = scene::cameraPose(m_owner->m_scene.camera);
  double dist =
      std::sqrt(pose.eye[0] * pose.eye[0] + pose.eye[1] * pose.eye[1] + pose.eye[2] * pose.eye[2]);
  m_dolly = std::clamp(m_dolly + step * std::max(0.5, dist - m_dolly), -50.0 * std::max(1.0, dist),
                       std::max(0.0, dist - 0.2));
  m_owner->renderFrame();
}

void SceneCanvas::mouseDoubleClickEvent(QMouseEvent*) {
  resetCamera();
  m_owner->renderFrame();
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
    b->setIcon(style()->standardIcon(icon));
    b->setAutoRaise(true);
    return b;
  };
  m_playButton = tool(tr("Play / Pause (Space)"), QStyle::SP_MediaPlay);
  m_playButton->setShortcut(QKeySequence(Qt::Key_Space));
  QToolButton* stopButton =
      tool(tr("Stop playback and go back to the first frame"), QStyle::SP_MediaStop);
  QToolButton* home = tool(tr("Reset view (Home)"), QStyle::SP_DirHomeIcon);
  home->setShortcut(QKeySequence(Qt::Key_Home));
  QToolButton* png = tool(tr("Export this frame as PNG"), QStyle::SP_DialogSaveButton);
  QToolButton* all =
      tool(tr("Export all frames (PNG sequence, and a video when ffmpeg is installed)"),
           QStyle::SP_DirIcon);
  m_speedBox = new QComboBox;
  for (double s : kSpeeds) m_speedBox->addItem(QStringLiteral("%1x").arg(s), s);
  m_speedBox->setCurrentIndex(3);
  m_speedBox->setToolTip(tr("Playback speed (1x: the whole run takes endTime seconds)"));
  m_loop = new QCheckBox(tr("Loop"));
  m_axes = new QCheckBox(tr("Axis"));
  m_axes->setChecked(true);
  m_timeLabel = new QLabel;
  m_timeLabel->setMinimumWidth(110);
  m_info = new QLabel;
  m_info->setStyleSheet(QStringLiteral("color: #808080"));

  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(2, 0, 2, 0);
  bar->addWidget(m_axes);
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
  m_info->setText(frames ? tr("%1 frames").arg(frames) : QString());
  if (first || (frames > 0 && m_canvas->m_image.isNull())) renderFrame();
  if (frames == 0) m_canvas->update();
  updateLabels();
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
    if (!r) return;
    // Rows are in time order; several discrete rows may share one time: take the last.
    int lo = 0, hi = r->rowCount();
    while (lo < hi) {
      int mid = (lo + hi) / 2;
      if (r->time(mid) <= t)
        lo = mid + 1;
      else
        hi = mid;
    }
    frame = std::max(0, lo - 1);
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
  m_canvas->m_image = m_canvas->draw(m_scene, px, &renderError);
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

void SceneView::exportAll() {
  if (m_frames == 0) return;
  QString dir = QFileDialog::getExistingDirectory(this, tr("Folder for the frames"));
  if (dir.isEmpty()) return;
  pause();
  QProgressDialog progress(tr("Writing frames..."), tr("Cancel"), 0, m_frames, this);
  progress.setWindowModality(Qt::WindowModal);
  int keep = m_frame;
  int written = 0;
  for (int k = 0; k < m_frames && !progress.wasCanceled(); ++k) {
    seekFrame(k);
    if (!m_canvas->image().save(
            QDir(dir).filePath(QStringLiteral("frame_%1.png").arg(k, 5, 10, QLatin1Char('0')))))
      break;
    ++written;
    progress.setValue(k + 1);
  }
  seekFrame(keep);
  QString ffmpeg = QStandardPaths::findExecutable(QStringLiteral("ffmpeg"));
  QString note = tr("Wrote %1 frames to %2.").arg(written).arg(dir);
  if (written == m_frames && !ffmpeg.isEmpty()) {
    double fps = std::clamp((m_frames - 1) / std::max(1e-9, m_endTime), 1.0, 60.0);
    int rc = QProcess::execute(
        ffmpeg, {QStringLiteral("-y"), QStringLiteral("-loglevel"), QStringLiteral("error"),
                 QStringLiteral("-framerate"), QString::number(fps), QStringLiteral("-i"),
                 QDir(dir).filePath(QStringLiteral("frame_%05d.png")), QStringLiteral("-pix_fmt"),
                 QStringLiteral("yuv420p"), QStringLiteral("-vf"),
                 QStringLiteral("pad=ceil(iw/2)*2:ceil(ih/2)*2"),
                 QDir(dir).filePath(QStringLiteral("video.mp4"))});
    note += rc == 0 ? tr(" Video: video.mp4.") : tr(" ffmpeg failed to make a video.");
  } else if (ffmpeg.isEmpty()) {
    note += tr(" (Install ffmpeg to get a video too.)");
  }
  QMessageBox::information(this, tr("Acumen"), note);
}

}  // namespace acumen::ide
