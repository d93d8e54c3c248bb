#include "app/ide/main_window.h"

#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QSaveFile>
#include <QScreen>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabBar>
#include <QTabWidget>
#include <QTextStream>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "app/ide/code_editor.h"
#include "app/ide/console_widget.h"
#include "app/ide/derived_pane.h"
#include "app/ide/event_inspector.h"
#include "app/ide/examples_browser.h"
#include "app/ide/file_browser.h"
#include "app/ide/find_bar.h"
#include "app/ide/help_window.h"
#include "app/ide/highlighter.h"
#include "app/ide/layouts.h"
#include "app/ide/limits_dialog.h"
#include "app/ide/model_checker.h"
#include "app/ide/plot_view.h"
#include "app/ide/presentation_mode.h"
#include "app/ide/run_controller.h"
#include "app/ide/save_guard.h"
#include "app/ide/scene_view.h"
#include "app/ide/sweep_dialog.h"
#include "app/ide/table_view.h"
#include "app/ide/text_positions.h"

namespace acumen::ide {
namespace {

constexpr int kMaxRecent = 8;
constexpr int kCheckDelayMs = 500;
// Above this size the front end is not re-run while typing (a 10 MB file would keep a core
// busy); Run still checks it.
constexpr int kMaxLiveCheckChars = 2'000'000;
// Above this size only the lines on screen are given colours (the rest is lexed for state).
constexpr int kLazyHighlightChars = 1'000'000;

bool isModelFile(const QString& path) {
  return path.isEmpty() || path.endsWith(QStringLiteral(".acm"), Qt::CaseInsensitive);
}

}  // namespace

// The front end's last answer for the editor text, computed on a worker thread.
class ModelChecker : public QObject {
 public:
  explicit ModelChecker(QObject* parent) : QObject(parent) {}
  QFutureWatcher<CheckResult> watcher;
  CheckResult last;
  int pendingRevision = -1;
  bool rerun = false;
};

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(QStringLiteral("Acumen"));
  setWindowIcon(QIcon(QStringLiteral(":/icons/acumen.png")));
  setAcceptDrops(true);
  m_runner = new RunController(this);
  m_checker = std::make_unique<ModelChecker>(nullptr);
  createWidgets();
  createActions();
  // The control row under the editor shares the Model menu's actions.
  m_runButton->setDefaultAction(m_runAct);
  m_stepButton->setDefaultAction(m_stepAct);
  m_stopButton->setDefaultAction(m_stopAct);
  createMenus();
  createToolBars();
  createStatusBar();
  readSettings();

  m_console->log(tr("Welcome to Acumen %1. Acumen is free software, distributed under the BSD "
                    "licence; see Help > About.")
                     .arg(QStringLiteral(ACUMEN_VERSION)));

  connect(m_editor->document(), &QTextDocument::modificationChanged, this,
          [this] { updateTitle(); });
  connect(m_editor->document(), &QTextDocument::contentsChanged, this, [this] {
    scheduleCheck();
    // A tick every few seconds while typing goes on, not only after a pause.
    if (isModified() && !m_mirrorTimer->isActive()) m_mirrorTimer->start();
  });
  connect(&m_checker->watcher, &QFutureWatcher<CheckResult>::finished, this, [this] {
    CheckResult r = m_checker->watcher.result();
    bool stale = m_checker->pendingRevision != m_editor->document()->revision();
    m_checker->pendingRevision = -1;
    if (stale) {
      scheduleCheck();
      return;
    }
    m_checker->last = std::move(r);
    m_editor->setDiagnostics(m_checker->last.diagnostics);
    updateSemanticsLabel();
    emit checked();
  });
  connect(m_runner, &RunController::stateChanged, this, &MainWindow::updateRunState);
  connect(m_runner, &RunController::progress, this, [this](double t, double end) {
    m_progress->setMaximum(1000);
    m_progress->setValue(end > 0 ? static_cast<int>(1000 * std::clamp(t / end, 0.0, 1.0)) : 0);
    m_progress->setFormat(QStringLiteral("%1 / %2").arg(t, 0, 'g', 6).arg(end, 0, 'g', 6));
  });
  connect(m_runner, &RunController::rowsAppended, this, [this] {
    m_plot->refresh();
    m_table->refresh();
    m_scene->refresh();
    m_events->refresh();
  });
  connect(m_runner, &RunController::finished, this, &MainWindow::onRunFinished);
  connect(m_runner, &RunController::message, m_console, &ConsoleWidget::log);
  updateRunState();
  updateTitle();
  QTimer::singleShot(0, this, &MainWindow::offerRecovery);
}

MainWindow::~MainWindow() {
  for (RunController* r : m_compareRunners) r->stopAndWait();
  m_runner->stopAndWait();
  m_checker->watcher.waitForFinished();
}

// --- construction ------------------------------------------------------------------------

