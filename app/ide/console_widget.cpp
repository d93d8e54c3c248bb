#include "app/ide/console_widget.h"

#include <QFontDatabase>

namespace acumen::ide {

ConsoleWidget::ConsoleWidget(QWidget* parent) : QListWidget(parent) {
  setSelectionMode(QAbstractItemView::SingleSelection);
  setWordWrap(true);
  setTextElideMode(Qt::ElideNone);
  setUniformItemSizes(false);
  connect(this, &QListWidget::itemClicked, this, &ConsoleWidget::activate);
  connect(this, &QListWidget::itemActivated, this, &ConsoleWidget::activate);
}

void ConsoleWidget::log(const QString& message) {
  logDiagnostic(Info, message);
}

void ConsoleWidget::logDiagnostic(Kind kind, const QString& text, int begin, int end) {
  auto* item = new QListWidgetItem;
  item->setData(kKindRole, kind);
  item->setData(kBeginRole, begin);
  item->setData(kEndRole, end);
  if (kind == Info) {
    item->setText(text);
  } else {
    item->setText((kind == Error ? QStringLiteral("ERROR:\n") : QStringLiteral("WARNING:\n")) +
                  text);
    item->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
    item->setForeground(kind == Error ? QColor(0xc0, 0x00, 0x00) : QColor(0xa0, 0x60, 0x00));
  }
  if (begin >= 0) item->setToolTip(tr("Click to select this place in the editor"));
  insertItem(0, item);
  scrollToTop();
  if (kind == Error) emit errorLogged();
}

void ConsoleWidget::dimOlderMessages() {
  for (int i = 0; i < count(); ++i) item(i)->setForeground(QColor(0xa0, 0xa0, 0xa0));
}

int ConsoleWidget::errorCount() const {
  int n = 0;
  for (int i = 0; i < count(); ++i) n += item(i)->data(kKindRole).toInt() == Error;
  return n;
}

void ConsoleWidget::activate(QListWidgetItem* item) {
  int begin = item->data(kBeginRole).toInt();
  if (begin >= 0) emit rangeActivated(begin, item->data(kEndRole).toInt());
}

}  // namespace acumen::ide
