// The core header before any Qt header (Qt's `slots` macro, see model_checker.cpp).
#include "core/lang/parser.h"

#include "app/ide/examples_browser.h"

#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDialogButtonBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QProcess>
#include <QPushButton>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTimer>
#include <QVBoxLayout>

namespace acumen::ide {

namespace {

constexpr const char* kCacheVersion = "thumbnail-v1";

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

// Does the model draw anything? `_3D` outside comments (a model without it renders only axes).
bool mentions3D(const QByteArray& text) {
  QString s = QString::fromUtf8(text);
  s.remove(QRegularExpression(QStringLiteral("/\\*.*?\\*/"),
                              QRegularExpression::DotMatchesEverythingOption));
  s.remove(QRegularExpression(QStringLiteral("//[^\n]*")));
  return s.contains(QRegularExpression(QStringLiteral("\\b_3D\\b")));
}

// The model's first comment line: what the browser shows under the name.
QString summary(const QByteArray& text) {
  for (const QString& line : QString::fromUtf8(text).split('\n')) {
    QString t = line.trimmed();
    if (t.startsWith(QStringLiteral("#"))) continue;  // #semantics
    if (t.startsWith(QStringLiteral("//"))) return t.mid(2).trimmed();
    if (!t.isEmpty()) break;
  }
  return QString();
}

QPixmap placeholder(const QString& text) {
  QPixmap p(ThumbnailRenderer::kSize);
  p.fill(QColor(232, 232, 236));
  QPainter g(&p);
  g.setPen(QColor(120, 120, 130));
  g.drawRect(p.rect().adjusted(0, 0, -1, -1));
  g.drawText(p.rect(), Qt::AlignCenter, text);
  return p;
}

}  // namespace

// --- ThumbnailRenderer --------------------------------------------------------------------

ThumbnailRenderer::ThumbnailRenderer(QString cacheDir, QObject* parent)
    : QObject(parent), m_cacheDir(std::move(cacheDir)) {
  if (m_cacheDir.isEmpty())
    m_cacheDir = QStandardPaths::writableLocation(QStandardPaths::CacheLocation) +
                 QStringLiteral("/thumbnails");
  m_timeout = new QTimer(this);
  m_timeout->setSingleShot(true);
  m_timeout->setInterval(kTimeoutMs);
  connect(m_timeout, &QTimer::timeout, this, [this] {
    if (!m_process) return;
    QProcess* p = m_process;
    p->disconnect(this);
    p->kill();
    p->waitForFinished(2000);
    p->deleteLater();
    m_process = nullptr;
    finish(card(m_current, tr("takes longer than %1 s to run").arg(kTimeoutMs / 1000)));
  });
}

ThumbnailRenderer::~ThumbnailRenderer() {
  if (m_process) {
    m_process->disconnect(this);
    m_process->kill();
    m_process->waitForFinished(2000);
  }
}

QString ThumbnailRenderer::cliPath() {
  QString beside = QCoreApplication::applicationDirPath() + QStringLiteral("/acumen-cli");
  if (QFileInfo(beside).isExecutable()) return beside;
#ifdef ACUMEN_BUILD_CLI
  if (QFileInfo(QStringLiteral(ACUMEN_BUILD_CLI)).isExecutable())
    return QStringLiteral(ACUMEN_BUILD_CLI);
#endif
  return QStringLiteral("acumen-cli");  // from PATH
}

QString ThumbnailRenderer::cacheFile(const QString& path) const {
  QCryptographicHash h(QCryptographicHash::Sha1);
  h.addData(readAll(path));
  h.addData(QByteArray(kCacheVersion));
  h.addData(QByteArray::number(kSize.width()) + 'x' + QByteArray::number(kSize.height()));
  return m_cacheDir + QLatin1Char('/') + QString::fromLatin1(h.result().toHex()) +
         QStringLiteral(".png");
}

QImage ThumbnailRenderer::cached(const QString& path) const {
  QString f = cacheFile(path);
  return QFileInfo::exists(f) ? QImage(f) : QImage();
}

void ThumbnailRenderer::request(const QString& path) {
  if (m_queue.contains(path) || (m_process && m_current == path)) return;
  m_queue << path;
  QTimer::singleShot(0, this, &ThumbnailRenderer::next);
}

QImage ThumbnailRenderer::card(const QString& path, const QString& note) const {
  QImage img(kSize, QImage::Format_RGB32);
  img.fill(QColor(236, 240, 246));
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  p.setPen(QColor(150, 160, 180));
  p.drawRect(img.rect().adjusted(0, 0, -1, -1));
  QFont f = p.font();
  f.setPixelSize(18);
  f.setBold(true);
  p.setFont(f);
  p.setPen(QColor(40, 50, 70));
  QRect r = img.rect().adjusted(12, 12, -12, -12);
  p.drawText(r, Qt::AlignTop | Qt::AlignHCenter | Qt::TextWordWrap,
             QFileInfo(path).completeBaseName());
  f.setPixelSize(13);
  f.setBold(false);
  p.setFont(f);
  p.setPen(QColor(90, 100, 120));
  p.drawText(r, Qt::AlignBottom | Qt::AlignHCenter | Qt::TextWordWrap, note);
  return img;
}

void ThumbnailRenderer::next() {
  if (m_process || m_queue.isEmpty()) return;
  m_current = m_queue.takeFirst();
  QByteArray text = readAll(m_current);
  if (!mentions3D(text)) {
    finish(card(m_current, tr("no _3D scene: open it to see its plot")));
    return;
  }
  QDir().mkpath(m_cacheDir);
  QString out = cacheFile(m_current) + QStringLiteral(".part.png");
  auto* p = new QProcess(this);
  m_process = p;
  p->setProcessChannelMode(QProcess::SeparateChannels);
  connect(p, &QProcess::finished, this, [this, p, out](int code, QProcess::ExitStatus st) {
    m_timeout->stop();
    // The first line of the error, "file.acm:4:1: error: ..." without the folder.
    QString err = QString::fromUtf8(p->readAllStandardError()).section('\n', 0, 0);
    err.replace(m_current, QFileInfo(m_current).fileName());
    p->deleteLater();
    m_process = nullptr;
    QImage img;
    if (st == QProcess::NormalExit && code == 0) img = QImage(out);
    QFile::remove(out);
    finish(img.isNull() ? card(m_current, err.isEmpty() ? tr("could not be rendered") : err) : img);
  });
  connect(p, &QProcess::errorOccurred, this, [this, p](QProcess::ProcessError e) {
    if (e != QProcess::FailedToStart) return;
    m_timeout->stop();
    p->deleteLater();
    m_process = nullptr;
    finish(card(m_current, tr("acumen-cli not found")));
  });
  // The frame at the end of the run (--at past the end picks the last row).
  p->start(cliPath(),
           {QStringLiteral("render"), m_current, QStringLiteral("--at"), QStringLiteral("1e9"),
            QStringLiteral("--out"), out, QStringLiteral("--size"),
            QStringLiteral("%1x%2").arg(kSize.width()).arg(kSize.height())});
  m_timeout->start();
}

void ThumbnailRenderer::finish(const QImage& image) {
  QDir().mkpath(m_cacheDir);
  image.save(cacheFile(m_current));
  ++m_rendered;
  emit ready(m_current, image);
  QTimer::singleShot(0, this, &ThumbnailRenderer::next);
}

// --- ExamplesBrowser ----------------------------------------------------------------------

ExamplesBrowser::ExamplesBrowser(const QString& examplesDir, QWidget* parent,
                                 const QString& cacheDir)
    : QDialog(parent) {
  setWindowTitle(tr("Examples"));
  resize(1000, 720);
  m_renderer = new ThumbnailRenderer(cacheDir, this);
  auto* layout = new QVBoxLayout(this);
  auto* intro = new QLabel(tr("The models of %1. Double-click one to open it; thumbnails show "
                              "the end of each run and are drawn in the background.")
                               .arg(QDir::toNativeSeparators(examplesDir)));
  intro->setWordWrap(true);
  layout->addWidget(intro);
  m_list = new QListWidget;
  m_list->setViewMode(QListView::IconMode);
  m_list->setIconSize(ThumbnailRenderer::kSize);
  m_list->setGridSize(ThumbnailRenderer::kSize + QSize(24, 56));
  m_list->setResizeMode(QListView::Adjust);
  m_list->setMovement(QListView::Static);
  m_list->setWordWrap(true);
  m_list->setUniformItemSizes(true);
  layout->addWidget(m_list, 1);
  auto* buttons = new QDialogButtonBox;
  QPushButton* open = buttons->addButton(tr("&Open"), QDialogButtonBox::AcceptRole);
  buttons->addButton(QDialogButtonBox::Close);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto choose = [this](QListWidgetItem* it) {
    if (!it) return;
    emit exampleChosen(it->data(Qt::UserRole).toString());
    accept();
  };
  connect(open, &QPushButton::clicked, this, [this, choose] { choose(m_list->currentItem()); });
  connect(m_list, &QListWidget::itemActivated, this, choose);
  connect(m_renderer, &ThumbnailRenderer::ready, this,
          [this](const QString& path, const QImage& img) {
            m_thumbs.insert(path, img);
            if (QListWidgetItem* it = m_items.value(path)) it->setIcon(QPixmap::fromImage(img));
          });

  // The cached thumbnails at once; the others queued, in the order shown.
  QDir dir(examplesDir);
  const QPixmap waiting = placeholder(tr("rendering..."));
  for (const QFileInfo& fi :
       dir.entryInfoList({QStringLiteral("*.acm")}, QDir::Files, QDir::Name | QDir::IgnoreCase)) {
    QString path = fi.absoluteFilePath();
    QByteArray text = readAll(path);
    auto* it = new QListWidgetItem(fi.completeBaseName(), m_list);
    it->setData(Qt::UserRole, path);
    QString about = summary(text);
    // Both dialects side by side (issue 12 item 9): the tooltip says which one a model uses.
    FileHeader header = readFileHeader(SourceFile(
        path.toStdString(), std::string(text.constData(), static_cast<size_t>(text.size()))));
    QString dialect = header.dialect == Dialect::Acumen2015
                          ? tr("2015 dialect, model ... initially ... always")
                          : tr("2013 dialect, class ... end");
    it->setToolTip(fi.fileName() + QStringLiteral(" (") + dialect + QStringLiteral(")") +
                   (about.isEmpty() ? QString() : QStringLiteral(": ") + about));
    m_items.insert(path, it);
    QImage img = m_renderer->cached(path);
    if (!img.isNull()) {
      m_thumbs.insert(path, img);
      it->setIcon(QPixmap::fromImage(img));
    } else {
      it->setIcon(waiting);
      m_renderer->request(path);
    }
  }
}

QListWidgetItem* ExamplesBrowser::item(const QString& fileName) const {
  for (auto it = m_items.cbegin(); it != m_items.cend(); ++it)
    if (QFileInfo(it.key()).fileName() == fileName) return it.value();
  return nullptr;
}

bool ExamplesBrowser::hasThumbnail(const QString& fileName) const {
  return !thumbnail(fileName).isNull();
}

QImage ExamplesBrowser::thumbnail(const QString& fileName) const {
  for (auto it = m_thumbs.cbegin(); it != m_thumbs.cend(); ++it)
    if (QFileInfo(it.key()).fileName() == fileName) return it.value();
  return QImage();
}

}  // namespace acumen::ide
