// Output rows: columnar in-memory trace, streaming CSV and JSON-lines writers, final-store JSON.
#include "core/sim/trace.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

namespace acumen::sim {

// --- RowView -------------------------------------------------------------------------------

static const ClassInfo& classOf(const CompiledModel& m, const Store& st, uint32_t o) {
  return m.classes[static_cast<size_t>(st.objects[o].cls)];
}

const std::string& RowView::className(size_t i) const {
  return classOf(m_, st_, objects_[i]).name;
}
size_t RowView::fieldCount(size_t i) const {
  return classOf(m_, st_, objects_[i]).rowFields.size();
}
const std::string& RowView::fieldName(size_t i, size_t k) const {
  return m_.nameStrings[static_cast<size_t>(classOf(m_, st_, objects_[i]).rowFields[k].name)];
}
Value RowView::fieldValue(size_t i, size_t k) const {
  const ClassInfo& c = classOf(m_, st_, objects_[i]);
  const RowField& f = c.rowFields[k];
  if (f.slot >= 0) return st_.slot(objects_[i], f.slot);
  return Value::className(c.internedName);
}
const Value* RowView::field(size_t i, const std::string& name) const {
  const ClassInfo& c = classOf(m_, st_, objects_[i]);
  for (const RowField& f : c.rowFields)
    if (f.slot >= 0 && m_.nameStrings[static_cast<size_t>(f.name)] == name)
      return &st_.slot(objects_[i], f.slot);
  return nullptr;
}

std::string columnHeader(const std::string& id, const std::string& cls, const std::string& field,
                         int element) {
  std::string h = "(" + id + " : " + cls + ")." + field;
  if (element >= 0) h += "[" + std::to_string(element) + "]";
  return h;
}

// --- Trace ---------------------------------------------------------------------------------

void Trace::clear() {
  *this = Trace{};
}

void Trace::onRow(const RowView& row) {
  size_t r = times_.size();
  times_.push_back(row.time());
  types_.push_back(row.resultType());
  for (size_t i = 0; i < row.objectCount(); ++i) {
    uint32_t si = row.objectIndex(i);
    if (objectByStore_.size() <= si) objectByStore_.resize(si + 1, -1);
    int oi = objectByStore_[si];
    if (oi < 0) {
      oi = static_cast<int>(objects_.size());
      objectByStore_[si] = oi;
      ObjectInfo info{si, row.objectId(i), row.className(i), r, r, -1, -1};
      std::vector<int> cols;
      for (size_t k = 0; k < row.fieldCount(i); ++k) {
        const std::string& f = row.fieldName(i, k);
        int c = static_cast<int>(columns_.size());
        columns_.push_back(
            {columnHeader(info.id, info.className, f), static_cast<size_t>(oi), f, r, {}});
        if (f == "_3D") info.column3D = c;
        if (f == "_3DView") info.column3DView = c;
        cols.push_back(c);
      }
      objects_.push_back(std::move(info));
      columnsOf_.push_back(std::move(cols));
    }
    ObjectInfo& info = objects_[static_cast<size_t>(oi)];
    info.endRow = r + 1;
    const std::vector<int>& cols = columnsOf_[static_cast<size_t>(oi)];
    for (size_t k = 0; k < cols.size() && k < row.fieldCount(i); ++k)
      columns_[static_cast<size_t>(cols[k])].values.push_back(row.fieldValue(i, k));
  }
  if (onRowAppended) onRowAppended(r);
}

const Value* Trace::value(size_t row, size_t column) const {
  const Column& c = columns_[column];
  if (row < c.firstRow || row - c.firstRow >= c.values.size()) return nullptr;
  return &c.values[row - c.firstRow];
}

void Trace::sceneValues(size_t row, std::vector<SceneItem>& out) const {
  out.clear();
  for (size_t o = 0; o < objects_.size(); ++o) {
    const ObjectInfo& info = objects_[o];
    if (info.column3D < 0 || row < info.firstRow || row >= info.endRow) continue;
    if (const Value* v = value(row, static_cast<size_t>(info.column3D))) out.push_back({o, v});
  }
}

const Value* Trace::view3D(size_t row) const {
  for (const ObjectInfo& info : objects_)
    if (info.column3DView >= 0 && info.className != "Simulator") {
      const Value* v = value(row, static_cast<size_t>(info.column3DView));
      if (v) return v;
    }
  return nullptr;
}

// --- value encodings -----------------------------------------------------------------------

std::string csvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

static std::string csvCell(const Value& v, const Store& st) {
  return csvQuote(v.isString() ? v.str()
                               : formatValue(v, [&](uint32_t o) { return st.idText(o); }));
}

static nlohmann::json jsonValue(const Value& v, const Store& st) {
  switch (v.kind()) {
    case ValueKind::Int:
      return v.asInt();
    case ValueKind::Double: {
      double d = v.asDouble();
      if (std::isfinite(d)) return d;
      return formatDouble(d);
    }
    case ValueKind::Bool:
      return v.asBool();
    case ValueKind::String:
      return v.str();
    case ValueKind::Vector:
    case ValueKind::List: {
      nlohmann::json a = nlohmann::json::array();
      for (const Value& e : v.elems()) a.push_back(jsonValue(e, st));
      return a;
    }
    case ValueKind::ObjRef:
      return {{"ref", st.idText(v.objectIndex())}};
    case ValueKind::None:
      return {{"ref", "#none"}};
    case ValueKind::ClassName:
      return {{"class", v.className()}};
    case ValueKind::ResultType:
      return resultTypeSpelling(v.resultType());
  }
  return nullptr;
}

// Appends KEY: VALUE to an object whose keys are known to be distinct (one object's fields).
// ordered_json's operator[] searches the keys linearly: quadratic in a class of 10^5 fields.
static void appendDistinct(nlohmann::ordered_json& object, std::string key,
                           nlohmann::ordered_json value) {
  using Object = nlohmann::ordered_json::object_t;
  object.get_ref<Object&>().Object::Container::emplace_back(std::move(key), std::move(value));
}

static nlohmann::ordered_json storeDoc(const CompiledModel& m, const Store& st, double time,
                                       bool typeField) {
  nlohmann::ordered_json doc;
  doc["time"] = time;
  nlohmann::ordered_json objs = nlohmann::ordered_json::array();
  std::vector<uint32_t> order;
  st.liveInIdOrder(order);
  for (uint32_t o : order) {
    const ClassInfo& c = m.classes[static_cast<size_t>(st.objects[o].cls)];
    nlohmann::ordered_json obj;
    obj["id"] = st.idText(o);
    obj["class"] = c.name;
    nlohmann::ordered_json fields = nlohmann::ordered_json::object();
    std::vector<size_t> idx(c.fields.size());
    for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    std::sort(idx.begin(), idx.end(),
              [&](size_t a, size_t b) { return c.fields[a] < c.fields[b]; });
    for (size_t k : idx) {
      // The simulator's `parameters` (2015 files, DIALECT-2015 2.6) is internal (4.4): it names
      // the appended Parameters model and no recorded store shows it.
      if (c.isSimulator && k == static_cast<size_t>(kSimParameters)) continue;
      appendDistinct(fields, c.fields[k].str(), jsonValue(st.slot(o, static_cast<int32_t>(k)), st));
    }
    // Reference 2015 gives every object a field `type` holding its class (DIALECT-2015 3.1).
    if (typeField && !c.isSimulator && !fields.contains("type"))
      fields["type"] = {{"class", c.name}};
    obj["fields"] = std::move(fields);
    objs.push_back(std::move(obj));
  }
  doc["objects"] = std::move(objs);
  return doc;
}

std::string storeJson(const CompiledModel& m, const Store& st, double time, bool typeField) {
  return storeDoc(m, st, time, typeField).dump();
}

std::string finalStoreJson(const CompiledModel& m, const Store& st, double time, int indent,
                           const FinalJsonExtras* extras) {
  nlohmann::ordered_json doc = storeDoc(m, st, time, extras && extras->typeField);
  if (extras && extras->snapshots) {
    doc["step"] = extras->step;
    nlohmann::ordered_json snaps = nlohmann::ordered_json::array();
    for (const auto& [step, text] : *extras->snapshots) {
      nlohmann::ordered_json one;
      one["step"] = step;
      nlohmann::ordered_json body = nlohmann::ordered_json::parse(text);
      for (auto it = body.begin(); it != body.end(); ++it) one[it.key()] = it.value();
      snaps.push_back(std::move(one));
    }
    doc["snapshots"] = std::move(snaps);
  }
  if (extras && !extras->hypotheses.empty())
    doc["hypotheses"] = nlohmann::ordered_json::parse(extras->hypotheses);
  return doc.dump(indent);
}

std::string rowJson(const RowView& row) {
  nlohmann::ordered_json doc;
  doc["time"] = row.time();
  doc["resultType"] = resultTypeSpelling(row.resultType());
  nlohmann::ordered_json objs = nlohmann::ordered_json::array();
  for (size_t i = 0; i < row.objectCount(); ++i) {
    nlohmann::ordered_json obj;
    obj["id"] = row.objectId(i);
    obj["class"] = row.className(i);
    nlohmann::ordered_json fields = nlohmann::ordered_json::object();
    for (size_t k = 0; k < row.fieldCount(i); ++k) {
      if (row.fieldName(i, k) == "className") continue;
      appendDistinct(fields, row.fieldName(i, k), jsonValue(row.fieldValue(i, k), row.store()));
    }
    obj["fields"] = std::move(fields);
    objs.push_back(std::move(obj));
  }
  doc["objects"] = std::move(objs);
  return doc.dump();
}

// --- CSV -----------------------------------------------------------------------------------

CsvTraceWriter::CsvTraceWriter(std::string path) : path_(std::move(path)) {
  f_ = std::fopen(path_.c_str(), "wb");
  if (!f_) fail("cannot write " + path_ + ": " + std::strerror(errno));
}

CsvTraceWriter::~CsvTraceWriter() {
  onEnd();
}

void CsvTraceWriter::fail(const std::string& m) {
  if (ok_) error_ = m;
  ok_ = false;
}

static bool splitVector(const std::string& field, const Value& v) {
  if (!v.isVector() || v.size() == 0 || field == "_3D" || field == "_3DView") return false;
  for (const Value& e : v.elems())
    if (!e.isNumber()) return false;
  return true;
}

void CsvTraceWriter::onRow(const RowView& row) {
  if (!f_ || !ok_) return;
  for (size_t i = 0; i < row.objectCount(); ++i) {
    uint32_t si = row.objectIndex(i);
    if (colsOf_.size() <= si) colsOf_.resize(si + 1);
    if (!colsOf_[si].empty() || row.fieldCount(i) == 0) continue;
    for (size_t k = 0; k < row.fieldCount(i); ++k) {
      const std::string& f = row.fieldName(i, k);
      Value v = row.fieldValue(i, k);
      colsOf_[si].push_back(static_cast<int>(cols_.size()));
      if (splitVector(f, v)) {
        for (size_t e = 0; e < v.size(); ++e)
          cols_.push_back({columnHeader(row.objectId(i), row.className(i), f, static_cast<int>(e)),
                           static_cast<int>(e)});
      } else {
        cols_.push_back({columnHeader(row.objectId(i), row.className(i), f), -1});
      }
    }
    colsOf_[si].push_back(static_cast<int>(cols_.size()));  // end marker
  }
  auto writeLine = [&](const std::string& s) {
    if (ok_ && std::fwrite(s.data(), 1, s.size(), f_) != s.size())
      fail("cannot write " + path_ + ": " + std::strerror(errno));
  };
  if (!headerWritten_) {
    line_ = "time";
    for (const Col& c : cols_) line_ += "," + csvCell(Value::string(c.header), row.store());
    line_ += "\n";
    writeLine(line_);
    headerCols_ = cols_.size();
    headerWritten_ = true;
  }
  cells_.assign(cols_.size(), std::string());
  for (size_t i = 0; i < row.objectCount(); ++i) {
    const std::vector<int>& cs = colsOf_[row.objectIndex(i)];
    for (size_t k = 0; k + 1 < cs.size() && k < row.fieldCount(i); ++k) {
      Value v = row.fieldValue(i, k);
      int first = cs[k], last = cs[k + 1];
      if (cols_[static_cast<size_t>(first)].element < 0) {
        cells_[static_cast<size_t>(first)] = csvCell(v, row.store());
        continue;
      }
      for (int c = first; c < last; ++c) {
        size_t e = static_cast<size_t>(cols_[static_cast<size_t>(c)].element);
        if (v.isVector() && e < v.size())
          cells_[static_cast<size_t>(c)] = csvCell(v.elems()[e], row.store());
      }
    }
  }
  line_ = formatDouble(row.time());
  for (const std::string& c : cells_) {
    line_ += ',';
    line_ += c;
  }
  line_ += '\n';
  writeLine(line_);
}

void CsvTraceWriter::onEnd() {
  if (ended_ || !f_) return;
  ended_ = true;
  if (std::fclose(f_) != 0) fail("cannot write " + path_ + ": " + std::strerror(errno));
  f_ = nullptr;
  if (!ok_ || cols_.size() <= headerCols_) return;
  // Objects appeared after the header: rewrite once with the full header, padding every row.
  std::string tmp = path_ + ".tmp";
  std::ifstream in(path_, std::ios::binary);
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  if (!in || !out) {
    if (out) std::fclose(out);
    fail("cannot rewrite " + path_);
    return;
  }
  std::string line = "time";
  for (const Col& c : cols_) line += "," + csvCell(Value::string(c.header), Store{});
  line += "\n";
  std::fwrite(line.data(), 1, line.size(), out);
  std::string l;
  std::getline(in, l);  // old header
  while (std::getline(in, l)) {
    size_t commas = static_cast<size_t>(std::count(l.begin(), l.end(), ','));
    // Quoted cells may hold commas; count only unquoted ones.
    bool q = false;
    commas = 0;
    for (char c : l) {
      if (c == '"')
        q = !q;
      else if (c == ',' && !q)
        ++commas;
    }
    if (commas < cols_.size()) l.append(cols_.size() - commas, ',');
    l += '\n';
    std::fwrite(l.data(), 1, l.size(), out);
  }
  in.close();
  if (std::fclose(out) != 0 || std::rename(tmp.c_str(), path_.c_str()) != 0)
    fail("cannot rewrite " + path_);
}

// --- JSON lines ----------------------------------------------------------------------------

JsonLinesTraceWriter::JsonLinesTraceWriter(std::string path) : path_(std::move(path)) {
  f_ = std::fopen(path_.c_str(), "wb");
  if (!f_) {
    ok_ = false;
    error_ = "cannot write " + path_ + ": " + std::strerror(errno);
  }
}

JsonLinesTraceWriter::~JsonLinesTraceWriter() {
  onEnd();
}

void JsonLinesTraceWriter::onRow(const RowView& row) {
  if (!f_) return;
  std::string s = rowJson(row);
  s += '\n';
  if (ok_ && std::fwrite(s.data(), 1, s.size(), f_) != s.size()) {
    ok_ = false;
    error_ = "cannot write " + path_ + ": " + std::strerror(errno);
  }
}

void JsonLinesTraceWriter::onEnd() {
  // fclose flushes the buffer: a full disk (or /dev/full) shows here for short traces.
  if (f_ && std::fclose(f_) != 0 && ok_) {
    ok_ = false;
    error_ = "cannot write " + path_ + ": " + std::strerror(errno);
  }
  f_ = nullptr;
}

}  // namespace acumen::sim