void MainWindow::createWidgets() {
  m_editor = new CodeEditor;
  m_editor->setCompletionWords(completionWords());
  m_editor->setContextWords([this](int pos) { return fieldsAt(m_checker->last.classes, pos); });
  m_highlighter = new Highlighter(m_editor->document());
  connect(m_editor, &QPlainTextEdit::updateRequest, this, [this] {
    if (!m_highlighter->isLazy()) return;
    int first = 0, last = 0;
    m_editor->visibleBlocks(first, last);
    m_highlighter->formatVisible(first, last + 5);
  });
  m_findBar = new FindBar(m_editor);
  m_findBar->hide();
  m_fileLabel = new QLabel;
  m_fileLabel->setContentsMargins(4, 2, 4, 2);

  auto* controls = new QWidget;
  auto* controlRow = new QHBoxLayout(controls);
  controlRow->setContentsMargins(2, 0, 2, 0);
  auto* runButton = m_runButton = new QToolButton;
  auto* stepButton = m_stepButton = new QToolButton;
  auto* stopButton = m_stopButton = new QToolButton;
  m_progress = new QProgressBar;
  m_progress->setTextVisible(true);
  m_progress->setRange(0, 1000);
  m_progress->setValue(0);
  m_progress->setFormat(QString());
  controlRow->addWidget(runButton);
  controlRow->addWidget(stepButton);
  controlRow->addWidget(stopButton);
  controlRow->addWidget(new QLabel(tr("Progress:")));
  controlRow->addWidget(m_progress, 1);

  auto* top = new QWidget;
  auto* topLayout = new QVBoxLayout(top);
  topLayout->setContentsMargins(0, 0, 0, 0);
  topLayout->setSpacing(2);
  topLayout->addWidget(m_fileLabel);
  topLayout->addWidget(m_editor, 1);
  topLayout->addWidget(m_findBar);
  topLayout->addWidget(controls);

  m_console = new ConsoleWidget;
  m_files = new FileBrowser;
  m_files->setRoot(locateExamples());
  m_leftTabs = new QTabWidget;
  m_leftTabs->addTab(m_console, tr("Console"));
  m_leftTabs->addTab(m_files, tr("File Browser"));

  m_leftSplitter = new QSplitter(Qt::Vertical);
  m_leftSplitter->addWidget(top);
  m_leftSplitter->addWidget(m_leftTabs);
  m_leftSplitter->setStretchFactor(0, 3);
  m_leftSplitter->setStretchFactor(1, 1);

  m_plot = new PlotView(m_runner);
  m_table = new TableView(m_runner);
  m_scene = new SceneView(m_runner);
  m_results = new QTabWidget;
  m_results->addTab(m_plot, tr("Plot"));
  m_results->addTab(m_table, tr("Table"));
  m_results->addTab(m_scene, tr("_3D"));

  // The event inspector: a dock under the results (View > Events), filled while the run goes.
  m_events = new EventInspector(m_runner);
  m_eventsDock = new QDockWidget(tr("Events"), this);
  m_eventsDock->setObjectName(QStringLiteral("eventsDock"));
  m_eventsDock->setWidget(m_events);
  addDockWidget(Qt::BottomDockWidgetArea, m_eventsDock);
  connect(m_events, &EventInspector::eventActivated, this,
          [this](double time, unsigned begin, unsigned end) {
            // The guard's source (byte offsets into the text that ran) and the time cursor.
            if (end > begin && m_editor->toPlainText() == m_lastRunText) {
              Utf8Index index(m_lastRunText);
              m_editor->selectRange(index.toChar(begin), index.toChar(end));
            }
            m_scene->pause();
            m_scene->seekTime(time);
            m_plot->setTimeCursor(time);
          });

  // Derived equations (issue 14 item 6): a dock beside the events, following each check.
  m_derived = new DerivedPane;
  m_derivedDock = new QDockWidget(tr("Derived Equations"), this);
  m_derivedDock->setObjectName(QStringLiteral("derivedDock"));
  m_derivedDock->setWidget(m_derived);
  addDockWidget(Qt::BottomDockWidgetArea, m_derivedDock);
  tabifyDockWidget(m_eventsDock, m_derivedDock);
  m_eventsDock->raise();
  connect(m_derived, &DerivedPane::statementActivated, m_editor, &CodeEditor::selectRange);
  connect(this, &MainWindow::checked, this, [this] {
    const CheckResult& r = m_checker->last;
    m_derived->setSystems(r.derived, r.ok);
    // A file with derived equations shows them once on opening.
    if (r.ok && !r.derived.isEmpty() && m_derivedShownFor != m_currentFile) {
      m_derivedShownFor = m_currentFile;
      m_derivedDock->show();
      m_derivedDock->raise();
    }
  });

  m_rightSplitter = new QSplitter(Qt::Vertical);
  m_rightSplitter->addWidget(m_results);
  m_mainSplitter = new QSplitter(Qt::Horizontal);
  m_mainSplitter->addWidget(m_leftSplitter);
  m_mainSplitter->addWidget(m_rightSplitter);
  m_mainSplitter->setStretchFactor(0, 1);
  m_mainSplitter->setStretchFactor(1, 1);
  setCentralWidget(m_mainSplitter);

  m_checkTimer = new QTimer(this);
  m_checkTimer->setSingleShot(true);
  m_checkTimer->setInterval(kCheckDelayMs);
  connect(m_checkTimer, &QTimer::timeout, this, &MainWindow::checkNow);
  m_mirrorTimer = new QTimer(this);
  m_mirrorTimer->setSingleShot(true);
  m_mirrorTimer->setInterval(5000);
  connect(m_mirrorTimer, &QTimer::timeout, this, &MainWindow::mirrorBuffer);

  // For instructors (issue 14 item 7): presentation mode and remembered layouts.
  m_presentation = new PresentationMode(this, m_scene, m_results, {m_leftSplitter});
  m_layouts = std::make_unique<LayoutStore>(
      this, QList<QSplitter*>{m_mainSplitter, m_leftSplitter, m_rightSplitter}, m_results);

  connect(m_console, &ConsoleWidget::rangeActivated, m_editor, &CodeEditor::selectRange);
  connect(m_console, &ConsoleWidget::errorLogged, this, &MainWindow::flashConsoleTab);
  connect(m_files, &FileBrowser::fileChosen, this, [this](const QString& path) {
    if (path != m_currentFile) openFile(path);
  });
  connect(m_findBar, &FindBar::closed, this, [this] { m_findAct->setChecked(false); });
  connect(m_scene, &SceneView::timeChanged, m_plot, &PlotView::setTimeCursor);
}

