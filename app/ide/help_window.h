// Help > Language Reference and Keyboard Shortcuts: the bundled HTML pages in a viewer.
#pragma once

#include <QDialog>

class QTextBrowser;

namespace acumen::ide {

class HelpWindow : public QDialog {
  Q_OBJECT
 public:
  // page: "reference" or "shortcuts" (resources/help/<page>.html).
  explicit HelpWindow(const QString& page, QWidget* parent = nullptr);
  QTextBrowser* browser() const { return m_browser; }

 private:
  QTextBrowser* m_browser;
};

}  // namespace acumen::ide
