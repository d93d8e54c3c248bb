// The core headers come before any Qt header: Qt's `slots` macro would otherwise rewrite
// Store::slots (core/eval/store.h).
#include "app/engine_environment.h"
#include "core/eval/store.h"
#include "core/scene/bounds.h"
#include "core/scene/frames.h"
#include "core/scene/scene.h"
#include "core/sim/pipeline.h"
#include "core/sim/semantics.h"
#include "core/sim/simulation.h"
#include "core/sim/trace.h"
#include "core/support/source.h"

#include <QFileInfo>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "app/ide/engine_session.h"
#include "app/ide/event_log.h"
#include "app/ide/limits_dialog.h"

namespace acumen::ide {
namespace {

RunDiagnostic toRunDiagnostic(const SourceFile& file, const Diagnostic& d) {
  RunDiagnostic r;
  r.error = d.severity == Severity::Error;
  r.hasRange = d.range.end > 0 || d.range.begin > 0;
  r.begin = d.range.begin;
  r.end = d.range.end;
  r.message = QString::fromStdString(d.message);
  r.rendered = QString::fromStdString(renderDiagnostic(file, d));
  return r;
}

// The core trace seen as table columns: vector fields of numbers split into one column per
// element, by the length of their first value (as the CLI's CSV does). Each row's `_3D` is
// turned into its frame as it arrives (scene::FrameBuilder, as acumen-cli render does): an
// invalid `_3D` stops the run with its source position (10.10), and the frames' bounds are
// gathered for the camera that frames the run.
class TraceColumns final : public TraceAccess, public sim::RowListener {
 public:
  TraceColumns(const CompiledModel& model, QString objDirectory)
      : m_frames(model, objDirectory.toStdString()), m_display(model, objDirectory.toStdString()) {
    // The state variables of each class: the fields it integrates.
    for (const ClassInfo& c : model.classes)
      for (size_t k = 0; k < c.fields.size() && k < c.hasDerivative.size(); ++k)
        if (c.hasDerivative[k]) m_stateFields.insert(c.name + '\0' + c.fields[k].str());
  }

  // Called by the simulation on the worker thread; the views' lock is taken only to append.
  void onRow(const sim::RowView& row) override {
    if (!m_sceneFailed) {
      if (m_frames.build(row, m_rowScene, m_sceneDiag))
        scene::addScene(m_rowScene, m_nextBounds);
      else
        m_sceneFailed = true;
    }
    std::lock_guard<std::mutex> g(*m_lock);
    m_trace.onRow(row);
    m_bounds = m_nextBounds;
    sync();
  }
  bool sceneFailed() const { return m_sceneFailed; }
  const Diagnostic& sceneDiagnostic() const { return m_sceneDiag; }
  void setLock(std::mutex* m) { m_lock = m; }

  int rowCount() const override { return static_cast<int>(m_trace.rowCount()); }
  int columnCount() const override { return static_cast<int>(m_columns.size()); }
  const ColumnInfo& column(int c) const override { return m_columns[c].info; }
  double time(int row) const override { return m_trace.time(static_cast<size_t>(row)); }

  double number(int row, int c) const override {
    const Value* v = cell(row, c);
    if (!v) return std::nan("");
    if (v->isNumber()) return v->asDouble();
    return std::nan("");
  }

  QString text(int row, int c) const override {
    const Value* v = cell(row, c);
    if (!v) {
      // 11.9: a numeric column whose later value is not a number shows NaN; empty means the
      // object does not exist in that row.
      const Mapped& m = m_columns[c];
      const Value* whole = m_trace.value(static_cast<size_t>(row), m.traceColumn);
      return whole && m.info.numeric ? QStringLiteral("NaN") : QString();
    }
    if (m_columns[c].info.numeric)
      return v->isNumber() ? QString::fromStdString(formatDouble(v->asDouble()))
                           : QStringLiteral("NaN");
    return QString::fromStdString(formatValue(*v, [this](uint32_t store) {
      auto it = m_idOfStore.find(store);
      return it == m_idOfStore.end() ? "#?" : it->second;
    }));
  }

  void lifetime(int c, int& first, int& last) const override {
    const sim::Trace::Column& col = m_trace.column(m_columns[c].traceColumn);
    const sim::Trace::ObjectInfo& o = m_trace.objects()[col.object];
    first = static_cast<int>(col.firstRow);
    last = static_cast<int>(std::min(o.endRow, col.firstRow + col.values.size()));
  }

