#include "app/ide/code_editor.h"

#include <QAbstractItemView>
#include <QCompleter>
#include <QHelpEvent>
#include <QKeyEvent>
#include <QPainter>
#include <QScrollBar>
#include <QStringListModel>
#include <QTextBlock>
#include <QToolTip>
#include <algorithm>

namespace acumen::ide {
namespace {

class Gutter : public QWidget {
 public:
  explicit Gutter(CodeEditor* editor) : QWidget(editor), m_editor(editor) {}
  QSize sizeHint() const override { return {m_editor->gutterWidth(), 0}; }

 protected:
  void paintEvent(QPaintEvent* event) override { m_editor->paintGutter(event); }

 private:
  CodeEditor* m_editor;
};

// Bracket search gives up after this many characters, so a huge file never stalls typing.
constexpr int kBracketScanLimit = 200000;

QChar partnerOf(QChar c) {
  switch (c.unicode()) {
    case '(':
      return ')';
    case ')':
      return '(';
    case '[':
      return ']';
    case ']':
      return '[';
    case '{':
      return '}';
    case '}':
      return '{';
    default:
      return {};
  }
}

bool opens(QChar c) {
  return c == '(' || c == '[' || c == '{';
}

}  // namespace

CodeEditor::CodeEditor(QWidget* parent) : QPlainTextEdit(parent) {
  m_gutter = new Gutter(this);
  QFont font(QStringLiteral("Monospace"));
  font.setStyleHint(QFont::TypeWriter);
  font.setPointSize(kDefaultPointSize);
  setFont(font);
  setLineWrapMode(QPlainTextEdit::NoWrap);
  setTabStopDistance(fontMetrics().horizontalAdvance(QLatin1Char(' ')) * 2);
  setMouseTracking(true);

  m_completionModel = new QStringListModel(this);
  m_completer = new QCompleter(m_completionModel, this);
  m_completer->setWidget(this);
  m_completer->setCompletionMode(QCompleter::PopupCompletion);
  m_completer->setCaseSensitivity(Qt::CaseSensitive);
  m_completer->setModelSorting(QCompleter::CaseSensitivelySortedModel);
  connect(m_completer, qOverload<const QString&>(&QCompleter::activated), this,
          &CodeEditor::insertCompletion);

  connect(this, &QPlainTextEdit::blockCountChanged, this, [this] { updateGutterWidth(); });
  connect(this, &QPlainTextEdit::updateRequest, this, &CodeEditor::updateGutter);
  connect(this, &QPlainTextEdit::cursorPositionChanged, this, &CodeEditor::refreshSelections);
  updateGutterWidth();
  refreshSelections();
}

void CodeEditor::setDiagnostics(QVector<EditorDiagnostic> diagnostics) {
  m_diagnostics = std::move(diagnostics);
  refreshSelections();
  m_gutter->update();
}

QString CodeEditor::diagnosticAt(int position) const {
  QStringList messages;
  for (const EditorDiagnostic& d : m_diagnostics) {
    int end = std::max(d.end, d.begin + 1);
    if (position >= d.begin && position < end) messages << d.message;
  }
  return messages.join(QLatin1Char('\n'));
}

void CodeEditor::setLineNumbersVisible(bool on) {
  m_lineNumbers = on;
  updateGutterWidth();
  m_gutter->update();
}

void CodeEditor::setRunning(bool running) {
  m_running = running;
  setReadOnly(running);
  QPalette p = palette();
  p.setColor(QPalette::Base, running ? QColor(0xee, 0xee, 0xee) : QColor(Qt::white));
  setPalette(p);
  refreshSelections();
}

void CodeEditor::setCompletionWords(QStringList fixedWords) {
  fixedWords.removeDuplicates();
  m_fixedWords = std::move(fixedWords);
}

void CodeEditor::setContextWords(std::function<QStringList(int)> provider) {
  m_contextWords = std::move(provider);
}

void CodeEditor::openCompletion() {
  QStringList words = m_fixedWords;
  if (m_contextWords) words += m_contextWords(textCursor().position());
  words.removeDuplicates();
  words.sort(Qt::CaseSensitive);
  m_completionModel->setStringList(words);
  m_completer->setCompletionPrefix(wordBeforeCursor());
  m_completer->popup()->setCurrentIndex(m_completer->completionModel()->index(0, 0));
  QRect r = cursorRect();
  r.setWidth(m_completer->popup()->sizeHintForColumn(0) +
             m_completer->popup()->verticalScrollBar()->sizeHint().width());
  m_completer->complete(r);
}

void CodeEditor::insertCompletion(const QString& word) {
  QTextCursor c = textCursor();
  int prefix = static_cast<int>(m_completer->completionPrefix().size());
  c.movePosition(QTextCursor::Left, QTextCursor::KeepAnchor, prefix);
  c.insertText(word);
  setTextCursor(c);
}

QString CodeEditor::wordBeforeCursor() const {
  QTextCursor c = textCursor();
  QString line = c.block().text().left(c.positionInBlock());
  int i = static_cast<int>(line.size());
  // Primes and dots are part of what the user is completing: x', simulator.endTime.
  while (i > 0 && (line[i - 1].isLetterOrNumber() || line[i - 1] == '_' || line[i - 1] == '\'' ||
                   line[i - 1] == '.'))
    --i;
  return line.mid(i);
}

void CodeEditor::selectRange(int begin, int end) {
  QTextCursor c(document());
  int size = document()->characterCount() - 1;
  c.setPosition(std::clamp(begin, 0, size));
  c.setPosition(std::clamp(std::max(end, begin), 0, size), QTextCursor::KeepAnchor);
  setTextCursor(c);
  centerCursor();
  setFocus();
}

void CodeEditor::zoomBy(int steps) {
  QFont f = font();
  f.setPointSize(std::clamp(f.pointSize() + steps, 6, 48));
  setFont(f);
}

void CodeEditor::resetZoom() {
  QFont f = font();
  f.setPointSize(kDefaultPointSize);
  setFont(f);
}

int CodeEditor::pointSize() const {
  return font().pointSize();
}

void CodeEditor::changeEvent(QEvent* event) {
  QPlainTextEdit::changeEvent(event);
  if (event->type() == QEvent::FontChange) {
    setTabStopDistance(fontMetrics().horizontalAdvance(QLatin1Char(' ')) * 2);
    updateGutterWidth();
    emit pointSizeChanged(font().pointSize());
  }
}

void CodeEditor::visibleBlocks(int& first, int& last) const {
  QTextBlock block = firstVisibleBlock();
  first = block.blockNumber();
  int height = viewport()->height();
  qreal top = blockBoundingGeometry(block).translated(contentOffset()).top();
  last = first;
  while (block.isValid() && top <= height) {
    last = block.blockNumber();
    top += blockBoundingRect(block).height();
    block = block.next();
  }
}

int CodeEditor::gutterWidth() const {
  int digits = 1;
  for (int max = std::max(1, blockCount()); max >= 10; max /= 10) ++digits;
  int numbers = m_lineNumbers ? fontMetrics().horizontalAdvance(QLatin1Char('9')) * digits : 0;
  int mark = fontMetrics().height();  // room for the error/warning dot
  return 6 + numbers + mark;
}

void CodeEditor::updateGutterWidth() {
  setViewportMargins(gutterWidth(), 0, 0, 0);
}

void CodeEditor::updateGutter(const QRect& rect, int dy) {
  if (dy)
    m_gutter->scroll(0, dy);
  else
    m_gutter->update(0, rect.y(), m_gutter->width(), rect.height());
  if (rect.contains(viewport()->rect())) updateGutterWidth();
}

void CodeEditor::resizeEvent(QResizeEvent* event) {
  QPlainTextEdit::resizeEvent(event);
  QRect cr = contentsRect();
  m_gutter->setGeometry(QRect(cr.left(), cr.top(), gutterWidth(), cr.height()));
}

void CodeEditor::paintGutter(QPaintEvent* event) {
  QPainter painter(m_gutter);
  painter.fillRect(event->rect(), QColor(0xf0, 0xf0, 0xf0));
  painter.setFont(font());

  // Which lines carry an error (2) or only a warning (1).
  QHash<int, int> marks;
  for (const EditorDiagnostic& d : m_diagnostics) {
    int line = document()->findBlock(d.begin).blockNumber();
    marks[line] = std::max(marks.value(line), d.error ? 2 : 1);
  }

  QTextBlock block = firstVisibleBlock();
  int number = block.blockNumber();
  int top = qRound(blockBoundingGeometry(block).translated(contentOffset()).top());
  int bottom = top + qRound(blockBoundingRect(block).height());
  int current = textCursor().blockNumber();
  int h = fontMetrics().height();
  while (block.isValid() && top <= event->rect().bottom()) {
    if (block.isVisible() && bottom >= event->rect().top()) {
      if (m_lineNumbers) {
        painter.setPen(number == current ? QColor(Qt::black) : QColor(0x90, 0x90, 0x90));
        painter.drawText(0, top, m_gutter->width() - h - 2, h, Qt::AlignRight,
                         QString::number(number + 1));
      }
      if (int m = marks.value(number)) {
        painter.setRenderHint(QPainter::Antialiasing);
        painter.setPen(Qt::NoPen);
        painter.setBrush(m == 2 ? QColor(0xd0, 0x20, 0x20) : QColor(0xe0, 0xa0, 0x00));
        int d = h * 6 / 10;
        painter.drawEllipse(m_gutter->width() - h + (h - d) / 2, top + (h - d) / 2, d, d);
      }
    }
    block = block.next();
    top = bottom;
    bottom = top + qRound(blockBoundingRect(block).height());
    ++number;
  }
}

void CodeEditor::refreshSelections() {
  QList<QTextEdit::ExtraSelection> selections;
  if (!m_running) {
    QTextEdit::ExtraSelection line;
    line.format.setBackground(QColor(0xff, 0xfb, 0xe0));
    line.format.setProperty(QTextFormat::FullWidthSelection, true);
    line.cursor = textCursor();
    line.cursor.clearSelection();
    selections << line;
  }
  for (const EditorDiagnostic& d : m_diagnostics) {
    QTextEdit::ExtraSelection s;
    s.format.setUnderlineStyle(QTextCharFormat::WaveUnderline);
    s.format.setUnderlineColor(d.error ? QColor(0xd0, 0x20, 0x20) : QColor(0xe0, 0xa0, 0x00));
    s.cursor = QTextCursor(document());
    int size = document()->characterCount() - 1;
    int b = std::clamp(d.begin, 0, size);
    int e = std::clamp(std::max(d.end, d.begin + 1), 0, size);
    if (b == e && b > 0) --b;  // a diagnostic at the very end still shows
    s.cursor.setPosition(b);
    s.cursor.setPosition(e, QTextCursor::KeepAnchor);
    selections << s;
  }
  selections << bracketSelections();
  setExtraSelections(selections);
  m_gutter->update();
}

QList<QTextEdit::ExtraSelection> CodeEditor::bracketSelections() const {
  QTextDocument* doc = document();
  int pos = textCursor().position();
  int at = -1;
  if (!partnerOf(doc->characterAt(pos)).isNull())
    at = pos;
  else if (pos > 0 && !partnerOf(doc->characterAt(pos - 1)).isNull())
    at = pos - 1;
  if (at < 0) return {};
  QChar c = doc->characterAt(at);
  QChar want = partnerOf(c);
  int dir = opens(c) ? 1 : -1;
  int depth = 0;
  int match = -1;
  int last = doc->characterCount() - 1;
  for (int i = at, n = 0; i >= 0 && i < last && n < kBracketScanLimit; i += dir, ++n) {
    QChar ch = doc->characterAt(i);
    if (ch == c) ++depth;
    if (ch == want && --depth == 0) {
      match = i;
      break;
    }
  }
  QList<QTextEdit::ExtraSelection> out;
  auto mark = [&](int p, QColor bg) {
    QTextEdit::ExtraSelection s;
    s.format.setBackground(bg);
    s.cursor = QTextCursor(doc);
    s.cursor.setPosition(p);
    s.cursor.setPosition(p + 1, QTextCursor::KeepAnchor);
    out << s;
  };
  if (match >= 0) {
    mark(at, QColor(0xb4, 0xe4, 0xb4));
    mark(match, QColor(0xb4, 0xe4, 0xb4));
  } else {
    mark(at, QColor(0xff, 0xb0, 0xb0));  // unbalanced
  }
  return out;
}

void CodeEditor::keyPressEvent(QKeyEvent* event) {
  if (m_completer->popup()->isVisible()) {
    switch (event->key()) {
      case Qt::Key_Enter:
      case Qt::Key_Return:
      case Qt::Key_Escape:
      case Qt::Key_Tab:
      case Qt::Key_Backtab:
        event->ignore();  // the completer handles these
        return;
      default:
        break;
    }
  }
  if (isReadOnly()) {
    QPlainTextEdit::keyPressEvent(event);
    return;
  }
  bool ctrlSpace = event->key() == Qt::Key_Space && (event->modifiers() & Qt::ControlModifier);
  if (ctrlSpace ||
      (event->key() == Qt::Key_Tab && event->modifiers() == Qt::NoModifier && m_completionEnabled &&
       !textCursor().hasSelection() && !wordBeforeCursor().isEmpty())) {
    openCompletion();
    return;
  }
  if (event->key() == Qt::Key_Tab && event->modifiers() == Qt::NoModifier) {
    // Soft tabs of two spaces, up to the next even column.
    int col = textCursor().positionInBlock();
    insertPlainText(QString(2 - col % 2, QLatin1Char(' ')));
    return;
  }
  if (event->key() == Qt::Key_Return || event->key() == Qt::Key_Enter) {
    // Keep the indentation of the current line.
    QString line = textCursor().block().text();
    int indent = 0;
    while (indent < line.size() && line[indent] == ' ') ++indent;
    QPlainTextEdit::keyPressEvent(event);
    insertPlainText(QString(indent, QLatin1Char(' ')));
    return;
  }
  QPlainTextEdit::keyPressEvent(event);
  if (m_completer->popup()->isVisible()) {
    QString prefix = wordBeforeCursor();
    if (prefix.isEmpty()) {
      m_completer->popup()->hide();
    } else {
      m_completer->setCompletionPrefix(prefix);
      m_completer->popup()->setCurrentIndex(m_completer->completionModel()->index(0, 0));
    }
  }
}

bool CodeEditor::event(QEvent* event) {
  if (event->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(event);
    QPoint p = viewport()->mapFromGlobal(help->globalPos());
    QTextCursor c = cursorForPosition(p);
    QString message = diagnosticAt(c.position());
    if (message.isEmpty() && c.position() > 0) message = diagnosticAt(c.position() - 1);
    if (message.isEmpty())
      QToolTip::hideText();
    else
      QToolTip::showText(help->globalPos(), message, this);
    return true;
  }
  return QPlainTextEdit::event(event);
}

}  // namespace acumen::ide
