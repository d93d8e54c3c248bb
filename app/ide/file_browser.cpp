#include "app/ide/file_browser.h"

#include <QCheckBox>
#include <QFileSystemModel>
#include <QHeaderView>
#include <QKeyEvent>
#include <QTreeView>
#include <QVBoxLayout>

namespace acumen::ide {

FileBrowser::FileBrowser(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  m_sync = new QCheckBox(tr("Synch File Browser and Editor"), this);
  m_sync->setChecked(true);
  m_model = new QFileSystemModel(this);
  m_model->setNameFilters({QStringLiteral("*.acm"), QStringLiteral("README*")});
  m_model->setNameFilterDisables(false);
  m_model->setFilter(QDir::AllDirs | QDir::Files | QDir::NoDotAndDotDot);
  m_model->setReadOnly(true);
  m_view = new QTreeView(this);
  m_view->setModel(m_model);
  m_view->setHeaderHidden(true);
  for (int c = 1; c < m_model->columnCount(); ++c) m_view->hideColumn(c);
  m_view->setSortingEnabled(true);
  m_view->sortByColumn(0, Qt::AscendingOrder);
  m_view->installEventFilter(this);
  layout->addWidget(m_sync);
  layout->addWidget(m_view);

  auto choose = [this](const QModelIndex& index) {
    if (m_following || !index.isValid() || m_model->isDir(index)) return;
    emit fileChosen(m_model->filePath(index));
  };
  connect(m_view, &QTreeView::activated, this, choose);  // double-click or Enter
  connect(m_view, &QTreeView::clicked, this, [this, choose](const QModelIndex& index) {
    if (m_sync->isChecked()) choose(index);
  });
}

void FileBrowser::setRoot(const QString& dir) {
  m_view->setRootIndex(m_model->setRootPath(dir));
}

QString FileBrowser::root() const {
  return m_model->rootPath();
}

bool FileBrowser::synched() const {
  return m_sync->isChecked();
}

void FileBrowser::follow(const QString& file) {
  if (!synched() || file.isEmpty()) return;
  QModelIndex index = m_model->index(file);
  if (!index.isValid()) return;
  m_following = true;
  m_view->setCurrentIndex(index);
  m_view->scrollTo(index);
  m_following = false;
}

bool FileBrowser::eventFilter(QObject* watched, QEvent* event) {
  if (watched == m_view && event->type() == QEvent::KeyPress) {
    auto* key = static_cast<QKeyEvent*>(event);
    QModelIndex current = m_view->currentIndex();
    if (key->key() == Qt::Key_Left && current.parent() == m_view->rootIndex()) {
      QDir up(root());
      if (up.cdUp()) setRoot(up.absolutePath());
      return true;
    }
    if (key->key() == Qt::Key_Right && m_model->isDir(current) && m_view->isExpanded(current)) {
      setRoot(m_model->filePath(current));
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace acumen::ide