void MainWindow::createActions() {
  auto make = [this](const QString& text, QKeySequence key, auto slot,
                     QStyle::StandardPixmap icon = QStyle::SP_CustomBase) {
    auto* a = new QAction(text, this);
    if (!key.isEmpty()) a->setShortcut(key);
    if (icon != QStyle::SP_CustomBase) a->setIcon(style()->standardIcon(icon));
    connect(a, &QAction::triggered, this, slot);
    return a;
  };
  m_newAct = make(tr("&New"), QKeySequence::New, &MainWindow::newFile, QStyle::SP_FileIcon);
  m_openAct =
      make(tr("&Open..."), QKeySequence::Open, &MainWindow::open, QStyle::SP_DialogOpenButton);
  m_saveAct = make(tr("&Save"), QKeySequence::Save, &MainWindow::save, QStyle::SP_DialogSaveButton);
  m_saveAsAct =
      make(tr("Save &As..."), QKeySequence(QStringLiteral("Ctrl+Shift+S")), &MainWindow::saveAs);
  m_exportAct = make(tr("&Export Table..."), QKeySequence(), &MainWindow::exportTable);
  m_recoverAct = make(tr("&Recover..."), QKeySequence(), &MainWindow::recover);
  m_exitAct = make(tr("E&xit"), QKeySequence(QStringLiteral("Ctrl+Q")), &QWidget::close);
  for (int i = 0; i < kMaxRecent; ++i) {
    auto* a = new QAction(this);
    a->setVisible(false);
    connect(a, &QAction::triggered, this, [this, a] { openFile(a->data().toString()); });
    m_recentActs << a;
  }
  m_findAct = new QAction(tr("&Find/Replace"), this);
  m_findAct->setShortcut(QKeySequence::Find);
  m_findAct->setCheckable(true);
  connect(m_findAct, &QAction::toggled, this, [this](bool on) {
    if (on)
      m_findBar->activate();
    else
      m_findBar->hide();
  });
  m_lineNumbersAct = new QAction(tr("Show &Line Numbers"), this);
  m_lineNumbersAct->setShortcut(QKeySequence(QStringLiteral("Ctrl+L")));
  m_lineNumbersAct->setCheckable(true);
  m_lineNumbersAct->setChecked(true);
  connect(m_lineNumbersAct, &QAction::toggled, m_editor, &CodeEditor::setLineNumbersVisible);
  m_presentAct = new QAction(tr("&Presentation Mode"), this);
  m_presentAct->setShortcut(QKeySequence(QStringLiteral("F5")));
  m_presentAct->setCheckable(true);
  m_presentAct->setToolTip(
      tr("Full-screen 3D with the time and speed in large type, for a lecture hall; Esc leaves"));
  connect(m_presentAct, &QAction::triggered, m_presentation, &PresentationMode::toggle);
  connect(m_presentation, &PresentationMode::changed, m_presentAct, &QAction::setChecked);
  addAction(m_presentAct);  // F5 works while the menu bar is hidden
  m_splitSceneAct = new QAction(tr("3D View &Beside the Plot"), this);
  m_splitSceneAct->setCheckable(true);
  m_splitSceneAct->setToolTip(tr("Show the 3D view under the Plot/Table tabs, to watch both"));
  connect(m_splitSceneAct, &QAction::toggled, this, &MainWindow::setSceneBesidePlot);

  // The effective 2013 mapping (11.2): Ctrl+R run/pause, Ctrl+G step, Ctrl+T stop.
  m_runAct = make(tr("&Run"), QKeySequence(QStringLiteral("Ctrl+R")), &MainWindow::runOrPause,
                  QStyle::SP_MediaPlay);
  m_stepAct = make(tr("S&tep"), QKeySequence(QStringLiteral("Ctrl+G")), &MainWindow::step,
                   QStyle::SP_MediaSkipForward);
  m_stopAct = make(tr("St&op"), QKeySequence(QStringLiteral("Ctrl+T")), &MainWindow::stop,
                   QStyle::SP_MediaStop);
  m_resetAct = make(tr("R&eset"), QKeySequence(), &MainWindow::reset, QStyle::SP_BrowserReload);
  m_resetAct->setToolTip(tr("Stop the run and clear all results"));
  m_sweepAct = new QAction(tr("S&weep..."), this);
  m_sweepAct->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+W")));
  m_sweepAct->setToolTip(tr("Run the model over many parameter values on every core"));
  connect(m_sweepAct, &QAction::triggered, this, [this] { openSweep(); });
}

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(m_newAct);
  file->addAction(m_openAct);
  m_recentMenu = file->addMenu(tr("Open &Recent"));
  for (QAction* a : m_recentActs) m_recentMenu->addAction(a);
  file->addAction(tr("E&xamples..."), this, [this] { openExamplesBrowser(); });
  file->addAction(m_saveAct);
  file->addAction(m_saveAsAct);
  file->addSeparator();
  file->addAction(m_exportAct);
  file->addAction(m_recoverAct);
  file->addSeparator();
  file->addAction(m_exitAct);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  auto add = [this](QMenu* m, const QString& text, QKeySequence key, auto fn) {
    QAction* a = m->addAction(text, this, fn);
    a->setShortcut(key);
    return a;
  };
  QAction* undo = add(edit, tr("&Undo"), QKeySequence::Undo, [this] { m_editor->undo(); });
  QAction* redo =
      add(edit, tr("&Redo"), QKeySequence(QStringLiteral("Ctrl+Y")), [this] { m_editor->redo(); });
  undo->setEnabled(false);
  redo->setEnabled(false);
  connect(m_editor, &QPlainTextEdit::undoAvailable, undo, &QAction::setEnabled);
  connect(m_editor, &QPlainTextEdit::redoAvailable, redo, &QAction::setEnabled);
  edit->addSeparator();
  add(edit, tr("Cu&t"), QKeySequence::Cut, [this] { m_editor->cut(); });
  add(edit, tr("&Copy"), QKeySequence::Copy, [this] { m_editor->copy(); });
  add(edit, tr("&Paste"), QKeySequence::Paste, [this] { m_editor->paste(); });
  add(edit, tr("Select &All"), QKeySequence::SelectAll, [this] { m_editor->selectAll(); });
  edit->addSeparator();
  edit->addAction(m_findAct);
  add(edit, tr("Complete Word"), QKeySequence(QStringLiteral("Ctrl+Space")),
      [this] { m_editor->openCompletion(); });

  QMenu* view = menuBar()->addMenu(tr("&View"));
  QAction* bigger = add(view, tr("&Enlarge Font"), QKeySequence(QStringLiteral("Ctrl++")),
                        [this] { m_editor->zoomBy(1); });
  bigger->setShortcuts(
      {QKeySequence(QStringLiteral("Ctrl++")), QKeySequence(QStringLiteral("Ctrl+="))});
  add(view, tr("&Reduce Font"), QKeySequence(QStringLiteral("Ctrl+-")),
      [this] { m_editor->zoomBy(-1); });
  add(view, tr("Re&set Font"), QKeySequence(QStringLiteral("Ctrl+0")),
      [this] { m_editor->resetZoom(); });
  view->addAction(m_lineNumbersAct);
  view->addAction(m_splitSceneAct);
  view->addAction(m_eventsDock->toggleViewAction());
  view->addAction(m_derivedDock->toggleViewAction());
  view->addSeparator();
  view->addAction(m_presentAct);
  m_layoutsMenu = view->addMenu(tr("&Layouts"));
  connect(m_layoutsMenu, &QMenu::aboutToShow, this, &MainWindow::updateLayoutsMenu);
  updateLayoutsMenu();

  QMenu* model = menuBar()->addMenu(tr("&Model"));
  model->addAction(m_runAct);
  model->addAction(m_stepAct);
  model->addAction(m_stopAct);
  model->addAction(m_resetAct);
  model->addSeparator();
  model->addAction(m_sweepAct);
  // The bounds of core/sim/limits.h for every run, check and sweep (kept in QSettings).
  QAction* limits = model->addAction(tr("&Limits..."), this, [this] { LimitsDialog(this).exec(); });
  limits->setObjectName(QStringLiteral("limitsAction"));
  limits->setStatusTip(tr("Set the bounds on objects, steps, vectors and nesting a run may reach"));

  m_semanticsMenu = menuBar()->addMenu(tr("&Semantics"));
  m_semanticsGroup = new QActionGroup(this);
  m_semanticsGroup->setExclusive(true);
  // The first entry leaves the choice to the file (FIX-19), as the CLI does without
  // --semantics: its #semantics line, else Traditional for 2013 files, Reference 2015 for 2015.
  QAction* fromFile = m_semanticsMenu->addAction(tr("&From the File"));
  fromFile->setCheckable(true);
  fromFile->setData(QString());
  fromFile->setToolTip(
      tr("The file's #semantics line, else its dialect's default (Traditional "
         "for 2013 files, Reference 2015 for 2015 files)"));
  fromFile->setStatusTip(fromFile->toolTip());
  fromFile->setChecked(true);
  m_semanticsGroup->addAction(fromFile);
  m_semanticsMenu->addSeparator();
  for (const SemanticsEntry& s : RunController::semanticsList()) {
    QAction* a = m_semanticsMenu->addAction(s.name);
    a->setCheckable(true);
    a->setData(s.id);
    a->setToolTip(s.description);
    a->setStatusTip(s.description);
    m_semanticsGroup->addAction(a);
  }
  m_semanticsMenu->setToolTipsVisible(true);
  m_semanticsMenu->addSeparator();
  m_compareAct =
      m_semanticsMenu->addAction(tr("&Compare with..."), this, &MainWindow::chooseComparison);
  m_compareAct->setStatusTip(
      tr("Run the model under two or more semantics at once and overlay their plots"));
  connect(m_semanticsGroup, &QActionGroup::triggered, this, [this] {
    endComparison();
    updateSemanticsLabel();
  });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("Language &Reference"), QKeySequence::HelpContents, this,
                  [this] { showHelp(QStringLiteral("reference")); });
  help->addAction(tr("&Keyboard Shortcuts"), this,
                  [this] { showHelp(QStringLiteral("shortcuts")); });
  help->addAction(tr("&About Acumen"), this, [this] {
    QMessageBox::about(
        this, tr("About Acumen"),
        tr("<h3>Acumen %1</h3><p>Modelling and simulation of cyber-physical systems: a C++ "
           "re-implementation of the 2013 Acumen language and IDE.</p><p>The Acumen language "
           "was designed by the Effective Modeling Group at Halmstad University and Rice "
           "University (Walid Taha and colleagues).</p><p>BSD licence.</p>")
            .arg(QStringLiteral(ACUMEN_VERSION)));
  });
  help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

