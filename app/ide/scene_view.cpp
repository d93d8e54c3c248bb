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

#include <QStackedLayout>

#include "app/ide/icons.h"
#include "app/ide/run_controller.h"
#include "core/scene/frame_time.h"

namespace acumen::ide {
namespace {

constexpr double kSpeeds[] = {0.1, 0.25, 0.5, 1, 2, 4, 10};
constexpr int kTickMs = 33;
Renderer g_defaultRenderer = Renderer::Auto;

QString placeholderText(const QString& error) {
  return error.isEmpty()
             ? SceneView::tr("No 3D frames yet.\nGive an object a _3D field and press Run.")
             : error;
}

}  // namespace

Renderer SceneView::defaultRenderer() {
  return g_defaultRenderer;
}
void SceneView::setDefaultRenderer(Renderer r) {
  g_defaultRenderer = r;
}

// --- the mouse: orbit, pan, zoom (the same on either surface) -------------------------------

bool SceneView::eventFilter(QObject* o, QEvent* e) {
  if (o != m_surface->widget()) return QWidget::eventFilter(o, e);
  QWidget* w = m_surface->widget();
  switch (e->type()) {
    case QEvent::MouseButtonPress: {
      auto* me = static_cast<QMouseEvent*>(e);
      m_last = me->position().toPoint();
      m_pan = me->button() == Qt::RightButton || me->button() == Qt::MiddleButton ||
              (me->modifiers() & Qt::ShiftModifier);
      w->setCursor(Qt::ClosedHandCursor);
      return true;
    }
    case QEvent::MouseMove: {
      auto* me = static_cast<QMouseEvent*>(e);
      if (!me->buttons()) return false;
      QPoint d = me->position().toPoint() - m_last;
      m_last = me->position().toPoint();
      if (m_pan) {
        // World units per pixel in the plane of the orbit centre (45 degrees across the width).
        double dist = m_surface->eyeDistance();
        double scale =
            2 * std::max(1e-9, dist - m_orbit.dolly) * 0.41421356 / std::max(1, w->width());
        m_orbit.panX += d.x() * scale;
        m_orbit.panY -= d.y() * scale;
      } else {
        m_orbit.yaw += d.x() * 0.01;
        m_orbit.pitch = std::clamp(m_orbit.pitch + d.y() * 0.01, -1.5, 1.5);
      }
      m_userMoved = true;
      renderFrame();
      return true;
    }
    case QEvent::MouseButtonRelease:
      w->setCursor(Qt::OpenHandCursor);
      return true;
    case QEvent::Wheel: {
      // Moves the world toward the eye (dolly); stops short of passing through the orbit centre.
      auto* we = static_cast<QWheelEvent*>(e);
      double step = we->angleDelta().y() / 120.0 * 0.15;
      double dist = m_surface->eyeDistance();
      m_orbit.dolly = std::clamp(m_orbit.dolly + step * std::max(0.05 * dist, dist - m_orbit.dolly),
                                 -50.0 * dist, 0.97 * dist);
      m_userMoved = true;
      renderFrame();
      return true;
    }
    case QEvent::MouseButtonDblClick:
      resetCamera();
      return true;
    default:
      return false;
  }
}

// --- SceneView -------------------------------------------------------------------------------

SceneView::SceneView(RunController* runner, QWidget* parent, Renderer renderer)
    : QWidget(parent), m_runner(runner) {
  m_renderer = chooseRenderer(renderer, &m_rendererWhy);
  if (m_renderer == Renderer::OpenGL) m_rendererWhy.clear();
  m_surface = makeSurface(m_renderer, this);
  QWidget* canvas = m_surface->widget();
  canvas->setCursor(Qt::OpenHandCursor);
  canvas->setFocusPolicy(Qt::StrongFocus);
  canvas->setToolTip(
      tr("Drag: orbit   Right or Shift drag: pan   Wheel: zoom   Double-click or Home: fit"));
  canvas->installEventFilter(this);
  auto* placeholder = new QLabel;
  placeholder->setAlignment(Qt::AlignCenter);
  placeholder->setWordWrap(true);
  placeholder->setAutoFillBackground(true);
  placeholder->setStyleSheet(QStringLiteral("background: #cccccc; color: #505050"));
  placeholder->setMinimumSize(160, 120);
  m_placeholder = placeholder;
  m_legend = new QLabel(canvas);
  m_legend->setObjectName(QStringLiteral("compareLegend"));
  m_legend->setStyleSheet(QStringLiteral(
      "background: rgba(255, 255, 255, 200); border: 1px solid #a0a0a0; padding: 3px"));
  m_legend->move(8, 8);
  m_legend->hide();
  m_ghostTimer = new QTimer(this);
  m_ghostTimer->setSingleShot(true);
  m_ghostTimer->setInterval(100);
  connect(m_ghostTimer, &QTimer::timeout, this, [this] {
    if (!isPlaying()) renderFrame();
  });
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
  m_stack = new QStackedLayout;
  m_stack->addWidget(m_placeholder);
  m_stack->addWidget(canvas);
  layout->addLayout(m_stack, 1);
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
  m_placeholder->setText(placeholderText(m_error));
  if (!m_rendererWhy.isEmpty() && renderer != Renderer::Software) {
    m_info->setText(tr("No usable OpenGL (%1): the 3D view draws with the software renderer "
                       "(OSMesa), more slowly.")
                        .arg(m_rendererWhy));
  }
}

QString SceneView::rendererDescription() const {
  QString d = m_surface->description();
  if (d.isEmpty()) d = m_renderer == Renderer::OpenGL ? tr("OpenGL") : tr("software (OSMesa)");
  return m_rendererWhy.isEmpty() ? d : tr("%1; %2").arg(d, m_rendererWhy);
}

SceneView::~SceneView() = default;

bool SceneView::hasFrames() const {
  return m_frames > 0;
}
size_t SceneView::shapeCount() const {
  return m_drawn ? m_surface->shapeCount() : 0;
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
  m_drawn = false;
  m_slider->setRange(0, 0);
  m_fit = scene::Framing{};
  m_userMoved = false;
  m_orbit = Orbit{};
  refresh();
  if (!m_drawn) showPlaceholder();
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
    m_drawn = false;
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
  if (first || (frames > 0 && !m_drawn)) renderFrame();
  if (frames == 0) showPlaceholder();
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
  for (const Ghost& g : m_ghosts) {  // the compared runs share the view: frame them all
    RunData::Reader r(g.runner->data());
    if (r && r->hasScene()) b.add(r->sceneBounds());
  }
  m_fit = scene::framingOf(b);
  // The reason of an earlier fit goes when this one succeeds (the first rows of a 2013 model
  // show no shapes yet: their _3D fields are still the initial []).
  m_info->setText(m_fit.ok ? tr("%1 frames").arg(m_frames)
                           : tr("%1 frames. Default camera: %2.")
                                 .arg(m_frames)
                                 .arg(QString::fromStdString(m_fit.why)));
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
    m_drawn = false;
    showPlaceholder();
    return;
  }
  m_scene.showAxes = m_axes->isChecked();
  addGhosts();
  m_surface->showFrame(FrameSpec{m_scene, m_fit, m_orbit, m_grid->isChecked()});
  m_drawn = true;
  m_error = m_surface->error();
  if (m_stack->currentIndex() != 1) m_stack->setCurrentIndex(1);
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
  m_orbit = Orbit{};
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
  return m_drawn ? m_surface->grab() : QImage();
}

