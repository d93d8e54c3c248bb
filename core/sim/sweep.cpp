// Parameter sweeps: parameters, plans, measures, parallel runs, rows (sweep.h).
#include "core/sim/sweep.h"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/eval/builtins.h"
#include "core/lang/parser.h"

namespace acumen::sim {

namespace {

// --- expressions over the store -------------------------------------------------------------

// A name a measure reads that the model does not have (an error before any run).
struct NameError : EvalError {
  using EvalError::EvalError;
};

// Evaluates a parsed expression with the engine's own operator and function tables
// (builtins.h) over a store: names are Main's fields, `Main`, then the constants of 6.8;
// `a.b` reads field b of the object a holds; `v(i)` indexes. Aggregate calls take the values
// the run gave them. With no store only constants evaluate (--set values).
class ExprEval {
 public:
  ExprEval(const CompiledModel* m, const Store* st, const Measure* measure,
           const std::vector<Value>* aggregates)
      : m_(m), st_(st), measure_(measure), aggs_(aggregates) {}

  Value eval(const Expr& e) {
    switch (e.kind) {
      case ExprKind::IntLit:
        return Value::integer(e.ival);
      case ExprKind::FloatLit:
        return Value::real(e.dval);
      case ExprKind::StringLit:
        return Value::string(e.text);
      case ExprKind::BoolLit:
        return Value::boolean(e.bval);
      case ExprKind::Var:
        return var(e);
      case ExprKind::Field:
        return field(e);
      case ExprKind::Call:
        return call(e);
      case ExprKind::Vector: {
        ValueVec v;
        v.reserve(e.args.size());
        for (const ExprPtr& a : e.args) v.push_back(eval(*a));
        return Value::vector(std::move(v));
      }
      case ExprKind::Neg:
        return negate(eval(*e.args[0]));
      case ExprKind::Binary:
        return binary(e);
      case ExprKind::Range: {
        Value a = eval(*e.args[0]), b = eval(*e.args[1]);
        if (e.args.size() == 3) {
          Value c = eval(*e.args[2]);
          return rangeValue(a, &b, c);
        }
        return rangeValue(a, nullptr, b);
      }
      default:
        throw EvalError("this kind of expression cannot be used here");
    }
  }

 private:
  const CompiledModel* m_;
  const Store* st_;
  const Measure* measure_;
  const std::vector<Value>* aggs_;

  int32_t nameId(const Expr& e) const {
    if (measure_)
      for (const auto& [node, id] : measure_->nameIds)
        if (node == &e) return id;
    return m_ ? m_->nameId(e.name) : -1;
  }

  std::string fieldList(int32_t cls) const {
    std::string s;
    for (const Name& n : m_->classes[static_cast<size_t>(cls)].fields) {
      s += s.empty() ? "" : ", ";
      s += n.str();
    }
    return s;
  }

  // Field `name` of store object `obj`.
  Value read(uint32_t obj, const Expr& e) {
    const ObjectRec& o = st_->objects[obj];
    if (!o.alive) throw EvalError("object " + st_->idText(obj) + " was terminated");
    const ClassInfo& ci = m_->classes[static_cast<size_t>(o.cls)];
    int32_t id = nameId(e);
    int32_t slot = id >= 0 ? ci.slotByName[static_cast<size_t>(id)] : kNoSlot;
    switch (slot) {
      case kNoSlot:
        throw NameError(st_->idText(obj) + " : " + ci.name + " has no field " + e.name.str() +
                        " (its fields: " + fieldList(o.cls) + ")");
      case kSlotClassName:
        return Value::className(ci.internedName);
      case kSlotParent:
        return o.parent == kNoObject ? Value::none() : Value::object(o.parent);
      case kSlotChildren: {
        ValueVec kids;
        for (uint32_t c : st_->children(obj)) kids.push_back(Value::object(c));
        return Value::list(std::move(kids));
      }
      default:
        return st_->slot(obj, slot);
    }
  }

  Value var(const Expr& e) {
    if (st_ && e.name.primes == 0 && e.name.id == "Main") return Value::object(Store::kMain);
    if (st_) {
      const ClassInfo& main = m_->classes[static_cast<size_t>(m_->mainClass)];
      int32_t id = nameId(e);
      if (id >= 0 && main.slotByName[static_cast<size_t>(id)] != kNoSlot)
        return read(Store::kMain, e);
    }
    if (e.name.primes == 0)
      if (std::optional<Value> c = builtinConstant(e.name.id)) return *c;
    if (!st_) throw NameError(e.name.str() + " is not a constant");
    throw NameError("Main has no field " + e.name.str() +
                    " (its fields: " + fieldList(m_->mainClass) + ")");
  }

  Value field(const Expr& e) {
    Value o = eval(*e.args[0]);
    if (!o.isObject())
      throw EvalError("cannot read ." + e.name.str() + " of " + formatValue(o) +
                      ", which is not an object");
    Value v = read(o.objectIndex(), e);
    for (size_t i = 1; i < e.args.size(); ++i) v = indexValue(v, eval(*e.args[i]));
    return v;
  }

  Value call(const Expr& e) {
    if (measure_)
      for (size_t i = 0; i < measure_->aggregates.size(); ++i)
        if (measure_->aggregates[i].call == &e) return (*aggs_)[i];
    if (st_) {  // indexing a field of Main (4.2)
      const ClassInfo& main = m_->classes[static_cast<size_t>(m_->mainClass)];
      int32_t id = nameId(e);
      if (id >= 0 && main.slotByName[static_cast<size_t>(id)] >= 0) {
        Value v = read(Store::kMain, e);
        for (const ExprPtr& a : e.args) v = indexValue(v, eval(*a));
        return v;
      }
    }
    std::optional<Builtin> f = e.name.primes == 0 ? findBuiltin(e.name.id) : std::nullopt;
    if (!f) throw NameError("unknown function " + e.name.str());
    std::vector<Value> args;
    for (const ExprPtr& a : e.args) args.push_back(eval(*a));
    return callBuiltin(*f, args.data(), args.size());
  }

