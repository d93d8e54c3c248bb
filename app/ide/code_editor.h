// The model editor: a QPlainTextEdit with a gutter (line numbers and diagnostic marks),
// current-line and bracket highlighting, diagnostic underlines with hover messages, font
// zoom, soft tabs of two spaces and word completion (spec 11.3).
#pragma once

#include <QPlainTextEdit>
#include <QStringList>
#include <QVector>
#include <functional>

class QCompleter;
class QStringListModel;

namespace acumen::ide {

// A diagnostic in editor coordinates (QString positions, not bytes).
struct EditorDiagnostic {
  int begin = 0;
  int end = 0;
  bool error = true;
  QString message;
};

class CodeEditor : public QPlainTextEdit {
  Q_OBJECT
 public:
  static constexpr int kDefaultPointSize = 12;

  explicit CodeEditor(QWidget* parent = nullptr);

  void setDiagnostics(QVector<EditorDiagnostic> diagnostics);
  const QVector<EditorDiagnostic>& diagnostics() const { return m_diagnostics; }
  // The message of the diagnostic covering a text position, or an empty string.
  QString diagnosticAt(int position) const;

  void setLineNumbersVisible(bool on);
  bool lineNumbersVisible() const { return m_lineNumbers; }
  void setRunning(bool running);  // read-only and greyed while a run is active (11.3)

  // Words offered by completion besides the fixed ones; asked each time the list opens with
  // the cursor position, so the fields of the class around the cursor can be included.
  void setCompletionWords(QStringList fixedWords);
  void setContextWords(std::function<QStringList(int position)> provider);
  void setCompletionEnabled(bool on) { m_completionEnabled = on; }
  QCompleter* completer() const { return m_completer; }
  void openCompletion();

  void selectRange(int begin, int end);
  void zoomBy(int steps);
  void resetZoom();
  int pointSize() const;

  // Numbers of the first and last blocks on screen.
  void visibleBlocks(int& first, int& last) const;
  int gutterWidth() const;
  void paintGutter(QPaintEvent* event);

 signals:
  void pointSizeChanged(int size);

 protected:
  void resizeEvent(QResizeEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  bool event(QEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  void updateGutterWidth();
  void updateGutter(const QRect& rect, int dy);
  void refreshSelections();
  void insertCompletion(const QString& word);
  QString wordBeforeCursor() const;
  QList<QTextEdit::ExtraSelection> bracketSelections() const;

  QWidget* m_gutter = nullptr;
  QVector<EditorDiagnostic> m_diagnostics;
  bool m_lineNumbers = true;
  bool m_running = false;
  bool m_completionEnabled = true;
  QCompleter* m_completer = nullptr;
  QStringListModel* m_completionModel = nullptr;
  QStringList m_fixedWords;
  std::function<QStringList(int)> m_contextWords;
};

}  // namespace acumen::ide
