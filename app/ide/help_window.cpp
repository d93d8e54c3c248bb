#include "app/ide/help_window.h"

#include <QDialogButtonBox>
#include <QTextBrowser>
#include <QVBoxLayout>

namespace acumen::ide {

HelpWindow::HelpWindow(const QString& page, QWidget* parent) : QDialog(parent) {
  auto* layout = new QVBoxLayout(this);
  m_browser = new QTextBrowser(this);
  m_browser->setOpenExternalLinks(true);
  m_browser->setSource(QUrl(QStringLiteral("qrc:/help/%1.html").arg(page)));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::close);
  layout->addWidget(m_browser);
  layout->addWidget(buttons);
  setWindowTitle(m_browser->documentTitle());
  resize(720, 640);
}

}  // namespace acumen::ide