  Value binary(const Expr& e) {
    if (e.op == BinOp::And || e.op == BinOp::Or) {
      Value a = eval(*e.args[0]);
      if (!a.isBool())
        throw EvalError("operand of " + std::string(binOpSpelling(e.op)) +
                        " must be a boolean, not " + formatValue(a));
      if (e.op == BinOp::And ? !a.asBool() : a.asBool()) return a;
      Value b = eval(*e.args[1]);
      if (!b.isBool())
        throw EvalError("operand of " + std::string(binOpSpelling(e.op)) +
                        " must be a boolean, not " + formatValue(b));
      return b;
    }
    Value a = eval(*e.args[0]);
    Value b = eval(*e.args[1]);
    return binaryOp(e.op, a, b);
  }
};

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Splits at `sep` outside brackets, parentheses and strings.
std::vector<std::string> splitTop(const std::string& s, char sep) {
  std::vector<std::string> out;
  int depth = 0;
  bool str = false;
  std::string cur;
  for (size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (str) {
      if (c == '\\' && i + 1 < s.size())
        cur += s[i++];
      else if (c == '"')
        str = false;
    } else if (c == '"') {
      str = true;
    } else if (c == '[' || c == '(') {
      ++depth;
    } else if (c == ']' || c == ')') {
      --depth;
    } else if (c == sep && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  return out;
}

// Parses `text` as one expression (ParseOptions::pathAccess); nullptr with the parser's
// message in `error`.
ExprPtr parseText(const std::string& what, const std::string& text, SourceFile& file,
                  std::string& error) {
  file = SourceFile(what, text);
  Diagnostics diags;
  ParseOptions po;
  po.pathAccess = true;
  ExprPtr e = parseExpression(file, diags, po);
  if (!e || diags.hasErrors()) {
    for (const Diagnostic& d : diags.all())
      if (d.severity == Severity::Error) {
        error = d.message;
        break;
      }
    if (error.empty()) error = "not an expression";
    if (text.find('[') != std::string::npos && text.find(']') != std::string::npos &&
        text.find('.') != std::string::npos)
      error += " (index a vector with parentheses: q.quad.P(2))";
    return nullptr;
  }
  return e;
}

bool constantValue(const std::string& what, const std::string& text, Value& out,
                   std::string& error) {
  SourceFile f;
  std::string perr;
  ExprPtr e = parseText(what, text, f, perr);
  if (!e) {
    error = "'" + text + "' is not a value: " + perr;
    return false;
  }
  try {
    out = ExprEval(nullptr, nullptr, nullptr, nullptr).eval(*e);
  } catch (EvalError& x) {
    error = "'" + text + "' is not a value: " + x.what();
    return false;
  }
  return true;
}

bool numberValue(const std::string& what, const std::string& text, Value& out, double& d,
                 std::string& error) {
  if (!constantValue(what, text, out, error)) return false;
  if (!out.isNumber() || !std::isfinite(out.asDouble())) {
    error = "'" + text + "' is not a finite number";
    return false;
  }
  d = out.asDouble();
  return true;
}

// --- deterministic random draws -------------------------------------------------------------

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

// Uniform in [0, 1): draw k of stream (seed, name).
double unit(uint64_t seed, const std::string& name, uint64_t k) {
  uint64_t x = splitmix64(splitmix64(seed ^ fnv1a(name)) + k);
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

Value draw(const ParamSpec& p, uint64_t seed, uint64_t j) {
  if (p.kind == ParamSpec::Kind::Uniform)
    return Value::real(p.a + (p.b - p.a) * unit(seed, p.name, j));
  double u1 = 1.0 - unit(seed, p.name, 2 * j), u2 = unit(seed, p.name, 2 * j + 1);
  return Value::real(p.a + p.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2));
}

// --- types --------------------------------------------------------------------------------

std::string describeKind(const Value& v) {
  if (v.isNumber()) return "a number";
  if (v.isBool()) return "a boolean";
  if (v.isString()) return "a string";
  if (v.isVector()) return "a vector of " + std::to_string(v.size());
  return std::string("a ") + valueKindName(v.kind());
}

bool sameType(const Value& a, const Value& b) {
  if (a.isNumber()) return b.isNumber();
  if (a.isVector()) {
    if (!b.isVector() || a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!sameType(a.elems()[i], b.elems()[i])) return false;
    return true;
  }
  return a.kind() == b.kind();
}

bool settable(const Value& v) {
  if (v.isNumber() || v.isBool() || v.isString()) return true;
  if (!v.isVector()) return false;
  for (const Value& e : v.elems())
    if (!settable(e)) return false;
  return true;
}

}  // namespace

// --- parameters ----------------------------------------------------------------------------

bool sweepParameters(const CompiledModel& model, std::vector<SweepParam>& out, std::string& error) {
  out.clear();
  std::vector<InitRecord> records;
  Machine m(model);
  m.initRecords = &records;
  m.useKernels = false;
  try {
    m.initialStore();
  } catch (RuntimeError& e) {
    error = "the initial store cannot be built: " + e.message;
    return false;
  } catch (Cancelled&) {
    error = "cancelled";
    return false;
  }
  // The class of the object at each path (Main at the empty one), for the names.
  std::map<std::vector<int32_t>, int32_t> classAt;
  for (const InitRecord& r : records) classAt.emplace(r.path, r.cls);
  auto fieldName = [&](int32_t cls, int32_t slot) {
    return model.classes[static_cast<size_t>(cls)].fields[static_cast<size_t>(slot)].str();
  };
  for (const InitRecord& r : records) {
    if (!settable(r.value)) continue;
    std::string name;
    if (r.path.empty()) name = "Main";
    std::vector<int32_t> prefix;
    for (int32_t s : r.path) {
      auto it = classAt.find(prefix);
      int32_t cls = it == classAt.end() ? model.mainClass : it->second;
      name += (name.empty() ? "" : ".") + fieldName(cls, s);
      prefix.push_back(s);
    }
    name += "." + fieldName(r.cls, r.slot);
    SweepParam p;
    p.name = std::move(name);
    p.path = r.path;
    p.slot = r.slot;
    p.isParameter =
        static_cast<size_t>(r.slot) < model.classes[static_cast<size_t>(r.cls)].paramCount;
    p.defaultValue = r.value;
    p.range = r.range;
    out.push_back(std::move(p));
  }
  return true;
}

bool parseParamSpec(const std::string& text, ParamSpec& out, std::string& error) {
  size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    error = "--set needs NAME=SPEC, not '" + text + "'";
    return false;
  }
  out = ParamSpec{};
  out.name = trim(text.substr(0, eq));
  out.text = trim(text.substr(eq + 1));
  const std::string& spec = out.text;
  const std::string what = "--set " + out.name;
  auto fail = [&](const std::string& m) {
    error = what + ": " + m;
    return false;
  };
  if (spec.empty()) return fail("no value after '='");
  for (const char* fn : {"uniform", "normal"}) {
    std::string f = fn;
    if (spec.compare(0, f.size() + 1, f + "(") == 0 && spec.back() == ')') {
      std::vector<std::string> args =
          splitTop(spec.substr(f.size() + 1, spec.size() - f.size() - 2), ',');
      if (args.size() != 2)
        return fail(f + " takes two numbers: " + f + (f == "uniform" ? "(a,b)" : "(mu,sigma)"));
      Value va, vb;
      if (!numberValue(what, trim(args[0]), va, out.a, error) ||
          !numberValue(what, trim(args[1]), vb, out.b, error))
        return fail(error);
      out.kind = f == "uniform" ? ParamSpec::Kind::Uniform : ParamSpec::Kind::Normal;
      if (out.kind == ParamSpec::Kind::Uniform && !(out.a <= out.b))
        return fail("uniform(a,b) needs a <= b");
      if (out.kind == ParamSpec::Kind::Normal && !(out.b >= 0))
        return fail("normal(mu,sigma) needs sigma >= 0");
      return true;
    }
  }
  std::vector<std::string> ranges = splitTop(spec, ':');
  if (ranges.size() == 3) {
    Value a, s, b;
    double da, ds, db;
    if (!numberValue(what, trim(ranges[0]), a, da, error) ||
        !numberValue(what, trim(ranges[1]), s, ds, error) ||
        !numberValue(what, trim(ranges[2]), b, db, error))
      return fail(error);
    if (ds == 0) return fail("the step of '" + spec + "' is zero");
    double span = (db - da) / ds;
    if (span < 0)
      return fail("the range '" + spec + "' is empty (the step goes away from the end)");
    if (span > 1e7) return fail("the range '" + spec + "' has more than 10^7 values");
    auto n = static_cast<size_t>(std::floor(span + 1e-9)) + 1;
    bool ints = a.isInt() && s.isInt() && b.isInt();
    for (size_t i = 0; i < n; ++i) {
      if (ints)
        out.values.push_back(
            Value::integer(static_cast<int32_t>(a.asInt() + static_cast<int64_t>(i) * s.asInt())));
      else
        out.values.push_back(Value::real(da + static_cast<double>(i) * ds));
    }
    return true;
  }
  if (ranges.size() == 2 || ranges.size() > 3)
    return fail("a range is a:step:b, not '" + spec + "'");
  for (const std::string& item : splitTop(spec, ',')) {
    Value v;
    if (trim(item).empty()) return fail("an empty entry in the list '" + spec + "'");
    if (!constantValue(what, trim(item), v, error)) return fail(error);
    out.values.push_back(std::move(v));
  }
  return true;
}

bool makePlan(const std::vector<SweepParam>& known, const std::vector<ParamSpec>& sets,
              const PlanOptions& options, SweepPlan& out, std::string& error) {
  out = SweepPlan{};
  out.seed = options.seed;
  out.samples = options.samples;
  out.zip = options.zip;
  bool random = false;
  for (const ParamSpec& p : sets) {
    const SweepParam* found = nullptr;
    for (const std::string& n :
         {p.name, "Main." + p.name, p.name.rfind("Main.", 0) == 0 ? p.name.substr(5) : p.name})
      for (const SweepParam& k : known)
        if (!found && k.name == n) found = &k;
    if (!found) {
      error = "--set " + p.name + ": the model sets no such value at creation; it can set:";
      for (const SweepParam& k : known)
        error += "\n  " + k.name + " = " + formatValue(k.defaultValue);
      return false;
    }
    for (const SweepParam& q : out.params)
      if (q.name == found->name) {
        error = "--set " + p.name + " is given twice";
        return false;
      }
    for (const Value& v : p.values)
      if (!sameType(found->defaultValue, v)) {
        error = "--set " + p.name + ": the model gives it " + describeKind(found->defaultValue) +
                " (" + formatValue(found->defaultValue) + "), not " + describeKind(v) + " (" +
                formatValue(v) + ")";
        return false;
      }
    if (p.kind != ParamSpec::Kind::Values && !found->defaultValue.isNumber()) {
      error = "--set " + p.name + ": a distribution draws numbers, but the model gives it " +
              describeKind(found->defaultValue);
      return false;
    }
    random = random || p.kind != ParamSpec::Kind::Values;
    out.params.push_back(*found);
    out.specs.push_back(p.text);
  }
  if (sets.empty()) {
    out.runs.emplace_back();
    return true;
  }
  if (random && options.samples == 0) {
    error = "a distribution needs --samples N";
    return false;
  }
  // Per spec its column of values (the distributions: nullopt until drawn).
  size_t n = 1;
  const double limit = options.allowLarge ? 1e12 : static_cast<double>(options.maxRuns);
  if (options.zip) {
    size_t len = 0;
    for (const ParamSpec& p : sets)
      if (p.kind == ParamSpec::Kind::Values && p.values.size() > 1) {
        if (len && p.values.size() != len) {
          error = "--zip needs lists of one length: --set " + p.name + " has " +
                  std::to_string(p.values.size()) + " values, another " + std::to_string(len);
          return false;
        }
        len = p.values.size();
      }
    if (random) {
      if (len && options.samples != len) {
        error = "--zip: --samples " + std::to_string(options.samples) +
                " differs from the lists' length " + std::to_string(len);
        return false;
      }
      len = options.samples;
    }
    n = std::max<size_t>(len, 1);
  } else {
    double total = 1;
    for (const ParamSpec& p : sets)
      if (p.kind == ParamSpec::Kind::Values) total *= static_cast<double>(p.values.size());
    if (random) total *= static_cast<double>(options.samples);
    if (total > limit) {
      std::ostringstream o;
      o << "the sweep has " << total << " runs";
      error = o.str() +
              (options.allowLarge ? " (too many)" : ", more than 10^6; add --yes to run it anyway");
      return false;
    }
    n = static_cast<size_t>(total);
  }
  if (static_cast<double>(n) > limit) {
    error =
        "the sweep has " + std::to_string(n) + " runs, more than 10^6; add --yes to run it anyway";
    return false;
  }
  // Factor sizes in --set order; the distributions share one factor (at the first of them).
  std::vector<size_t> factor(sets.size(), 1);
  int firstRandom = -1;
  for (size_t k = 0; k < sets.size(); ++k) {
    if (sets[k].kind == ParamSpec::Kind::Values)
      factor[k] = sets[k].values.size();
    else if (firstRandom < 0)
      firstRandom = static_cast<int>(k), factor[k] = options.samples;
  }
  out.runs.assign(n, std::vector<Value>(sets.size()));
  for (size_t i = 0; i < n; ++i) {
    size_t rest = i, sample = i;
    if (!options.zip) {  // mixed radix, the last factor fastest
      std::vector<size_t> digit(sets.size(), 0);
      for (size_t k = sets.size(); k-- > 0;) {
        digit[k] = rest % factor[k];
        rest /= factor[k];
      }
      sample = firstRandom >= 0 ? digit[static_cast<size_t>(firstRandom)] : 0;
      for (size_t k = 0; k < sets.size(); ++k)
        if (sets[k].kind == ParamSpec::Kind::Values) out.runs[i][k] = sets[k].values[digit[k]];
    } else {
      for (size_t k = 0; k < sets.size(); ++k)
        if (sets[k].kind == ParamSpec::Kind::Values)
          out.runs[i][k] = sets[k].values[sets[k].values.size() == 1 ? 0 : i];
    }
    for (size_t k = 0; k < sets.size(); ++k)
      if (sets[k].kind != ParamSpec::Kind::Values)
        out.runs[i][k] = draw(sets[k], options.seed, sample);
  }
  return true;
}

bool overridesFor(const CompiledModel& model, const std::vector<std::string>& sets,
                  std::vector<InitOverride>& out, std::string& error) {
  out.clear();
  if (sets.empty()) return true;
  std::vector<SweepParam> known;
  if (!sweepParameters(model, known, error)) return false;
  std::vector<ParamSpec> specs(sets.size());
  for (size_t i = 0; i < sets.size(); ++i) {
    if (!parseParamSpec(sets[i], specs[i], error)) return false;
    if (specs[i].kind != ParamSpec::Kind::Values || specs[i].values.size() != 1) {
      error = specs[i].name + ": one run takes one value, not '" + specs[i].text + "'";
      return false;
    }
  }
  SweepPlan plan;
  if (!makePlan(known, specs, PlanOptions{}, plan, error)) return false;
  out = planOverrides(plan, 0);
  return true;
}

std::vector<InitOverride> planOverrides(const SweepPlan& plan, size_t i) {
  std::vector<InitOverride> ov;
  for (size_t k = 0; k < plan.params.size(); ++k)
    ov.push_back({plan.params[k].path, plan.params[k].slot, plan.runs[i][k]});
  return ov;
}

// --- measures ------------------------------------------------------------------------------

namespace {

bool collectMeasure(const Expr& e, bool inAggregate, Measure& m, std::string& error) {
  switch (e.kind) {
    case ExprKind::Sum:
    case ExprKind::Let:
    case ExprKind::Create:
    case ExprKind::TypeOf:
    case ExprKind::Interval:
      error = "this kind of expression (sum, let, create, type, interval) is not supported here";
      return false;
    case ExprKind::Binary:
      if (e.op == BinOp::PlusMinus) {
        error = "+/- is not supported here";
        return false;
      }
      break;
    case ExprKind::Var:
    case ExprKind::Field:
      m.nameIds.emplace_back(&e, -1);
      break;
    case ExprKind::Call: {
      m.nameIds.emplace_back(&e, -1);
      const std::string& f = e.name.id;
      if (e.name.primes == 0 && (f == "max" || f == "min" || f == "final" || f == "at" ||
                                 f == "count" || f == "first" || f == "last")) {
        if (inAggregate) {
          error = f + "(...) inside another aggregate (max, min, final, at, count, first, last)";
          return false;
        }
        size_t want = f == "at" ? 2 : 1;
        if (e.args.size() != want) {
          error = f + (f == "at" ? " takes a time and an expression: at(t, E)"
                                 : " takes one expression: " + f + "(E), over the run");
          return false;
        }
        using K = Measure::Aggregate::Kind;
        Measure::Aggregate a{f == "max"     ? K::Max
                             : f == "min"   ? K::Min
                             : f == "final" ? K::Final
                             : f == "count" ? K::Count
                             : f == "first" ? K::First
                             : f == "last"  ? K::Last
                                            : K::At,
                             &e, e.args.back().get()};
        if (f == "at") {
          try {
            Value t = ExprEval(nullptr, nullptr, nullptr, nullptr).eval(*e.args[0]);
            if (!t.isNumber()) throw EvalError("not a number");
            a.atTime = t.asDouble();
          } catch (EvalError& x) {
            error =
                "the time of at(t, E) must be a constant number (" + std::string(x.what()) + ")";
            return false;
          }
        }
        m.aggregates.push_back(a);
        return collectMeasure(*e.args.back(), true, m, error);
      }
      break;
    }
    default:
      break;
  }
  for (const ExprPtr& a : e.args)
    if (!collectMeasure(*a, inAggregate, m, error)) return false;
  return true;
}

// Values of the aggregates of several measures over the rows of one run.
// Records SweepRunOptions::series at each row; stops at the first row where it is not a number.
class SeriesListener : public RowListener {
 public:
  SeriesListener(const CompiledModel& m, const Measure& ms, RunResult& r) : m_(m), ms_(ms), r_(r) {}
  void onRow(const RowView& row) override {
    if (!r_.seriesError.empty()) return;
    try {
      Value v = ExprEval(&m_, &row.store(), &ms_, nullptr).eval(*ms_.expr);
      if (!v.isNumber()) {
        r_.seriesError = "'" + ms_.text + "' is " + formatValue(v) + ", not a number, at time " +
                         formatDouble(row.time());
        return;
      }
      r_.series.emplace_back(row.time(), v.asDouble());
    } catch (EvalError& x) {
      r_.seriesError = x.what() + std::string(" (at time ") + formatDouble(row.time()) + ")";
    }
  }