void MainWindow::createToolBars() {
  QToolBar* files = addToolBar(tr("File"));
  files->setObjectName(QStringLiteral("fileToolBar"));
  files->addAction(m_newAct);
  files->addAction(m_openAct);
  files->addAction(m_saveAct);
  QToolBar* run = addToolBar(tr("Model"));
  run->setObjectName(QStringLiteral("modelToolBar"));
  run->addAction(m_runAct);
  run->addAction(m_stepAct);
  run->addAction(m_stopAct);
  run->addAction(m_resetAct);
}

void MainWindow::createStatusBar() {
  m_semanticsLabel = new QLabel;
  statusBar()->addPermanentWidget(m_semanticsLabel);
  updateSemanticsLabel();
  statusBar()->showMessage(tr("Ready"), 2000);
}

QString MainWindow::locateExamples() {
  // The current folder's, then an installed copy (bin/../share/acumen), then the source tree's
  // (a program run from its build folder).
  const QString installed =
      QCoreApplication::applicationDirPath() + QStringLiteral("/" ACUMEN_DATA_REL "/examples");
  for (QString dir : {QDir::currentPath() + QStringLiteral("/examples"), installed,
                      QStringLiteral(ACUMEN_SOURCE_DIR "/examples")})
    if (QFileInfo(dir).isDir()) return QFileInfo(dir).absoluteFilePath();
  return QDir::currentPath();
}

// --- settings ------------------------------------------------------------------------------

void MainWindow::setScripted(bool on) {
  m_scripted = on;
}

void MainWindow::readSettings() {
  QSettings s;
  // Without a saved geometry: most of the screen the window opens on.
  if (QScreen* screen = QGuiApplication::primaryScreen()) {
    QRect avail = screen->availableGeometry();
    resize(std::max(800, avail.width() * 9 / 10), std::max(600, avail.height() * 9 / 10));
    move(avail.center() - rect().center());
  } else {
    resize(1024, 768);
  }
  restoreGeometry(s.value(QStringLiteral("geometry")).toByteArray());
  m_splitSceneAct->setChecked(s.value(QStringLiteral("sceneBesidePlot"), false).toBool());
  // The layout of the last session (docks, splitters, the result tab), else the defaults.
  if (!m_layouts->apply(s.value(QStringLiteral("layout")).toByteArray())) {
    m_mainSplitter->setSizes({width() * 45 / 100, width() * 55 / 100});
    m_leftSplitter->setSizes({height() * 7 / 10, height() * 3 / 10});
  }
  QFont f = m_editor->font();
  f.setPointSize(
      s.value(QStringLiteral("editor/pointSize"), CodeEditor::kDefaultPointSize).toInt());
  m_editor->setFont(f);
  m_lineNumbersAct->setChecked(s.value(QStringLiteral("editor/lineNumbers"), true).toBool());
  QString sem = s.value(QStringLiteral("semantics")).toString();
  if (!sem.isEmpty()) selectSemantics(sem);
  updateRecentActions();
}

void MainWindow::writeSettings() {
  QSettings s;
  s.setValue(QStringLiteral("geometry"), saveGeometry());
  if (m_presentation->active()) m_presentation->leave();  // remember the working layout
  s.setValue(QStringLiteral("layout"), m_layouts->capture());
  s.setValue(QStringLiteral("editor/pointSize"), m_editor->pointSize());
  s.setValue(QStringLiteral("editor/lineNumbers"), m_lineNumbersAct->isChecked());
  s.setValue(QStringLiteral("sceneBesidePlot"), m_splitSceneAct->isChecked());
  s.setValue(QStringLiteral("semantics"), semanticsId());
}

ExamplesBrowser* MainWindow::openExamplesBrowser() {
  if (!m_examplesBrowser) {
    m_examplesBrowser = new ExamplesBrowser(m_files->root(), this);
    m_examplesBrowser->setAttribute(Qt::WA_DeleteOnClose);
    connect(m_examplesBrowser, &ExamplesBrowser::exampleChosen, this, [this](const QString& p) {
      if (p != m_currentFile) openFile(p);
    });
  }
  m_examplesBrowser->show();
  m_examplesBrowser->raise();
  return m_examplesBrowser;
}

void MainWindow::updateLayoutsMenu() {
  m_layoutsMenu->clear();
  m_layoutsMenu->addAction(tr("&Save Layout As..."), this, [this] {
    bool ok = false;
    QString name = QInputDialog::getText(this, tr("Save Layout"),
                                         tr("Name of this arrangement of panes (e.g. Lecture):"),
                                         QLineEdit::Normal, QString(), &ok)
                       .trimmed();
    if (ok && !name.isEmpty()) m_layouts->save(name);
  });
  QStringList names = m_layouts->names();
  if (names.isEmpty()) return;
  m_layoutsMenu->addSeparator();
  for (const QString& name : names)
    m_layoutsMenu->addAction(name, this, [this, name] { m_layouts->restore(name); });
  QMenu* remove = m_layoutsMenu->addMenu(tr("&Remove"));
  for (const QString& name : names)
    remove->addAction(name, this, [this, name] { m_layouts->remove(name); });
}

