// The console (spec 11.5): newest message at the top, errors as a red "ERROR:" and the
// message in a fixed-width font, older messages grey after a new run starts. A message that
// carries a source range is clickable and asks the editor to select it (FIX-15).
#pragma once

#include <QListWidget>

namespace acumen::ide {

class ConsoleWidget : public QListWidget {
  Q_OBJECT
 public:
  enum Kind { Info, Warning, Error };
  static constexpr int kBeginRole = Qt::UserRole + 1;  // editor position, -1 when none
  static constexpr int kEndRole = Qt::UserRole + 2;
  static constexpr int kKindRole = Qt::UserRole + 3;

  explicit ConsoleWidget(QWidget* parent = nullptr);

  void log(const QString& message);
  void logDiagnostic(Kind kind, const QString& text, int begin = -1, int end = -1);
  void dimOlderMessages();  // when a new run starts
  int errorCount() const;

 signals:
  void rangeActivated(int begin, int end);
  void errorLogged();

 private:
  void activate(QListWidgetItem* item);
};

}  // namespace acumen::ide