 private:
  const CompiledModel& m_;
  const Measure& ms_;
  RunResult& r_;
};

class AggregateListener : public RowListener {
 public:
  AggregateListener(const CompiledModel& m, const std::vector<const Measure*>& ms)
      : m_(m), ms_(ms), values_(ms.size()), errors_(ms.size()), seen_(ms.size()), prev_(ms.size()) {
    for (size_t i = 0; i < ms.size(); ++i) {
      values_[i].resize(ms[i]->aggregates.size());
      seen_[i].assign(ms[i]->aggregates.size(), false);
      prev_[i].assign(ms[i]->aggregates.size(), false);
    }
  }
  void onRow(const RowView& row) override {
    lastTime_ = row.time();
    for (size_t i = 0; i < ms_.size(); ++i) {
      if (!errors_[i].empty()) continue;
      const Measure& ms = *ms_[i];
      for (size_t k = 0; k < ms.aggregates.size(); ++k) {
        const Measure::Aggregate& a = ms.aggregates[k];
        using K = Measure::Aggregate::Kind;
        if (a.kind == K::At && row.time() > a.atTime + 1e-9 * std::max(1.0, std::fabs(a.atTime)))
          continue;
        Value v;
        try {
          v = ExprEval(&m_, &row.store(), &ms, nullptr).eval(*a.arg);
        } catch (EvalError& x) {
          errors_[i] = x.what() + std::string(" (at time ") + formatDouble(row.time()) + ")";
          break;
        }
        if ((a.kind == K::Max || a.kind == K::Min) && !v.isNumber()) {
          errors_[i] = std::string(a.kind == K::Max ? "max" : "min") + " needs a number, got " +
                       formatValue(v) + " at time " + formatDouble(row.time());
          break;
        }
        Value& cur = values_[i][k];
        if (a.kind == K::Count || a.kind == K::First || a.kind == K::Last) {
          if (!v.isBool()) {
            errors_[i] = std::string(a.kind == K::Count   ? "count"
                                     : a.kind == K::First ? "first"
                                                          : "last") +
                         " needs a condition, got " + formatValue(v) + " at time " +
                         formatDouble(row.time());
            break;
          }
          bool now = v.asBool();
          if (a.kind == K::Count) {
            if (!seen_[i][k]) cur = Value::integer(0);
            if (now && !prev_[i][k]) cur = Value::integer(cur.asInt() + 1);
            seen_[i][k] = true;
          } else if (now && (a.kind == K::Last || !seen_[i][k])) {
            cur = Value::real(row.time());
            seen_[i][k] = true;
          }
          prev_[i][k] = now;
          continue;
        }
        if (!seen_[i][k] || a.kind == K::Final || a.kind == K::At) {
          cur = v;
        } else {
          double x = v.asDouble(), c = cur.asDouble();
          if (std::isnan(x) || (!std::isnan(c) && (a.kind == K::Max ? x > c : x < c))) cur = v;
        }
        seen_[i][k] = true;
      }
    }
  }
  double lastTime() const { return lastTime_; }
  // The aggregates' values of measure i, or an error message.
  bool values(size_t i, std::vector<Value>& out, std::string& error) const {
    if (!errors_[i].empty()) {
      error = errors_[i];
      return false;
    }
    const Measure& ms = *ms_[i];
    for (size_t k = 0; k < ms.aggregates.size(); ++k) {
      const Measure::Aggregate& a = ms.aggregates[k];
      if (a.kind == Measure::Aggregate::Kind::At &&
          lastTime_ < a.atTime - 1e-9 * std::max(1.0, std::fabs(a.atTime))) {
        error = "at(" + formatDouble(a.atTime) + ", ...): the run ended at time " +
                formatDouble(lastTime_);
        return false;
      }
      if (!seen_[i][k]) {
        error =
            a.kind == Measure::Aggregate::Kind::First || a.kind == Measure::Aggregate::Kind::Last
                ? "the condition of " +
                      std::string(a.kind == Measure::Aggregate::Kind::First ? "first" : "last") +
                      "(...) never held"
            : ms.aggregates[k].kind == Measure::Aggregate::Kind::At
                ? "at(" + formatDouble(ms.aggregates[k].atTime) +
                      ", ...): no output row at or before that time"
                : "no output row";
        return false;
      }
    }
    out = values_[i];
    return true;
  }