void MainWindow::updateRecentActions() {
  QStringList files = QSettings().value(QStringLiteral("recentFiles")).toStringList();
  int n = std::min<int>(static_cast<int>(files.size()), kMaxRecent);
  for (int i = 0; i < kMaxRecent; ++i) {
    if (i < n) {
      m_recentActs[i]->setText(
          QStringLiteral("&%1 %2").arg(i + 1).arg(QFileInfo(files[i]).fileName()));
      m_recentActs[i]->setData(files[i]);
      m_recentActs[i]->setToolTip(files[i]);
      m_recentActs[i]->setVisible(true);
    } else {
      m_recentActs[i]->setVisible(false);
    }
  }
  m_recentMenu->setEnabled(n > 0);
}

// --- files ---------------------------------------------------------------------------------

bool MainWindow::isModified() const {
  return m_editor->document()->isModified();
}

bool MainWindow::maybeSave() {
  if (!isModified()) return true;
  SaveChoice choice = m_testChoice;
  if (choice == SaveChoice::Ask) {
    QMessageBox box(
        QMessageBox::Warning, tr("Unsaved changes"),
        tr("%1 has unsaved changes.")
            .arg(m_currentFile.isEmpty() ? tr("[Untitled]") : QFileInfo(m_currentFile).fileName()),
        QMessageBox::NoButton, this);
    QPushButton* saveBtn = box.addButton(tr("Save and continue"), QMessageBox::AcceptRole);
    QPushButton* discardBtn =
        box.addButton(tr("Discard and continue"), QMessageBox::DestructiveRole);
    box.addButton(QMessageBox::Cancel);
    box.setDefaultButton(saveBtn);
    box.exec();
    choice = box.clickedButton() == saveBtn      ? SaveChoice::Save
             : box.clickedButton() == discardBtn ? SaveChoice::Discard
                                                 : SaveChoice::Cancel;
  }
  switch (choice) {
    case SaveChoice::Save:
      return save();
    case SaveChoice::Discard:
      return true;
    default:
      return false;
  }
}

void MainWindow::newFile() {
  if (m_runner->isActive() || !maybeSave()) return;
  m_highlighter->setLazy(false);
  m_editor->clear();
  m_runner->clearResults();
  setCurrentFile(QString());
}

void MainWindow::open() {
  if (m_runner->isActive() || !maybeSave()) return;
  QString dir = m_currentFile.isEmpty() ? m_files->root() : QFileInfo(m_currentFile).absolutePath();
  QString path = QFileDialog::getOpenFileName(
      this, tr("Open model"), dir, tr("Acumen models (*.acm);;README (README*);;All files (*)"));
  if (!path.isEmpty()) loadFile(path);
}

bool MainWindow::openFile(const QString& path) {
  if (m_runner->isActive()) {
    statusBar()->showMessage(tr("Stop the run before opening another file"), 3000);
    return false;
  }
  if (!maybeSave()) {
    m_files->follow(m_currentFile);
    return false;
  }
  return loadFile(path);
}

bool MainWindow::loadFile(const QString& path) {
  QFile file(path);
  QFileInfo info(path);
  if (!info.exists() || !info.isFile() || !file.open(QIODevice::ReadOnly)) {
    QString why = !info.exists()   ? tr("the file does not exist")
                  : !info.isFile() ? tr("it is not a file")
                                   : file.errorString();
    m_console->logDiagnostic(ConsoleWidget::Error, tr("Cannot open %1: %2").arg(path, why));
    if (!qEnvironmentVariableIsSet("ACUMEN_NO_DIALOGS"))
      QMessageBox::warning(this, tr("Acumen"), tr("Cannot open %1:\n%2.").arg(path, why));
    return false;
  }
  QGuiApplication::setOverrideCursor(Qt::WaitCursor);
  QString text = QString::fromUtf8(file.readAll());
  m_highlighter->setEnabled(isModelFile(path));
  m_highlighter->setLazy(text.size() > kLazyHighlightChars);
  m_highlighter->formatVisible(0, 80);
  m_editor->setDiagnostics({});
  m_editor->setPlainText(text);
  QGuiApplication::restoreOverrideCursor();
  m_runner->clearResults();
  m_scene->reset();
  // A new model opens on its plot; a run with _3D data switches to the 3D tab (10.9).
  m_results->setCurrentWidget(m_plot);
  setCurrentFile(path);
  statusBar()->showMessage(tr("Loaded %1").arg(QFileInfo(path).fileName()), 2000);
  if (text.size() <= kMaxLiveCheckChars) checkNow();
  return true;
}

bool MainWindow::save() {
  if (m_currentFile.isEmpty()) return saveAs();
  return saveFile(m_currentFile);
}

bool MainWindow::saveAs() {
  QString dir = m_currentFile.isEmpty() ? m_files->root() : m_currentFile;
  // The dialog asks before overwriting (11.11).
  QString path = QFileDialog::getSaveFileName(this, tr("Save model"), dir,
                                              tr("Acumen models (*.acm);;All files (*)"));
  if (path.isEmpty()) return false;
  return saveFile(path);
}

bool MainWindow::saveFile(const QString& path) {
  if (QFileInfo(path).absoluteFilePath() == m_currentFile && m_diskStamp.changedOnDisk(path)) {
    const ChangedOnDiskChoice choice = askChangedOnDisk(this, path);
    if (choice == ChangedOnDiskChoice::SaveAs) return saveAs();
    if (choice == ChangedOnDiskChoice::Cancel) {
      m_console->logDiagnostic(
          ConsoleWidget::Warning,
          tr("Not saved: %1 was changed on disk by another program").arg(path));
      return false;
    }
  }
  QSaveFile file(path);
  QString error;
  if (file.open(QIODevice::WriteOnly)) {
    file.write(m_editor->toPlainText().toUtf8());
    if (!file.commit()) error = file.errorString();
  } else {
    error = file.errorString();
  }
  if (!error.isEmpty()) {
    error = explainSaveError(path, m_editor->toPlainText().toUtf8().size(), error);
    m_console->logDiagnostic(ConsoleWidget::Error, tr("Cannot save %1: %2").arg(path, error));
    if (!qEnvironmentVariableIsSet("ACUMEN_NO_DIALOGS"))
      QMessageBox::warning(this, tr("Cannot save"), saveFailureText(path, error));
    return false;
  }
  setCurrentFile(path);
  m_autosave.clearMirror();
  statusBar()->showMessage(tr("Saved %1").arg(QFileInfo(path).fileName()), 2000);
  return true;
}

