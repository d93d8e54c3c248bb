// Output rows (spec 8.11) and what consumes them: listeners are called once per row while the
// run proceeds (streaming); Trace keeps every row in columnar storage per (object, field) with
// object lifetimes for the IDE's table, plots and 3D view; CsvTraceWriter and
// JsonLinesTraceWriter stream rows to a file with bounded memory.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/eval/program.h"
#include "core/eval/store.h"

namespace acumen::sim {

// One output row, valid only during the listener call. Objects are in ascending id order (7.2);
// each object's fields are those of 8.11 in name order (className included; for the simulator
// className, endTime, expects, observes, resultType, time).
class RowView {
 public:
  RowView(const CompiledModel& m, const Store& st, const std::vector<uint32_t>& objects,
          size_t index, double time, ResultType rt)
      : m_(m), st_(st), objects_(objects), index_(index), time_(time), rt_(rt) {}

  size_t index() const { return index_; }  // 0 for the first row
  double time() const { return time_; }
  ResultType resultType() const { return rt_; }
  size_t objectCount() const { return objects_.size(); }
  uint32_t objectIndex(size_t i) const { return objects_[i]; }  // store index, stable for a run
  std::string objectId(size_t i) const { return st_.idText(objects_[i]); }
  const std::string& className(size_t i) const;
  size_t fieldCount(size_t i) const;
  const std::string& fieldName(size_t i, size_t k) const;
  Value fieldValue(size_t i, size_t k) const;
  // The value of field `name` of object i, or nullptr-like empty optional when it has none.
  const Value* field(size_t i, const std::string& name) const;
  const CompiledModel& model() const { return m_; }
  const Store& store() const { return st_; }
  std::string idOf(uint32_t storeIndex) const { return st_.idText(storeIndex); }

 private:
  const CompiledModel& m_;
  const Store& st_;
  const std::vector<uint32_t>& objects_;
  size_t index_;
  double time_;
  ResultType rt_;
};

class RowListener {
 public:
  virtual ~RowListener() = default;
  virtual void onRow(const RowView& row) = 0;
  // The run ended (normally, with an error, or cancelled); flush files here.
  virtual void onEnd() {}
};

// "(#0.1 : Ball).x'" and "(#0.1 : Ball).p[2]" (spec 11.9).
std::string columnHeader(const std::string& id, const std::string& cls, const std::string& field,
                         int element = -1);

// Every row of a run, column by column.
class Trace : public RowListener {
 public:
  struct Column {
    std::string header;  // (#0.1 : Ball).x
    size_t object;       // index into objects()
    std::string field;
    size_t firstRow;  // the column has values for rows firstRow .. firstRow + values.size() - 1
    std::vector<Value> values;
  };
  struct ObjectInfo {
    uint32_t storeIndex;
    std::string id;
    std::string className;
    size_t firstRow;
    size_t endRow;          // one past the last row it appears in (rowCount() while alive)
    int column3D = -1;      // column of its _3D field, or -1
    int column3DView = -1;  // column of its _3DView field, or -1
  };

  void onRow(const RowView& row) override;
  void clear();

  size_t rowCount() const { return times_.size(); }
  double time(size_t row) const { return times_[row]; }
  ResultType resultType(size_t row) const { return types_[row]; }
  size_t columnCount() const { return columns_.size(); }
  const Column& column(size_t c) const { return columns_[c]; }
  // nullptr when the column's object does not exist in that row.
  const Value* value(size_t row, size_t column) const;
  const std::vector<ObjectInfo>& objects() const { return objects_; }

  // The _3D values of one row, with the object they belong to; and Main's _3DView (or null).
  struct SceneItem {
    size_t object;  // index into objects()
    const Value* value;
  };
  void sceneValues(size_t row, std::vector<SceneItem>& out) const;
  const Value* view3D(size_t row) const;

  // Called after each appended row (on the simulation's thread).
  std::function<void(size_t row)> onRowAppended;

 private:
  std::vector<double> times_;
  std::vector<ResultType> types_;
  std::vector<Column> columns_;
  std::vector<ObjectInfo> objects_;
  std::vector<int> objectByStore_;           // store index -> objects_ index
  std::vector<std::vector<int>> columnsOf_;  // objects_ index -> column per row-field k
};

// One CSV cell as CsvTraceWriter writes it (RFC 4180): quoted when it holds a comma, a quote
// or a line break, with quotes doubled; --compare writes its headers with the same rule.
std::string csvQuote(const std::string& s);

// CSV: a `time` column, then one column per (object, field), vector fields of numbers split
// into one column per element (by the length of their first value), in order of first
// appearance; cells empty before an object exists and after it is gone. Rows are streamed as
// they come. When objects appear after the header was written, the file is rewritten once at
// the end (onEnd), line by line, with the final header and padded rows: memory stays bounded.
class CsvTraceWriter : public RowListener {
 public:
  explicit CsvTraceWriter(std::string path);
  ~CsvTraceWriter() override;
  bool ok() const { return ok_; }
  const std::string& errorMessage() const { return error_; }
  void onRow(const RowView& row) override;
  void onEnd() override;

 private:
  struct Col {
    std::string header;
    int element;  // -1: the whole value
  };
  std::string path_;
  std::FILE* f_ = nullptr;
  bool ok_ = true;
  bool ended_ = false;
  std::string error_;
  std::vector<Col> cols_;
  size_t headerCols_ = 0;
  bool headerWritten_ = false;
  std::vector<std::vector<int>> colsOf_;  // store index -> first column per row-field k (-1 new)
  std::vector<std::string> cells_;
  std::string line_;
  void fail(const std::string& m);
};

// JSON lines: one object per row: {"time": t, "resultType": "@Continuous", "objects": [...]}
// with objects encoded as in --final-json.
class JsonLinesTraceWriter : public RowListener {
 public:
  explicit JsonLinesTraceWriter(std::string path);
  ~JsonLinesTraceWriter() override;
  bool ok() const { return ok_; }
  const std::string& errorMessage() const { return error_; }
  void onRow(const RowView& row) override;
  void onEnd() override;

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  bool ok_ = true;
  std::string error_;
};

// The final-store JSON document of `acumen-cli run --final-json` (issue 3):
// {"time": T, "objects": [{"id": "#0.1", "class": "Ball", "fields": {...}}]}. Every field of
// every live object (the simulator with all its fields), numbers as JSON numbers (ints stay
// ints; NaN and infinities as strings), vectors as arrays, references as {"ref": "#0.2"},
// class names as {"class": "Ball"}.
// Additions to the final JSON document (DIALECT-2015 4.4): the 2015 `type` field of every
// object, the fixed-point snapshots (step, store JSON from storeJson) with the final step
// counter, and the hypothesis report (a JSON object, as text).
struct FinalJsonExtras {
  bool typeField = false;
  const std::vector<std::pair<int64_t, std::string>>* snapshots = nullptr;
  int64_t step = 0;
  std::string hypotheses;
};
std::string finalStoreJson(const CompiledModel& m, const Store& st, double time, int indent = -1,
                           const FinalJsonExtras* extras = nullptr);
// One store as {"time": T, "objects": [...]}, compact.
std::string storeJson(const CompiledModel& m, const Store& st, double time, bool typeField);
// The same encoding for one row (used by JsonLinesTraceWriter).
std::string rowJson(const RowView& row);

}  // namespace acumen::sim