 private:
  const CompiledModel& m_;
  std::vector<const Measure*> ms_;
  std::vector<std::vector<Value>> values_;
  std::vector<std::string> errors_;
  std::vector<std::vector<bool>> seen_, prev_;
  double lastTime_ = 0;
};

}  // namespace

bool parseMeasure(const std::string& text, bool nameOptional, const CompiledModel& model,
                  Measure& out, std::string& error) {
  out = Measure{};
  size_t n = 0;
  while (n < text.size() && (std::isalnum(static_cast<unsigned char>(text[n])) || text[n] == '_'))
    ++n;
  bool named = n > 0 && !std::isdigit(static_cast<unsigned char>(text[0])) && n < text.size() &&
               text[n] == '=' && (n + 1 >= text.size() || text[n + 1] != '=');
  if (named) {
    out.name = text.substr(0, n);
    out.text = trim(text.substr(n + 1));
  } else if (nameOptional) {
    out.name = trim(text);
    out.text = trim(text);
  } else {
    error = "--measure needs NAME=EXPR, not '" + text + "'";
    return false;
  }
  const std::string label = (nameOptional ? "--require " : "measure ") + out.name +
                            (out.name == out.text ? "" : " ('" + out.text + "')");
  auto file = std::make_shared<SourceFile>();
  std::string perr;
  ExprPtr e = parseText(label, out.text, *file, perr);
  if (!e) {
    error = label + ": " + perr;
    return false;
  }
  out.source = file;
  out.expr = std::shared_ptr<const Expr>(std::move(e));
  if (!collectMeasure(*out.expr, false, out, perr)) {
    error = label + ": " + perr;
    return false;
  }
  for (auto& [node, id] : out.nameIds) id = model.nameId(node->name);
  // The names it reads, checked on the initial store: an unknown one is a typo.
  Machine probe(model);
  probe.useKernels = false;
  try {
    probe.initialStore();
  } catch (...) {
    return true;  // the runs will say why
  }
  std::vector<Value> aggs(out.aggregates.size());
  try {
    for (size_t k = 0; k < out.aggregates.size(); ++k)
      aggs[k] = ExprEval(&model, &probe.store, &out, nullptr).eval(*out.aggregates[k].arg);
    ExprEval(&model, &probe.store, &out, &aggs).eval(*out.expr);
  } catch (NameError& x) {
    error = label + ": " + x.what();
    return false;
  } catch (EvalError&) {
    // other errors depend on the run (a value that changes); each run reports its own
  }
  return true;
}

const char* statusName(RunResult::Status s) {
  switch (s) {
    case RunResult::Status::Pass:
      return "pass";
    case RunResult::Status::Fail:
      return "fail";
    case RunResult::Status::Error:
      return "error";
    default:
      return "cancelled";
  }
}

// --- runs ----------------------------------------------------------------------------------

Sweep::Sweep(const CompiledModel& model, SweepPlan plan, std::vector<Measure> measures,
             std::vector<Measure> requirements)
    : model_(model),
      plan_(std::move(plan)),
      measures_(std::move(measures)),
      requirements_(std::move(requirements)) {}

RunResult Sweep::runOne(size_t index, const SweepRunOptions& options) const {
  auto t0 = std::chrono::steady_clock::now();
  RunResult r;
  r.index = index;
  r.measures.resize(measures_.size());
  const Semantics& sem = options.semantics ? *options.semantics : registry().defaultSemantics();
  SimulationOptions simOptions = options.simulation;
  simOptions.initOverrides = planOverrides(plan_, index);
  std::vector<const Measure*> all;
  for (const Measure& m : measures_) all.push_back(&m);
  for (const Measure& m : requirements_) all.push_back(&m);
  AggregateListener aggs(model_, all);
  RunStatus st;
  {
    Simulation sim(model_, sem, std::move(simOptions));
    sim.addListener(&aggs);
    std::optional<SeriesListener> series;
    if (options.series) sim.addListener(&series.emplace(model_, *options.series, r));
    if (options.cancel) sim.setCancelFlag(options.cancel);
    st = sim.run();
    r.endTime = sim.time();
    r.rows = sim.rowCount();
    if (st == RunStatus::Cancelled) {
      r.status = RunResult::Status::Cancelled;
      r.message = "cancelled";
    } else if (st == RunStatus::Error) {
      const Diagnostic& d = *sim.error();
      LineCol lc = model_.source->lineCol(d.range.begin);
      r.message = model_.source->name() + ":" + std::to_string(lc.line) + ":" +
                  std::to_string(lc.column) + ": " + d.message;
      // simulator.expects / observes disagreeing at the end is a failed assertion (8.12).
      bool assertion = sim.errorInfo().object == Store::kSimulator &&
                       sim.errorInfo().message.rfind("expected ", 0) == 0;
      r.status = assertion ? RunResult::Status::Fail : RunResult::Status::Error;
    }
    if (r.status != RunResult::Status::Error && r.status != RunResult::Status::Cancelled) {
      const Store& store = sim.state().store();
      auto note = [&](RunResult::Status s, const std::string& m) {
        if (r.status == RunResult::Status::Pass || s == RunResult::Status::Error) {
          if (r.status != RunResult::Status::Error) r.message = m;
          r.status = s;
        }
      };
      for (size_t i = 0; i < all.size(); ++i) {
        const Measure& ms = *all[i];
        bool isReq = i >= measures_.size();
        std::string label =
            isReq ? "--require '" + ms.text + "'" : "measure " + ms.name + " ('" + ms.text + "')";
        std::vector<Value> values;
        std::string err;
        std::optional<Value> v;
        if (aggs.values(i, values, err)) {
          try {
            v = ExprEval(&model_, &store, &ms, &values).eval(*ms.expr);
          } catch (EvalError& x) {
            err = x.what();
          }
        }
        if (!v) {
          note(RunResult::Status::Error, label + " does not evaluate: " + err);
          continue;
        }
        if (!isReq) {
          r.measures[i] = *v;
        } else if (!v->isBool()) {
          note(RunResult::Status::Error, label + " gave " + formatValue(*v) + ", not a boolean");
        } else if (!v->asBool()) {
          note(RunResult::Status::Fail, label + " is false");
        }
      }
    }
  }
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<RunResult> Sweep::run(const SweepRunOptions& options,
                                  const std::vector<size_t>& indices) const {
  std::vector<size_t> which = indices;
  if (which.empty())
    for (size_t i = 0; i < runCount(); ++i) which.push_back(i);
  const size_t n = which.size();
  // Start order: positions into `which`.
  std::vector<size_t> order = options.order;
  if (order.size() != n) {
    order.resize(n);
    for (size_t i = 0; i < n; ++i) order[i] = i;
  }
  std::vector<RunResult> results(n);
  std::vector<char> done(n, 0);
  std::mutex mu;
  size_t next = 0, finished = 0;
  // Hands finished runs over in order (under mu).
  auto flush = [&](bool all) {
    while (next < n && (done[next] || all)) {
      if (done[next] && results[next].status != RunResult::Status::Cancelled && options.onResult)
        options.onResult(results[next]);
      ++next;
    }
  };
  auto body = [&](size_t k) {
    size_t pos = order[k];
    if (options.cancel && options.cancel->load()) {
      results[pos].index = which[pos];
      results[pos].status = RunResult::Status::Cancelled;
    } else {
      if (options.onStart) options.onStart(which[pos]);
      results[pos] = runOne(which[pos], options);
    }
    std::lock_guard<std::mutex> lock(mu);
    done[pos] = 1;
    ++finished;
    if (options.onProgress) options.onProgress(finished, n);
    flush(false);
  };
  unsigned threads = options.threads
                         ? options.threads
                         : static_cast<unsigned>(tbb::this_task_arena::max_concurrency());
  if (threads <= 1) {
    for (size_t k = 0; k < n; ++k) body(k);
  } else {
    // The arena asks for `threads` slots; the global limit lets TBB start that many workers
    // even where it would by default start fewer (more threads than cores).
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    // Runs are taken from one counter, in start order, by whichever thread is free: they
    // finish roughly in order, so rows stream out as they come rather than at the end.
    tbb::task_arena arena(static_cast<int>(threads));
    std::atomic<size_t> counter{0};
    arena.execute([&] {
      tbb::parallel_for(0u, threads, [&](unsigned) {
        for (size_t k; (k = counter.fetch_add(1)) < n;) body(k);
      });
    });
  }
  std::lock_guard<std::mutex> lock(mu);
  flush(true);
  return results;
}

// --- output --------------------------------------------------------------------------------

std::string rowValueText(const Value& v) {
  if (v.isDouble()) {
    char buf[32];
    auto res = std::to_chars(buf, buf + sizeof buf, v.asDouble());
    return std::string(buf, res.ptr);
  }
  if (v.isVector()) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + rowValueText(v.elems()[i]);
    return s + "]";
  }
  return formatValue(v);
}

namespace {

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

nlohmann::json jsonValue(const Value& v) {
  if (v.isInt()) return v.asInt();
  if (v.isDouble()) {
    if (std::isfinite(v.asDouble())) return v.asDouble();
    return rowValueText(v);  // NaN and infinities as text ("NaN", "inf")
  }
  if (v.isBool()) return v.asBool();
  if (v.isString()) return v.str();
  if (v.isVector()) {
    nlohmann::json a = nlohmann::json::array();
    for (const Value& e : v.elems()) a.push_back(jsonValue(e));
    return a;
  }
  return formatValue(v);
}

}  // namespace

std::string csvHeader(const Sweep& s) {
  std::string h = "run";
  for (const SweepParam& p : s.plan().params) h += "," + csvCell(p.name);
  for (const Measure& m : s.measures()) h += "," + csvCell(m.name);
  return h + ",status,message,end_time,wall_s\n";
}

std::string csvRow(const Sweep& s, const RunResult& r) {
  std::string line = std::to_string(r.index);
  for (const Value& v : s.plan().runs[r.index]) line += "," + csvCell(rowValueText(v));
  for (const auto& m : r.measures) line += "," + (m ? csvCell(rowValueText(*m)) : std::string());
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.4f", r.wallSeconds);
  return line + "," + statusName(r.status) + "," + csvCell(r.message) + "," +
         rowValueText(Value::real(r.endTime)) + "," + wall + "\n";
}

std::string jsonRow(const Sweep& s, const RunResult& r) {
  nlohmann::ordered_json j;
  j["run"] = r.index;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (size_t k = 0; k < s.plan().params.size(); ++k)
    params[s.plan().params[k].name] = jsonValue(s.plan().runs[r.index][k]);
  j["params"] = params;
  nlohmann::ordered_json ms = nlohmann::ordered_json::object();
  for (size_t k = 0; k < s.measures().size(); ++k)
    ms[s.measures()[k].name] = r.measures[k] ? nlohmann::ordered_json(jsonValue(*r.measures[k]))
                                             : nlohmann::ordered_json(nullptr);
  j["measures"] = ms;
  j["status"] = statusName(r.status);
  j["message"] = r.message;
  j["end_time"] = r.endTime;
  j["wall_s"] = r.wallSeconds;
  return j.dump() + "\n";
}

namespace {

Value valueOfJson(const nlohmann::json& j) {
  if (j.is_number_integer()) return Value::integer(j.get<int32_t>());
  if (j.is_number()) return Value::real(j.get<double>());
  if (j.is_boolean()) return Value::boolean(j.get<bool>());
  if (j.is_string()) {
    const std::string& t = j.get_ref<const std::string&>();
    if (t == "nan" || t == "-nan") return Value::real(std::nan(""));
    if (t == "inf") return Value::real(HUGE_VAL);
    if (t == "-inf") return Value::real(-HUGE_VAL);
    return Value::string(t);
  }
  ValueVec v;
  if (j.is_array())
    for (const auto& e : j) v.push_back(valueOfJson(e));
  return Value::vector(std::move(v));
}

}  // namespace

bool parseJsonRow(const std::string& line, const Sweep& s, RunResult& out, std::string& error) {
  nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("run") || !j["run"].is_number_unsigned()) {
    error = "not a row of a sweep";
    return false;
  }
  out = RunResult{};
  out.index = j["run"].get<size_t>();
  if (out.index >= s.runCount()) {
    error = "run " + std::to_string(out.index) + " is not in the plan";
    return false;
  }
  const std::string st = j.value("status", "");
  out.status = st == "pass"    ? RunResult::Status::Pass
               : st == "fail"  ? RunResult::Status::Fail
               : st == "error" ? RunResult::Status::Error
                               : RunResult::Status::Cancelled;
  out.message = j.value("message", "");
  out.endTime = j.value("end_time", 0.0);
  out.wallSeconds = j.value("wall_s", 0.0);
  out.measures.resize(s.measures().size());
  const auto& ms = j["measures"];
  for (size_t k = 0; k < s.measures().size(); ++k)
    if (ms.is_object() && ms.contains(s.measures()[k].name) && !ms[s.measures()[k].name].is_null())
      out.measures[k] = valueOfJson(ms[s.measures()[k].name]);
  return true;
}

std::string modelFingerprint(const std::string& text) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(text)));
  return buf;
}