void MainWindow::setCurrentFile(const QString& path) {
  m_currentFile = path.isEmpty() ? QString() : QFileInfo(path).absoluteFilePath();
  m_diskStamp = DiskStamp::of(m_currentFile);
  m_editor->document()->setModified(false);
  m_highlighter->setEnabled(isModelFile(m_currentFile));
  if (!m_currentFile.isEmpty() && !m_scripted) {
    QSettings s;
    QStringList files = s.value(QStringLiteral("recentFiles")).toStringList();
    files.removeAll(m_currentFile);
    files.prepend(m_currentFile);
    while (files.size() > kMaxRecent) files.removeLast();
    s.setValue(QStringLiteral("recentFiles"), files);
    updateRecentActions();
    m_files->follow(m_currentFile);
  }
  updateTitle();
}

void MainWindow::updateTitle() {
  QString name = m_currentFile.isEmpty() ? tr("[Untitled]") : QFileInfo(m_currentFile).fileName();
  m_fileLabel->setText(isModified() ? name + tr(" (unsaved)") : name);
  m_fileLabel->setToolTip(m_currentFile);
  setWindowTitle(
      QStringLiteral("%1%2 - Acumen").arg(name, isModified() ? QStringLiteral("*") : QString()));
}

void MainWindow::mirrorBuffer() {
  if (isModified() && !m_scripted) m_autosave.mirror(m_editor->toPlainText(), m_currentFile);
}

void MainWindow::offerRecovery() {
  if (qEnvironmentVariableIsSet("ACUMEN_NO_DIALOGS")) return;
  for (const OrphanSession& o : Autosave::orphans()) {
    QString what = o.originalPath.isEmpty() ? tr("an untitled model") : o.originalPath;
    auto answer = QMessageBox::question(
        this, tr("Recover unsaved work"),
        tr("Acumen did not exit cleanly last time. Unsaved changes to %1 were kept.\n"
           "Open them now? (No deletes them.)")
            .arg(what),
        QMessageBox::Yes | QMessageBox::No | QMessageBox::Cancel);
    if (answer == QMessageBox::Yes) {
      if (!maybeSave()) return;
      QFile f(o.backupPath);
      if (f.open(QIODevice::ReadOnly)) {
        m_editor->setPlainText(QString::fromUtf8(f.readAll()));
        m_currentFile = o.originalPath;
        m_diskStamp = DiskStamp();  // the recovered text replaces whatever the file holds
        m_editor->document()->setModified(true);
        updateTitle();
        m_console->log(tr("Recovered unsaved changes of %1.").arg(what));
      }
      Autosave::discard(o);
      return;
    }
    if (answer == QMessageBox::No) Autosave::discard(o);
    if (answer == QMessageBox::Cancel) return;
  }
}

void MainWindow::recover() {
  if (m_runner->isActive() || !maybeSave()) return;
  QString path = QFileDialog::getOpenFileName(this, tr("Recover a backup"), Autosave::folder(),
                                              tr("Acumen models (*.acm)"));
  if (path.isEmpty()) return;
  if (loadFile(path)) {
    // A backup is not the user's file: saving must ask where to.
    m_currentFile.clear();
    m_editor->document()->setModified(true);
    updateTitle();
  }
}