void SceneView::exportFrame() {
  QImage image = currentImage();
  if (image.isNull()) return;
  QString path = QFileDialog::getSaveFileName(this, tr("Export frame"),
                                              QStringLiteral("frame_%1.png").arg(m_time, 0, 'f', 2),
                                              tr("PNG images (*.png)"));
  if (!path.isEmpty() && !image.save(path, "PNG"))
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
    const QImage image = currentImage();
    if (image.isNull() || !image.save(file, "PNG")) {
      why = image.isNull() ? m_error : tr("cannot write %1").arg(file);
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

void SceneView::showPlaceholder() {
  m_placeholder->setText(placeholderText(m_error));
  m_stack->setCurrentIndex(0);
}

// --- Compare with...: the other runs as ghosts ----------------------------------------------

void SceneView::setComparison(const QString& primaryLabel, const QColor& primaryColour,
                              const QVector<Ghost>& ghosts) {
  m_primaryLabel = primaryLabel;
  m_primaryColour = primaryColour;
  m_ghosts = ghosts;
  updateLegend();
  if (m_frames > 0) {
    if (!m_userMoved) updateFraming();
    renderFrame();
  }
}

void SceneView::ghostsChanged(bool finished) {
  if (m_ghosts.isEmpty()) return;
  if (finished && !m_userMoved && m_frames > 0) updateFraming();
  m_ghostTimer->start();
}

void SceneView::updateLegend() {
  if (m_ghosts.isEmpty()) {
    m_legend->hide();
    return;
  }
  auto swatch = [](const QColor& c) {
    return QStringLiteral("<span style=\"color:%1\">&#9632;</span>").arg(c.name());
  };
  QString html = swatch(m_primaryColour) +
                 QStringLiteral(" <b>%1</b> %2").arg(m_primaryLabel.toHtmlEscaped(), tr("solid"));
  for (const Ghost& g : m_ghosts)
    html += QStringLiteral("<br>") + swatch(g.colour) +
            QStringLiteral(" <b>%1</b> %2").arg(g.label.toHtmlEscaped(), tr("ghost"));
  m_legend->setText(html);
  m_legend->adjustSize();
  m_legend->show();
  m_legend->raise();
}

// Each compared run's frame at the main run's time joins the scene: the same shapes, tinted
// toward the run's colour and blended, under object keys of their own (the high bits name the
// run, so a ghost never takes the node of a main-run shape).
void SceneView::addGhosts() {
  m_ghostShapes = 0;
  scene::Scene other;
  std::string error;
  for (int k = 0; k < m_ghosts.size() && k < 15; ++k) {
    const Ghost& g = m_ghosts[k];
    RunData::Reader r(g.runner->data());
    if (!r || !r->hasScene() || r->rowCount() == 0) continue;
    const int rows = r->rowCount();
    const double first = r->time(0), last = r->time(rows - 1);
    const double step = rows > 1 ? (last - first) / (rows - 1) : 0;
    if (m_time > last + 0.5 * step + 1e-12) continue;  // that run ended before this time
    const auto row = static_cast<int>(scene::nearestRow(
        static_cast<size_t>(rows), m_time, [&](size_t i) { return r->time(static_cast<int>(i)); }));
    if (!r->sceneAt(row, other, &error)) continue;
    const uint32_t tag = static_cast<uint32_t>(k + 1) << 27;
    const double tint[3] = {g.colour.redF(), g.colour.greenF(), g.colour.blueF()};
    for (scene::Shape sh : other.shapes) {
      sh.id.object = (sh.id.object & ((1u << 27) - 1)) | tag;
      for (int c = 0; c < 3; ++c)
        sh.colour[c] = (1 - kGhostTint) * sh.colour[c] + kGhostTint * tint[c];
      sh.opacity = kGhostOpacity;
      m_scene.shapes.push_back(std::move(sh));
      ++m_ghostShapes;
    }
  }
}

}  // namespace acumen::ide
