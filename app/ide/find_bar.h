// The find/replace bar under the editor (spec 11.3): text, Previous/Next, Case Sensitive,
// RegEx, and a replace field. Hidden by default; Escape closes it; a miss flashes red.
#pragma once

#include <QWidget>

class QCheckBox;
class QLineEdit;
class QPlainTextEdit;

namespace acumen::ide {

class FindBar : public QWidget {
  Q_OBJECT
 public:
  explicit FindBar(QPlainTextEdit* editor, QWidget* parent = nullptr);

  void activate();  // show, focus the field, preload the selection
  bool findNext(bool backward = false);
  bool replaceOne();
  int replaceAll();

  QLineEdit* findField() const { return m_find; }
  QLineEdit* replaceField() const { return m_replace; }
  QCheckBox* caseBox() const { return m_case; }
  QCheckBox* regexBox() const { return m_regex; }

 signals:
  void closed();

 protected:
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void flash(bool found);
  bool matchesSelection() const;

  QPlainTextEdit* m_editor;
  QLineEdit* m_find;
  QLineEdit* m_replace;
  QCheckBox* m_case;
  QCheckBox* m_regex;
};

}  // namespace acumen::ide