  bool plotList(int c, QStringList& fields) const override {
    const sim::Trace::Column& col = m_trace.column(m_columns[c].traceColumn);
    int pc = col.object < m_plotColumn.size() ? m_plotColumn[col.object] : -1;
    if (pc < 0) return false;
    const sim::Trace::ObjectInfo& o = m_trace.objects()[col.object];
    size_t end = std::min(o.endRow, m_trace.rowCount());
    const Value* v = end > 0 ? m_trace.value(end - 1, static_cast<size_t>(pc)) : nullptr;
    if (!v || !v->isVector()) return false;
    fields.clear();
    for (const Value& e : v->elems())
      if (e.isString()) fields << QString::fromStdString(e.str());
    return true;
  }

  bool hasScene() const override { return m_hasScene; }

  bool sceneAt(int row, scene::Scene& out, std::string* error) const override {
    Diagnostic diag;
    const bool axes = out.showAxes;
    if (m_display.build(m_trace, static_cast<size_t>(row), out, diag)) return true;
    out.showAxes = axes;
    if (error) *error = diag.message;
    return false;
  }

  scene::Bounds sceneBounds() const override { return m_bounds; }
  const EventLog* events() const override { return m_events; }
  void setEvents(const EventLog* e) { m_events = e; }

  const sim::Trace& trace() const { return m_trace; }

 private:
  struct Mapped {
    ColumnInfo info;
    size_t traceColumn = 0;
    int element = -1;
  };

  const Value* cell(int row, int c) const {
    const Mapped& m = m_columns[c];
    const Value* v = m_trace.value(static_cast<size_t>(row), m.traceColumn);
    if (!v || m.element < 0) return v;
    if (!v->isVector() || m.element >= static_cast<int>(v->size())) return nullptr;
    return &v->elems()[m.element];
  }

  void sync() {
    for (const sim::Trace::ObjectInfo& o : m_trace.objects()) {
      if (o.column3D >= 0) m_hasScene = true;
      m_idOfStore.emplace(o.storeIndex, o.id);
    }
    for (; m_seen < m_trace.columnCount(); ++m_seen) {
      const sim::Trace::Column& col = m_trace.column(m_seen);
      const sim::Trace::ObjectInfo& o = m_trace.objects()[col.object];
      Mapped m;
      m.traceColumn = m_seen;
      m.info.objectName =
          QStringLiteral("(%1 : %2)")
              .arg(QString::fromStdString(o.id), QString::fromStdString(o.className));
      m.info.fieldName = QString::fromStdString(col.field);
      m.info.simulator = o.storeIndex == Store::kSimulator;
      m.info.internal = col.field == "_3D" || col.field == "_3DView";
      m.info.state = m_stateFields.count(o.className + '\0' + col.field) > 0;
      if (col.field == "_plot") {
        if (m_plotColumn.size() <= col.object) m_plotColumn.resize(col.object + 1, -1);
        m_plotColumn[col.object] = static_cast<int>(m_seen);
      }
      const Value* first = col.values.empty() ? nullptr : &col.values.front();
      bool numberVector = first && first->isVector() && first->size() > 0;
      if (numberVector)
        for (const Value& e : first->elems()) numberVector = numberVector && e.isNumber();
      if (numberVector && !m.info.internal) {
        for (size_t k = 0; k < first->size(); ++k) {
          Mapped e = m;
          e.element = static_cast<int>(k);
          e.info.element = e.element;
          e.info.numeric = true;
          e.info.name =
              QString::fromStdString(sim::columnHeader(o.id, o.className, col.field, e.element));
          m_columns.push_back(std::move(e));
        }
      } else {
        m.info.numeric = first && first->isNumber();
        m.info.name = QString::fromStdString(col.header);
        m_columns.push_back(std::move(m));
      }
    }
  }

  sim::Trace m_trace;
  std::mutex* m_lock = nullptr;
  std::vector<Mapped> m_columns;
  size_t m_seen = 0;
  bool m_hasScene = false;
  std::unordered_map<uint32_t, std::string> m_idOfStore;
  std::unordered_set<std::string> m_stateFields;  // "Class\0field" of the integrated fields
  std::vector<int> m_plotColumn;                  // per trace object: its _plot column or -1
  scene::FrameBuilder m_frames;                   // worker thread: validation and bounds
  mutable scene::FrameBuilder m_display;          // GUI thread, under the lock: the shown frame
  scene::Scene m_rowScene;
  scene::Bounds m_nextBounds, m_bounds;  // m_bounds is read under the lock
  bool m_sceneFailed = false;
  Diagnostic m_sceneDiag;
  const EventLog* m_events = nullptr;
};

class CoreSession final : public EngineSession, public sim::EventListener {
 public:
  CoreSession(LoadedModel loaded, QString objDirectory)
      // The compiled model lives on the heap (unique_ptr): the reference survives the move.
      : m_columns(*loaded.model, std::move(objDirectory)),
        m_events(*loaded.model, *loaded.file),
        m_loaded(std::move(loaded)),
        m_file(*m_loaded.file),
        m_sim(*m_loaded.simulation) {
    m_sim.addListener(&m_columns);
    m_sim.setEventListener(this);
    m_columns.setEvents(&m_events);
  }

