#include "app/ide/find_bar.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QRegularExpression>
#include <QTextBlock>
#include <QTextDocument>
#include <QTimer>
#include <QToolButton>

namespace acumen::ide {

FindBar::FindBar(QPlainTextEdit* editor, QWidget* parent) : QWidget(parent), m_editor(editor) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(2, 2, 2, 2);
  m_find = new QLineEdit(this);
  m_find->setPlaceholderText(tr("Find"));
  m_find->setClearButtonEnabled(true);
  m_replace = new QLineEdit(this);
  m_replace->setPlaceholderText(tr("Replace with"));
  auto* prev = new QToolButton(this);
  prev->setText(QStringLiteral("<"));
  prev->setToolTip(tr("Previous match (Shift+Enter)"));
  auto* next = new QToolButton(this);
  next->setText(QStringLiteral(">"));
  next->setToolTip(tr("Next match (Enter)"));
  m_case = new QCheckBox(tr("Case Sensitive"), this);
  m_regex = new QCheckBox(tr("RegEx"), this);
  auto* replace = new QToolButton(this);
  replace->setText(tr("Replace"));
  auto* all = new QToolButton(this);
  all->setText(tr("All"));
  all->setToolTip(tr("Replace all matches"));
  auto* close = new QToolButton(this);
  close->setText(QStringLiteral("\u00d7"));
  close->setToolTip(tr("Close (Escape)"));
  close->setAutoRaise(true);
  row->addWidget(m_find, 2);
  row->addWidget(prev);
  row->addWidget(next);
  row->addWidget(m_case);
  row->addWidget(m_regex);
  row->addWidget(m_replace, 2);
  row->addWidget(replace);
  row->addWidget(all);
  row->addWidget(close);

  connect(m_find, &QLineEdit::returnPressed, this, [this] { findNext(); });
  connect(prev, &QToolButton::clicked, this, [this] { findNext(true); });
  connect(next, &QToolButton::clicked, this, [this] { findNext(); });
  connect(replace, &QToolButton::clicked, this, [this] { replaceOne(); });
  connect(m_replace, &QLineEdit::returnPressed, this, [this] { replaceOne(); });
  connect(all, &QToolButton::clicked, this, [this] { replaceAll(); });
  connect(close, &QToolButton::clicked, this, [this] {
    hide();
    emit closed();
  });
}

void FindBar::activate() {
  show();
  QString sel = m_editor->textCursor().selectedText();
  if (!sel.isEmpty() && !sel.contains(QChar::ParagraphSeparator)) m_find->setText(sel);
  m_find->setFocus();
  m_find->selectAll();
}

void FindBar::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Escape) {
    hide();
    m_editor->setFocus();
    emit closed();
    return;
  }
  if ((event->key() == Qt::Key_Return || event->key() == Qt::Key_Enter) &&
      (event->modifiers() & Qt::ShiftModifier)) {
    findNext(true);
    return;
  }
  QWidget::keyPressEvent(event);
}

bool FindBar::findNext(bool backward) {
  QString needle = m_find->text();
  if (needle.isEmpty()) return false;
  QTextDocument::FindFlags flags;
  if (backward) flags |= QTextDocument::FindBackward;
  if (m_case->isChecked()) flags |= QTextDocument::FindCaseSensitively;
  QTextDocument* doc = m_editor->document();
  QTextCursor from = m_editor->textCursor();
  auto search = [&](const QTextCursor& at) {
    if (m_regex->isChecked()) {
      QRegularExpression re(needle, m_case->isChecked()
                                        ? QRegularExpression::NoPatternOption
                                        : QRegularExpression::CaseInsensitiveOption);
      if (!re.isValid()) return QTextCursor();
      return doc->find(re, at, flags);
    }
    return doc->find(needle, at, flags);
  };
  QTextCursor found = search(from);
  if (found.isNull()) {  // wrap around
    QTextCursor start(doc);
    if (backward) start.movePosition(QTextCursor::End);
    found = search(start);
  }
  if (!found.isNull()) m_editor->setTextCursor(found);
  flash(!found.isNull());
  return !found.isNull();
}

bool FindBar::matchesSelection() const {
  QString sel = m_editor->textCursor().selectedText();
  if (sel.isEmpty()) return false;
  Qt::CaseSensitivity cs = m_case->isChecked() ? Qt::CaseSensitive : Qt::CaseInsensitive;
  if (!m_regex->isChecked()) return sel.compare(m_find->text(), cs) == 0;
  QRegularExpression re(QRegularExpression::anchoredPattern(m_find->text()),
                        m_case->isChecked() ? QRegularExpression::NoPatternOption
                                            : QRegularExpression::CaseInsensitiveOption);
  return re.match(sel).hasMatch();
}

bool FindBar::replaceOne() {
  if (m_editor->isReadOnly()) return false;
  if (!matchesSelection()) return findNext();
  QTextCursor c = m_editor->textCursor();
  QString replacement = m_replace->text();
  if (m_regex->isChecked()) {
    QRegularExpression re(m_find->text(), m_case->isChecked()
                                              ? QRegularExpression::NoPatternOption
                                              : QRegularExpression::CaseInsensitiveOption);
    replacement = c.selectedText().replace(re, replacement);
  }
  c.insertText(replacement);
  return findNext();
}

int FindBar::replaceAll() {
  if (m_editor->isReadOnly() || m_find->text().isEmpty()) return 0;
  QTextCursor c(m_editor->document());
  c.beginEditBlock();  // one undo step for the whole replacement
  int count = 0;
  QTextDocument::FindFlags flags;
  if (m_case->isChecked()) flags |= QTextDocument::FindCaseSensitively;
  QRegularExpression re(m_find->text(), m_case->isChecked()
                                            ? QRegularExpression::NoPatternOption
                                            : QRegularExpression::CaseInsensitiveOption);
  QTextCursor at(m_editor->document());
  for (;;) {
    QTextCursor found = m_regex->isChecked()
                            ? m_editor->document()->find(re, at, flags)
                            : m_editor->document()->find(m_find->text(), at, flags);
    if (found.isNull() || !found.hasSelection()) break;
    QString replacement = m_replace->text();
    if (m_regex->isChecked()) replacement = found.selectedText().replace(re, replacement);
    found.insertText(replacement);  // grouped by the document-wide edit block above
    at = found;
    ++count;
  }
  c.endEditBlock();
  flash(count > 0);
  return count;
}

void FindBar::flash(bool found) {
  if (found) {
    m_find->setStyleSheet(QString());
    return;
  }
  m_find->setStyleSheet(QStringLiteral("QLineEdit { background: #ffb0b0; }"));
  QTimer::singleShot(400, m_find, [f = m_find] { f->setStyleSheet(QString()); });
}

}  // namespace acumen::ide
