// The IDE's main window (spec 11.1-11.2), in the shape of Qt's application example:
// createActions/createMenus/createToolBars/createWidgets, QSettings, maybeSave, QSaveFile and
// recent files. It wires widgets to core and render; no physics or parsing happens here.
#pragma once

#include <QMainWindow>
#include <QPointer>
#include <memory>

#include "app/ide/autosave.h"
#include "app/ide/save_guard.h"

class QAction;
class QDockWidget;
class QActionGroup;
class QLabel;
class QMenu;
class QProgressBar;
class QSplitter;
class QTabWidget;
class QTimer;
class QToolButton;

namespace acumen::ide {

class CodeEditor;
class ExamplesBrowser;
class LayoutStore;
class PresentationMode;
class DerivedPane;
class EventInspector;
class ConsoleWidget;
class FileBrowser;
class FindBar;
class Highlighter;
class ModelChecker;
class PlotView;
class RunController;
class SceneView;
class SweepDialog;
class TableView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  bool loadFile(const QString& path);  // with a message box on failure; no maybeSave
  bool saveFile(const QString& path);
  bool openFile(const QString& path);  // asks about unsaved changes first
  QString currentFile() const { return m_currentFile; }
  bool isModified() const;

  // Scripted use: run to the end (or error), then call `done`.
  void runToEnd(std::function<void(bool ok)> done);
  bool selectSemantics(const QString& id);
  // Compare with... (issue 14 item 4): the next runs run the model under every semantics of
  // `ids` at once, the first the main run (table, 3D, events), the others drawn over it in the
  // plot. False (nothing changes) unless there are two or more known, distinct ids. Choosing
  // one semantics in the menu ends the comparison.
  bool compareWith(const QStringList& ids);
  void endComparison();
  QStringList comparedSemantics() const { return m_compareIds; }
  // The runs beside the main one while comparing (in the order of comparedSemantics()[1...]).
  QVector<RunController*> compareRunners() const;
  QLabel* semanticsLabel() const { return m_semanticsLabel; }
  // The semantics the next run uses: the menu's, or (From the File) the file's choice.
  QString effectiveSemanticsId() const;
  QString semanticsId() const;

  CodeEditor* editor() const { return m_editor; }
  Highlighter* highlighter() const { return m_highlighter; }
  ConsoleWidget* console() const { return m_console; }
  FileBrowser* fileBrowser() const { return m_files; }
  FindBar* findBar() const { return m_findBar; }
  PlotView* plotView() const { return m_plot; }
  TableView* tableView() const { return m_table; }
  SceneView* sceneView() const { return m_scene; }
  EventInspector* eventInspector() const { return m_events; }
  DerivedPane* derivedPane() const { return m_derived; }
  PresentationMode* presentation() const { return m_presentation; }
  LayoutStore* layouts() const { return m_layouts.get(); }
  QAction* presentationAction() const { return m_presentAct; }
  QDockWidget* derivedDock() const { return m_derivedDock; }
  QTabWidget* resultTabs() const { return m_results; }
  RunController* runner() const { return m_runner; }
  QMenu* semanticsMenu() const { return m_semanticsMenu; }
  QAction* runAction() const { return m_runAct; }
  QAction* stepAction() const { return m_stepAct; }
  QAction* stopAction() const { return m_stopAct; }
  QAction* resetAction() const { return m_resetAct; }
  void checkNow();  // re-check the editor text at once (tests)
  // Scripted use (--screenshot): recent files, settings, backups and mirrors are left as they
  // were; nothing the user has is touched.
  void setScripted(bool on);
  bool isScripted() const { return m_scripted; }
  // The 3D view in its own pane under the Plot/Table tabs instead of in the _3D tab.
  void setSceneBesidePlot(bool on);

  // For the unsaved-changes dialog in tests: answer it without showing it.
  enum class SaveChoice { Ask, Save, Discard, Cancel };
  void setSaveChoiceForTests(SaveChoice c) { m_testChoice = c; }

 public slots:
  void newFile();
  void open();
  bool save();
  bool saveAs();
  void recover();
  void exportTable();
  void runOrPause();
  void step();
  void stop();
  void reset();
  // Model > Sweep...: the sweep dialog over the editor's text (sweep_dialog.h).
  SweepDialog* openSweep();
  // File > Examples...: the examples browser with thumbnails (examples_browser.h).
  ExamplesBrowser* openExamplesBrowser();
  // One run of a sweep opened again: the editor's model with NAME=VALUE initial values.
  void runWithInitialValues(const QStringList& initialValues, const QString& label);

