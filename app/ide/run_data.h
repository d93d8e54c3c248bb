// What the result views (plot, table, 3D) read while a run streams in. The worker appends to
// the core trace under a mutex; a view holds a RunData::Reader (which locks it) only while it
// reads a few cells, so appending never waits long and nothing is copied.
#pragma once

#include <QString>
#include <QStringList>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "core/scene/bounds.h"
#include "core/scene/scene.h"

namespace acumen::ide {

class EventLog;

// One table column (spec 11.9): an (object, field) pair, or one element of a vector field.
struct ColumnInfo {
  QString name;            // "(#0.1 : Ball).x'" or "(#0.1 : Ball).p[2]"
  QString objectName;      // "(#0.1 : Ball)"
  QString fieldName;       // "x'" or "p"
  int element = -1;        // vector element, or -1
  bool numeric = false;    // first value is a number (11.9)
  bool simulator = false;  // a column of the simulator object
  bool internal = false;   // _3D, _3DView and other non-plottable columns
  bool state = false;      // a state variable: the model integrates it (x with x' declared)
};

// Read access to the rows of a run. Implemented over the core trace (run_controller.cpp);
// all functions must be called with the RunData lock held.
class TraceAccess {
 public:
  virtual ~TraceAccess() = default;
  virtual int rowCount() const = 0;
  virtual int columnCount() const = 0;
  virtual const ColumnInfo& column(int c) const = 0;
  virtual double time(int row) const = 0;
  // The cell as a double; NaN when empty or not a number.
  virtual double number(int row, int column) const = 0;
  // The cell as the table shows it (11.9); empty when the object does not exist in that row.
  virtual QString text(int row, int column) const = 0;
  // Rows [first, last) in which the column's object exists.
  virtual void lifetime(int column, int& first, int& last) const = 0;
  // The `_plot` of the column's object (DIALECT-2015 5.2) in its latest row: false when it has
  // none; otherwise `fields` holds the names it lists (empty: none of its fields).
  virtual bool plotList(int column, QStringList& fields) const = 0;

  // Frames for the 3D view (10.9): frame k is output row k.
  virtual bool hasScene() const = 0;
  virtual bool sceneAt(int row, scene::Scene& out, std::string* error) const = 0;
  // The union of the shapes of every frame so far, for the camera that frames the run.
  virtual scene::Bounds sceneBounds() const = 0;
  // The run's discrete events (event_log.h), or null when the run does not record them.
  virtual const EventLog* events() const { return nullptr; }
};

class RunData {
 public:
  class Reader {
   public:
    explicit Reader(const RunData& d) : m_lock(d.m_mutex), m_data(d) {}
    const TraceAccess* operator->() const { return m_data.m_access; }
    const TraceAccess* get() const { return m_data.m_access; }
    explicit operator bool() const { return m_data.m_access != nullptr; }

   private:
    std::unique_lock<std::mutex> m_lock;
    const RunData& m_data;
  };

  std::mutex& mutex() const { return m_mutex; }
  void setAccess(const TraceAccess* a) { m_access = a; }  // with the lock held

 private:
  mutable std::mutex m_mutex;
  const TraceAccess* m_access = nullptr;
};

}  // namespace acumen::ide