  // Worker thread, during a discrete step: the views read the log under the same lock.
  void onEvent(const sim::DiscreteEvent& e) override {
    const Value& h = e.machine->store.slot(Store::kSimulator, kSimTimeStep);
    std::lock_guard<std::mutex> g(*m_lock);
    m_events.add(e, h.isNumber() ? h.asDouble() : 0.0);
  }

  bool advance(std::mutex& tracing, const std::atomic<bool>& cancel) override {
    m_columns.setLock(&tracing);
    m_lock = &tracing;
    m_sim.setCancelFlag(&cancel);
    sim::RunStatus st = sim::RunStatus::Running;
    if (!m_started) {
      m_started = true;
      st = m_sim.init();
    }
    if (st == sim::RunStatus::Running) st = m_sim.stepToNextRow();
    if (m_columns.sceneFailed()) st = sim::RunStatus::Error;  // 10.10: an invalid _3D stops it
    m_status = st;
    return st == sim::RunStatus::Running;
  }
  double time() const override { return m_sim.time(); }
  double endTime() const override { return m_sim.endTime(); }
  bool completed() const override { return m_status == sim::RunStatus::Finished; }
  bool failed() const override { return m_status == sim::RunStatus::Error; }
  QVector<RunDiagnostic> diagnostics() const override {
    QVector<RunDiagnostic> out;
    if (const Diagnostic* d = m_sim.error()) out.push_back(toRunDiagnostic(m_file, *d));
    if (m_columns.sceneFailed())
      out.push_back(toRunDiagnostic(m_file, m_columns.sceneDiagnostic()));
    return out;
  }
  const TraceAccess& access() const override { return m_columns; }

 private:
  TraceColumns m_columns;  // outlives the simulation that feeds it
  EventLog m_events;
  std::mutex* m_lock = nullptr;
  LoadedModel m_loaded;
  const SourceFile& m_file;
  sim::Simulation& m_sim;
  bool m_started = false;
  sim::RunStatus m_status = sim::RunStatus::Running;
};

}  // namespace

std::unique_ptr<EngineSession> EngineSession::create(const QString& text, const QString& fileName,
                                                     const QString& semanticsId,
                                                     QVector<RunDiagnostic>& diagnostics,
                                                     const QStringList& initialValues,
                                                     std::function<void(const QString&)> print) {
  RunRequest request;
  for (const QString& v : initialValues) request.initialValues.push_back(v.toStdString());
  request.semantics = sim::registry().find(semanticsId.toStdString());  // null: the default
  request.simulation.engine = app::engineOptionsFromEnvironment();
  applyLimitSettings(request.frontEnd, request.simulation.limits);  // Model > Limits...
  // `print` (DIALECT-2015 5.3) goes to the console (the CLI writes it on stderr).
  if (print)
    request.simulation.engine.print = [print](const std::string& t) {
      print(QString::fromStdString(t));
    };
  QByteArray utf8 = text.toUtf8();
  LoadedModel loaded = load(
      std::make_shared<const SourceFile>(
          fileName.toStdString(), std::string(utf8.constData(), static_cast<size_t>(utf8.size()))),
      request);
  for (const Diagnostic& d : loaded.diags.all())
    if (d.severity != Severity::Note) diagnostics.push_back(toRunDiagnostic(*loaded.file, d));
  if (!loaded.requestError.empty()) {
    QString m = QString::fromStdString(loaded.requestError);
    diagnostics.push_back({true, false, 0, 0, m, QStringLiteral("error: %1").arg(m)});
  }
  if (!loaded) return nullptr;
  // OBJ files live in the folder _3D beside the model (10.4).
  QFileInfo where(fileName);
  QString objDir =
      where.exists() ? where.absolutePath() + QStringLiteral("/_3D") : QStringLiteral("_3D");
  return std::make_unique<CoreSession>(std::move(loaded), objDir);
}

QVector<SemanticsEntry> RunController::semanticsList() {
  QVector<SemanticsEntry> out;
  for (const auto& s : sim::registry().all()) {
    const sim::SemanticsInfo& i = s->info();
    out.push_back({QString::fromStdString(i.id), QString::fromStdString(i.displayName),
                   QString::fromStdString(i.description)});
  }
  return out;
}

QString RunController::defaultSemantics() {
  return QString::fromStdString(sim::registry().defaultSemantics().info().id);
}

}  // namespace acumen::ide