 signals:
  // A live check finished and the editor shows its diagnostics (underlines, gutter marks).
  void checked();

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void createActions();
  void createMenus();
  void createToolBars();
  void createWidgets();
  void createStatusBar();
  void readSettings();
  void writeSettings();
  bool maybeSave();
  void setCurrentFile(const QString& path);
  void updateTitle();
  void updateRecentActions();
  void updateLayoutsMenu();
  void updateRunState();
  void startRun(bool stepOnly, const QStringList& initialValues = {});
  void scheduleCheck();
  void applyDiagnosticsToConsole(bool onlyErrors);
  void onRunFinished();
  void flashConsoleTab();
  void offerRecovery();
  void showHelp(const QString& page);
  void chooseComparison();
  void updateSemanticsLabel();
  void onCompareRunFinished(RunController* runner, const QString& id);
  bool anyRunActive() const;
  void mirrorBuffer();
  static QString locateExamples();

  CodeEditor* m_editor = nullptr;
  Highlighter* m_highlighter = nullptr;
  FindBar* m_findBar = nullptr;
  ConsoleWidget* m_console = nullptr;
  FileBrowser* m_files = nullptr;
  PlotView* m_plot = nullptr;
  TableView* m_table = nullptr;
  SceneView* m_scene = nullptr;
  EventInspector* m_events = nullptr;
  QDockWidget* m_eventsDock = nullptr;
  DerivedPane* m_derived = nullptr;
  QDockWidget* m_derivedDock = nullptr;
  PresentationMode* m_presentation = nullptr;
  std::unique_ptr<LayoutStore> m_layouts;
  QAction* m_presentAct = nullptr;
  QMenu* m_layoutsMenu = nullptr;
  QPointer<ExamplesBrowser> m_examplesBrowser;
  QString m_derivedShownFor;  // the file whose derived equations raised the pane
  QTabWidget* m_leftTabs = nullptr;
  QTabWidget* m_results = nullptr;
  QSplitter* m_mainSplitter = nullptr;
  QSplitter* m_leftSplitter = nullptr;
  QSplitter* m_rightSplitter = nullptr;
  QLabel* m_fileLabel = nullptr;
  QLabel* m_semanticsLabel = nullptr;
  QProgressBar* m_progress = nullptr;
  QToolButton* m_runButton = nullptr;
  QToolButton* m_stepButton = nullptr;
  QToolButton* m_stopButton = nullptr;
  QTimer* m_checkTimer = nullptr;
  QTimer* m_mirrorTimer = nullptr;
  RunController* m_runner = nullptr;
  std::unique_ptr<ModelChecker> m_checker;
  Autosave m_autosave;
  DiskStamp m_diskStamp;  // the file on disk as last read or written (save_guard.h)

  QAction* m_newAct = nullptr;
  QAction* m_openAct = nullptr;
  QAction* m_saveAct = nullptr;
  QAction* m_saveAsAct = nullptr;
  QAction* m_exportAct = nullptr;
  QAction* m_recoverAct = nullptr;
  QAction* m_exitAct = nullptr;
  QAction* m_findAct = nullptr;
  QAction* m_lineNumbersAct = nullptr;
  QAction* m_splitSceneAct = nullptr;
  QAction* m_runAct = nullptr;
  QAction* m_stepAct = nullptr;
  QAction* m_stopAct = nullptr;
  QAction* m_resetAct = nullptr;
  QAction* m_sweepAct = nullptr;
  QPointer<SweepDialog> m_sweep;
  QList<QAction*> m_recentActs;
  QMenu* m_recentMenu = nullptr;
  QMenu* m_semanticsMenu = nullptr;
  QActionGroup* m_semanticsGroup = nullptr;
  QAction* m_compareAct = nullptr;
  QStringList m_compareIds;                  // empty: no comparison
  QVector<RunController*> m_compareRunners;  // children of the window

  QString m_currentFile;
  QString m_lastRunText;
  bool m_stopRequested = false;
  bool m_scripted = false;
  bool m_closeAfterStop = false;
  SaveChoice m_testChoice = SaveChoice::Ask;
  std::function<void(bool)> m_runDone;
};

}  // namespace acumen::ide
