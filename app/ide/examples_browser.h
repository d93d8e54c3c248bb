// The examples browser (issue 14 item 7, File > Examples...): every model under examples/ as a
// thumbnail with its name and first comment line; double-click (or Open) opens it. Thumbnails
// are rendered offscreen by `acumen-cli render FILE --at END --size WxH` (the CLI's one render
// pipeline, OSMesa, in a child process: a model that loops or crashes cannot hurt the IDE), one
// at a time in the background, and cached as PNG under the user's cache folder, keyed by the
// file's content; opening the browser never waits for a render. A model without `_3D` gets a
// card with its name instead of an empty scene.
#pragma once

#include <QDialog>
#include <QHash>
#include <QImage>
#include <QPointer>
#include <QProcess>
#include <QStringList>

class QListWidget;
class QListWidgetItem;

class QTimer;

namespace acumen::ide {

class ThumbnailRenderer : public QObject {
  Q_OBJECT
 public:
  static constexpr QSize kSize{240, 180};
  static constexpr int kTimeoutMs = 30000;  // a model that runs longer gets a card

  // `cacheDir` empty: <user cache>/thumbnails.
  explicit ThumbnailRenderer(QString cacheDir = QString(), QObject* parent = nullptr);
  ~ThumbnailRenderer() override;

  QString cacheDir() const { return m_cacheDir; }
  // The cached thumbnail of `path`'s current content, or a null image.
  QImage cached(const QString& path) const;
  // Queues `path` (rendered after those queued before it); ready() follows.
  void request(const QString& path);
  int pending() const { return static_cast<int>(m_queue.size()) + (m_process ? 1 : 0); }
  int rendered() const { return m_rendered; }  // renders run (not served from the cache)
  // The `acumen-cli` that renders: beside the IDE, else the build tree's.
  static QString cliPath();

 signals:
  void ready(const QString& path, const QImage& image);

 private:
  QString cacheFile(const QString& path) const;
  void next();
  void finish(const QImage& image);
  QImage card(const QString& path, const QString& note) const;

  QString m_cacheDir;
  QStringList m_queue;
  QString m_current;
  QPointer<QProcess> m_process;
  QTimer* m_timeout;
  int m_rendered = 0;
};

class ExamplesBrowser : public QDialog {
  Q_OBJECT
 public:
  ExamplesBrowser(const QString& examplesDir, QWidget* parent = nullptr,
                  const QString& cacheDir = QString());
  QListWidget* list() const { return m_list; }
  ThumbnailRenderer* renderer() const { return m_renderer; }
  // The item of a model, by file name ("bouncing_ball.acm").
  QListWidgetItem* item(const QString& fileName) const;
  bool hasThumbnail(const QString& fileName) const;
  QImage thumbnail(const QString& fileName) const;

 signals:
  void exampleChosen(const QString& path);

 private:
  QListWidget* m_list;
  ThumbnailRenderer* m_renderer;
  QHash<QString, QListWidgetItem*> m_items;  // by path
  QHash<QString, QImage> m_thumbs;           // by path
};

}  // namespace acumen::ide