void MainWindow::exportTable() {
  QString path = QFileDialog::getSaveFileName(this, tr("Export table"), QString(),
                                              tr("Tab-separated text (*.txt *.tsv);;CSV (*.csv)"));
  if (path.isEmpty()) return;
  QString error;
  if (!m_table->exportTo(path, path.endsWith(QStringLiteral(".csv")) ? ',' : '\t', &error))
    QMessageBox::warning(this, tr("Acumen"), tr("Cannot export the table:\n%1").arg(error));
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QList<QUrl> urls = event->mimeData()->urls();
  if (!urls.isEmpty() && urls.first().isLocalFile()) {
    openFile(urls.first().toLocalFile());
    event->acceptProposedAction();
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (m_scripted) {  // a scripted window leaves the user's settings and backups alone
    event->accept();
    return;
  }
  if (m_runner->isActive()) {
    auto answer = qEnvironmentVariableIsSet("ACUMEN_NO_DIALOGS") || m_testChoice != SaveChoice::Ask
                      ? QMessageBox::Yes
                      : QMessageBox::question(this, tr("Acumen"),
                                              tr("A simulation is running. Stop it and exit?"));
    if (answer != QMessageBox::Yes) {
      event->ignore();
      return;
    }
    m_runner->stopAndWait();
  }
  if (!maybeSave()) {
    event->ignore();
    return;
  }
  writeSettings();
  m_autosave.clearMirror();
  event->accept();
}

// --- checking and running --------------------------------------------------------------------

void MainWindow::scheduleCheck() {
  if (m_editor->document()->characterCount() > kMaxLiveCheckChars) return;
  m_checkTimer->start();
}

void MainWindow::checkNow() {
  m_checkTimer->stop();
  if (!m_highlighter->isEnabled()) {
    m_editor->setDiagnostics({});
    return;
  }
  if (m_checker->watcher.isRunning()) {  // the finished handler re-schedules
    return;
  }
  m_checker->pendingRevision = m_editor->document()->revision();
  m_checker->watcher.setFuture(
      QtConcurrent::run(&checkModel, m_editor->toPlainText(), QFileInfo(m_currentFile).fileName()));
}

QString MainWindow::semanticsId() const {
  QAction* a = m_semanticsGroup->checkedAction();
  return a ? a->data().toString() : QString();
}

QString MainWindow::effectiveSemanticsId() const {
  QString id = semanticsId();
  if (!id.isEmpty()) return id;
  if (!m_checker->last.fileSemanticsId.isEmpty()) return m_checker->last.fileSemanticsId;
  return RunController::defaultSemantics();
}

bool MainWindow::selectSemantics(const QString& id) {
  for (QAction* a : m_semanticsGroup->actions()) {
    if (a->data().toString() == id) {
      a->setChecked(true);
      endComparison();
      updateSemanticsLabel();
      return true;
    }
  }
  return false;
}

void MainWindow::updateSemanticsLabel() {
  if (!m_semanticsLabel) return;
  if (!m_compareIds.isEmpty()) {
    m_semanticsLabel->setText(
        tr("Comparing: %1").arg(m_compareIds.join(QStringLiteral(" \u2194 "))));
    return;
  }
  QAction* a = m_semanticsGroup->checkedAction();
  if (a && !a->data().toString().isEmpty()) {
    m_semanticsLabel->setText(tr("Semantics: %1").arg(a->text()));
  } else if (!m_checker->last.fileSemanticsName.isEmpty()) {
    // The one the next run will use: the file's #semantics, or its dialect's default.
    m_semanticsLabel->setText(
        tr("Semantics: %1 (from the file)").arg(m_checker->last.fileSemanticsName));
  } else {
    m_semanticsLabel->setText(tr("Semantics: from the file"));
  }
}

QVector<RunController*> MainWindow::compareRunners() const {
  return m_compareRunners;
}

bool MainWindow::anyRunActive() const {
  if (m_runner->isActive()) return true;
  for (RunController* r : m_compareRunners)
    if (r->isActive()) return true;
  return false;
}

bool MainWindow::compareWith(const QStringList& ids) {
  QStringList known;
  for (const SemanticsEntry& s : RunController::semanticsList()) known << s.id;
  if (ids.size() < 2 || QStringList(ids).removeDuplicates() != 0) return false;
  for (const QString& id : ids)
    if (!known.contains(id)) return false;
  if (anyRunActive()) return false;
  endComparison();
  m_compareIds = ids;
  for (int k = 1; k < ids.size(); ++k) {
    auto* r = new RunController(this);
    const QString id = ids[k];
    connect(r, &RunController::rowsAppended, m_plot, &PlotView::refresh);
    connect(r, &RunController::rowsAppended, m_scene, [this] { m_scene->ghostsChanged(false); });
    connect(r, &RunController::finished, m_scene, [this] { m_scene->ghostsChanged(true); });
    connect(r, &RunController::rowsAppended, m_table, &TableView::refresh);
    connect(r, &RunController::stateChanged, this, &MainWindow::updateRunState);
    connect(r, &RunController::finished, this, [this, r, id] { onCompareRunFinished(r, id); });
    connect(r, &RunController::message, m_console,
            [this, id](const QString& t) { m_console->log(QStringLiteral("[%1] %2").arg(id, t)); });
    m_compareRunners << r;
  }
  QVector<QPair<QString, const RunController*>> others;
  for (int k = 0; k < m_compareRunners.size(); ++k)
    others.push_back({ids[k + 1], m_compareRunners[k]});
  m_plot->setComparison(ids[0], others);
  QVector<SceneView::Ghost> ghosts;  // the 3D view: the other runs as ghosted copies
  for (int k = 0; k < m_compareRunners.size(); ++k)
    ghosts.push_back({ids[k + 1], PlotView::runColour(k + 1), m_compareRunners[k]});
  m_scene->setComparison(ids[0], PlotView::runColour(0), ghosts);
  m_table->setComparison(ids[0], others);
  updateSemanticsLabel();
  m_console->log(tr("Comparing %1: the next runs run the model under each at once; the plot "
                    "draws them in one colour each.")
                     .arg(ids.join(QStringLiteral(", "))));
  return true;
}

void MainWindow::endComparison() {
  if (m_compareIds.isEmpty()) return;
  m_plot->setComparison(QString(), {});
  m_scene->setComparison(QString(), QColor(), {});
  m_table->setComparison(QString(), {});
  for (RunController* r : m_compareRunners) {
    r->stopAndWait();
    r->deleteLater();
  }
  m_compareRunners.clear();
  m_compareIds.clear();
  updateSemanticsLabel();
}

// The dialog of Compare with...: the current semantics and the ones to draw over it.
void MainWindow::chooseComparison() {
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Compare Semantics"));
  auto* layout = new QVBoxLayout(&dialog);
  QString current = effectiveSemanticsId();
  layout->addWidget(new QLabel(
      tr("Run the model under the semantics ticked here at once; the first ticked one is the "
         "main run (table, 3D, events), the others are drawn over it in the plot.")));
  auto* list = new QListWidget;
  for (const SemanticsEntry& s : RunController::semanticsList()) {
    auto* item = new QListWidgetItem(QStringLiteral("%1 (%2)").arg(s.name, s.id), list);
    item->setData(Qt::UserRole, s.id);
    item->setToolTip(s.description);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    bool on = m_compareIds.isEmpty() ? (s.id == current || s.id == QStringLiteral("dopri45"))
                                     : m_compareIds.contains(s.id);
    item->setCheckState(on ? Qt::Checked : Qt::Unchecked);
  }
  layout->addWidget(list);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  layout->addWidget(buttons);
  auto ticked = [list] {
    QStringList ids;
    for (int i = 0; i < list->count(); ++i)
      if (list->item(i)->checkState() == Qt::Checked)
        ids << list->item(i)->data(Qt::UserRole).toString();
    return ids;
  };
  auto update = [&] { buttons->button(QDialogButtonBox::Ok)->setEnabled(ticked().size() >= 2); };
  connect(list, &QListWidget::itemChanged, &dialog, update);
  update();
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  QStringList ids = ticked();
  // The main run first: the semantics of the menu when it is ticked.
  if (ids.removeOne(current)) ids.prepend(current);
  if (compareWith(ids)) startRun(false);
}

void MainWindow::onCompareRunFinished(RunController* runner, const QString& id) {
  const RunOutcome& out = runner->outcome();
  for (const RunDiagnostic& d : out.diagnostics)
    m_console->logDiagnostic(d.error ? ConsoleWidget::Error : ConsoleWidget::Warning,
                             QStringLiteral("[%1] %2").arg(id, d.rendered), -1, -1);
  if (out.ran) {
    RunData::Reader r(runner->data());
    double end = r && r->rowCount() > 0 ? r->time(r->rowCount() - 1) : 0;
    m_console->log(out.failed ? tr("[%1] the run stopped at time %2 (its curves end there); "
                                   "the other runs go on.")
                                    .arg(id)
                                    .arg(end, 0, 'g', 10)
                              : tr("[%1] %2 rows to time %3 in %4s")
                                    .arg(id)
                                    .arg(r ? r->rowCount() : 0)
                                    .arg(end, 0, 'g', 10)
                                    .arg(out.seconds, 0, 'f', 3));
  }
  m_plot->runFinished();
  m_table->refresh();
  updateRunState();
}

void MainWindow::runOrPause() {
  switch (m_runner->state()) {
    case RunController::State::Running:
      m_runner->pause();
      for (RunController* r : m_compareRunners) r->pause();
      m_console->log(tr("Paused."));
      break;
    case RunController::State::Paused:
      m_console->log(tr("Resuming..."));
      m_runner->resume();
      for (RunController* r : m_compareRunners) r->resume();
      break;
    case RunController::State::Idle:
      startRun(false);
      break;
  }
}

void MainWindow::step() {
  if (m_runner->state() == RunController::State::Idle)
    startRun(true);
  else
    m_runner->stepOnce();
  for (RunController* r : m_compareRunners)
    if (r->isActive()) r->stepOnce();
}

void MainWindow::stop() {
  if (!anyRunActive()) return;
  m_stopRequested = true;
  m_runner->stop();
  for (RunController* r : m_compareRunners) r->stop();
}

void MainWindow::reset() {
  m_runner->stopAndWait();
  m_runner->clearResults();
  for (RunController* r : m_compareRunners) {
    r->stopAndWait();
    r->clearResults();
  }
  m_progress->setValue(0);
  m_progress->setFormat(QString());
  m_plot->refresh();
  m_table->refresh();
  m_scene->refresh();
  m_events->refresh();
}

SweepDialog* MainWindow::openSweep() {
  // One dialog per model text: a sweep already open over the same text is raised.
  QString name = m_currentFile.isEmpty() ? QStringLiteral("[Untitled]") : m_currentFile;
  if (m_sweep && !m_sweep->isRunning()) m_sweep->deleteLater();
  if (!m_sweep || !m_sweep->isRunning()) {
    m_sweep = new SweepDialog(m_editor->toPlainText(), name, semanticsId(), this);
    connect(m_sweep, &SweepDialog::openRun, this, [this](const QStringList& values, int run) {
      runWithInitialValues(values, tr("run %1 of the sweep").arg(run));
    });
  }
  m_sweep->show();
  m_sweep->raise();
  m_sweep->activateWindow();
  return m_sweep;
}

void MainWindow::runWithInitialValues(const QStringList& initialValues, const QString& label) {
  if (m_runner->isActive()) m_runner->stopAndWait();
  m_console->log(tr("Opening %1: %2").arg(label, initialValues.join(QStringLiteral(", "))));
  startRun(false, initialValues);
}

void MainWindow::startRun(bool stepOnly, const QStringList& initialValues) {
  QString text = m_editor->toPlainText();
  if (!m_scripted) m_autosave.writeBackup(text);
  m_console->dimOlderMessages();
  m_console->log(tr("Starting..."));
  m_stopRequested = false;
  m_lastRunText = text;
  m_progress->setValue(0);
  m_progress->setFormat(QString());
  QString name = m_currentFile.isEmpty() ? QStringLiteral("[Untitled]") : m_currentFile;
  // Comparing: the other runs start first (each on its own worker), the main run last.
  for (int k = 0; k < m_compareRunners.size(); ++k)
    m_compareRunners[k]->start(text, name, m_compareIds[k + 1], stepOnly, initialValues);
  QString mainSemantics = m_compareIds.isEmpty() ? semanticsId() : m_compareIds.front();
  if (!m_runner->start(text, name, mainSemantics, stepOnly, initialValues)) {
    // Static errors: nothing ran; show every diagnostic and mark the editor.
    m_console->log(tr("The model has errors; nothing was simulated."));
    onRunFinished();
    return;
  }
  m_plot->reset();
  m_table->refresh();
  m_scene->reset();
  m_events->refresh();
}

void MainWindow::onRunFinished() {
  const RunOutcome& out = m_runner->outcome();
  QVector<EditorDiagnostic> marks;
  Utf8Index index(m_lastRunText);
  for (const RunDiagnostic& d : out.diagnostics) {
    int b = d.hasRange ? index.toChar(d.begin) : -1;
    int e = d.hasRange ? index.toChar(d.end) : -1;
    m_console->logDiagnostic(d.error ? ConsoleWidget::Error : ConsoleWidget::Warning, d.rendered, b,
                             e);
    if (d.hasRange) marks.push_back({b, e, d.error, d.message});
  }
  if (!marks.isEmpty() && m_editor->toPlainText() == m_lastRunText) m_editor->setDiagnostics(marks);
  if (out.ran) {
    if (m_stopRequested) m_console->log(tr("Stopped."));
    m_console->log(tr("Time to run simulation: %1s").arg(out.seconds, 0, 'f', 3));
  }
  m_plot->runFinished();
  m_table->refresh();
  m_scene->runFinished();
  m_events->refresh();
  // 10.9: a completed run with _3D data switches to the 3D tab and plays it.
  if (out.ran && out.completed && !m_stopRequested && m_scene->hasFrames() && !m_runDone) {
    if (m_results->indexOf(m_scene) >= 0) m_results->setCurrentWidget(m_scene);
    m_scene->play();
  } else if (out.ran && !m_scene->hasFrames() && m_results->currentWidget() == m_scene) {
    m_results->setCurrentWidget(m_plot);
  }
  if (m_runDone) {
    auto done = std::move(m_runDone);
    m_runDone = nullptr;
    done(out.ran && out.diagnostics.empty() ? true : out.ran && !out.failed);
  }
}

void MainWindow::runToEnd(std::function<void(bool ok)> done) {
  m_runDone = std::move(done);
  startRun(false);
}

void MainWindow::updateRunState() {
  RunController::State st = m_runner->state();
  bool active = st != RunController::State::Idle;
  m_editor->setRunning(active);
  m_runAct->setText(st == RunController::State::Running ? tr("&Pause") : tr("&Run"));
  m_runAct->setIcon(style()->standardIcon(
      st == RunController::State::Running ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  m_runAct->setToolTip(st == RunController::State::Running  ? tr("Pause (Ctrl+R)")
                       : st == RunController::State::Paused ? tr("Resume (Ctrl+R)")
                                                            : tr("Run (Ctrl+R)"));
  active = active || anyRunActive();
  m_stopAct->setEnabled(active);
  m_compareAct->setEnabled(!active);
  m_newAct->setEnabled(!active);
  m_openAct->setEnabled(!active);
  m_recoverAct->setEnabled(!active);
  m_exportAct->setEnabled(!active);
  m_recentMenu->setEnabled(!active);
  m_semanticsMenu->setEnabled(!active);
  m_files->setEnabled(!active);
}

void MainWindow::setSceneBesidePlot(bool on) {
  if (m_splitSceneAct->isChecked() != on) {
    m_splitSceneAct->setChecked(on);  // comes back here through toggled
    return;
  }
  bool inTab = m_results->indexOf(m_scene) >= 0;
  if (on && inTab) {
    m_results->removeTab(m_results->indexOf(m_scene));
    m_rightSplitter->addWidget(m_scene);
    m_scene->show();
    m_rightSplitter->setSizes({1, 1});
  } else if (!on && !inTab) {
    m_results->addTab(m_scene, tr("_3D"));
  }
}

void MainWindow::flashConsoleTab() {
  QTabBar* bar = m_leftTabs->tabBar();
  int i = m_leftTabs->indexOf(m_console);
  bar->setTabTextColor(i, QColor(0xd0, 0x00, 0x00));
  QTimer::singleShot(1500, bar, [bar, i] { bar->setTabTextColor(i, QColor()); });
}

void MainWindow::showHelp(const QString& page) {
  auto* w = new HelpWindow(page, this);
  w->setAttribute(Qt::WA_DeleteOnClose);
  w->show();
}

}  // namespace acumen::ide
