// The file browser (spec 11.7): folders plus .acm and README files, sorted by name ignoring
// case, rooted at examples/. Left on a top-level entry moves the root up; Right on an
// expanded folder makes it the root.
#pragma once

#include <QWidget>

class QCheckBox;
class QFileSystemModel;
class QTreeView;

namespace acumen::ide {

class FileBrowser : public QWidget {
  Q_OBJECT
 public:
  explicit FileBrowser(QWidget* parent = nullptr);

  void setRoot(const QString& dir);
  QString root() const;
  void follow(const QString& file);  // select the editor's file (when synched)
  bool synched() const;
  QTreeView* view() const { return m_view; }
  QFileSystemModel* model() const { return m_model; }

 signals:
  void fileChosen(const QString& path);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QFileSystemModel* m_model;
  QTreeView* m_view;
  QCheckBox* m_sync;
  bool m_following = false;
};

}  // namespace acumen::ide