std::vector<size_t> chunkIndices(size_t runs, size_t chunks, size_t i) {
  std::vector<size_t> out;
  for (size_t r = i * runs / chunks; r < (i + 1) * runs / chunks; ++r) out.push_back(r);
  return out;
}

std::string summaryText(const Sweep& s, const std::vector<RunResult>& results) {
  size_t pass = 0, fail = 0, err = 0, cancelled = 0;
  for (const RunResult& r : results) switch (r.status) {
      case RunResult::Status::Pass:
        ++pass;
        break;
      case RunResult::Status::Fail:
        ++fail;
        break;
      case RunResult::Status::Error:
        ++err;
        break;
      default:
        ++cancelled;
    }
  std::ostringstream o;
  o << "runs: " << results.size() - cancelled << " of " << s.runCount() << ", passed " << pass
    << ", failed " << fail << ", errors " << err;
  if (cancelled) o << ", not run " << cancelled;
  o << "\n";
  auto params = [&](size_t run) {
    std::string t;
    for (size_t k = 0; k < s.plan().params.size(); ++k)
      t += (k ? ", " : "") + s.plan().params[k].name + "=" + rowValueText(s.plan().runs[run][k]);
    return t.empty() ? std::string("the model's own values") : t;
  };
  for (size_t m = 0; m < s.measures().size(); ++m) {
    const RunResult *hi = nullptr, *lo = nullptr;
    for (const RunResult& r : results) {
      const auto& v = r.measures.size() > m ? r.measures[m] : std::nullopt;
      if (!v || !v->isNumber()) continue;
      double x = v->asDouble();
      if (!hi || x > hi->measures[m]->asDouble() ||
          (std::isnan(x) && !std::isnan(hi->measures[m]->asDouble())))
        hi = &r;
      if (!lo || x < lo->measures[m]->asDouble()) lo = &r;
    }
    o << s.measures()[m].name << " (" << s.measures()[m].text << "): ";
    if (!hi) {
      o << "no numeric value\n";
      continue;
    }
    o << "max " << rowValueText(*hi->measures[m]) << " (run " << hi->index << ": "
      << params(hi->index) << "), min " << rowValueText(*lo->measures[m]) << " (run " << lo->index
      << ": " << params(lo->index) << ")\n";
  }
  size_t shown = 0;
  for (const RunResult& r : results) {
    if (r.status != RunResult::Status::Fail && r.status != RunResult::Status::Error) continue;
    if (shown++ == 10) {
      o << "  ...\n";
      break;
    }
    o << "  run " << r.index << " " << statusName(r.status) << " (" << params(r.index)
      << "): " << r.message << "\n";
  }
  return o.str();
}

}  // namespace acumen::sim
