// Kernels (core/eval/kernel.h): a deterministic randomized differential test. Models are
// generated from fixed seeds (std::mt19937, no distributions, so the models are the same on
// every standard library): one class with doubles, integers, vectors and a string mode, a body
// of equations, nested ifs, switches on the mode and guarded discrete assignments; Main
// creates 1 to 70 objects of it (full and partial batches of lanes), sometimes holding one of
// them (reading c.x, writing c.u) or creating holder objects with a child each. Every model
// runs with and without kernels (Machine::useKernels) under "traditional", some also under
// "rk4" and "forward-euler"; the traces, the final stores and the errors (message, range,
// time, object, field) must be identical, doubles by bit pattern. The test also checks that
// most models compile and that kernels really ran lanes in a good fraction of them.
//
// KERNEL_FUZZ_MODELS=n runs n models (default 300); KERNEL_FUZZ_FIRST=s starts at seed s;
// KERNEL_FUZZ_VERBOSE=1 prints every model and its outcome.
#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "tests/core/kernel_compare.h"
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

// ---------------------------------------------------------------------------------------------
// The generator.

class Rng {
 public:
  explicit Rng(uint32_t seed) : g_(seed) {}
  uint32_t below(uint32_t n) { return static_cast<uint32_t>(g_() % n); }
  bool chance(unsigned percent) { return below(100) < percent; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[below(static_cast<uint32_t>(v.size()))];
  }

 private:
  std::mt19937 g_;
};

struct VecField {
  std::string name;
  int width;
};

class ModelGen {
 public:
  explicit ModelGen(uint32_t seed) : r_(seed) {}

  std::string generate() {
    declareFields();
    std::ostringstream body;
    std::set<std::string> eqUsed, discUsed;
    body << stmts(3 + static_cast<int>(r_.below(6)), 0, eqUsed, discUsed, "  ");
    std::string cls =
        "class C(" + params_ + ")\n  private " + privates_ + " end\n" + body.str() + "\nend\n";
    return mainClass() + cls;
  }

 private:
  Rng r_;
  std::string params_, privates_;
  bool modeParam_ = false, xInt_ = false;
  std::vector<std::string> scalars_;      // readable scalar fields
  std::vector<VecField> vectors_;         // readable vector fields
  std::vector<std::string> eqScalars_;    // targets of scalar equations
  std::vector<VecField> eqVectors_;       // targets of vector equations
  std::vector<std::string> discScalars_;  // targets of scalar discrete assignments
  std::vector<VecField> discVectors_;
  std::vector<std::string> switchCases_;
  std::string top_;  // the highest derivative of x

  const std::vector<std::string> modes_ = {"A", "B", "C"};

  std::string lit() {
    static const std::vector<std::string> ints = {"0", "1", "2", "3", "-1", "10"};
    static const std::vector<std::string> dbls = {"0.0",  "-0.0", "0.5", "1.5", "-2.5",
                                                  "0.25", "3.0",  "0.1", "1.0", "-0.5",
                                                  "2.0",  "0.75", "-1.0"};
    return r_.chance(25) ? r_.pick(ints) : r_.pick(dbls);
  }
  std::string field() { return r_.pick(scalars_); }

  void declareFields() {
    modeParam_ = r_.chance(50);
    params_ = modeParam_ ? "x, a, mode" : "x, a";
    std::vector<std::string> priv;
    scalars_ = {"x", "x'", "a", "y", "z", "u"};
    priv.push_back("x' := " + r_.pick(std::vector<std::string>{"0", "0.0", "a", "1.5", "-0.5"}));
    bool second = r_.chance(50);
    if (second) {
      priv.push_back("x'' := " + r_.pick(std::vector<std::string>{"0", "0.0", "-9.81", "a"}));
      scalars_.push_back("x''");
      top_ = "x''";
    } else {
      top_ = "x'";
    }
    eqScalars_ = {top_, "y", "z"};
    if (second && r_.chance(5)) eqScalars_.push_back("x'");  // an equation and an integration
    discScalars_ = {"x", "x'", "y", "z", "k", "a"};
    priv.push_back("y := " + r_.pick(std::vector<std::string>{"0", "0.0", "a", "0.5"}));
    priv.push_back("z := 0.0");
    priv.push_back("k := 0");
    priv.push_back("u := 0.0");
    priv.push_back("s := 0.0");
    if (r_.chance(50)) {  // a second state variable
      priv.push_back("p := " + r_.pick(std::vector<std::string>{"0.0", "a", "1", "0.5"}));
      priv.push_back("p' := " + r_.pick(std::vector<std::string>{"1", "0.5", "-a", "0.0"}));
      scalars_.push_back("p");
      scalars_.push_back("p'");
      eqScalars_.push_back("p'");
      discScalars_.push_back("p");
    }
    if (r_.chance(40)) {  // a clock
      priv.push_back("t := 0.0");
      priv.push_back("t' := 1");
      scalars_.push_back("t");
      discScalars_.push_back("t");
    }
    // Vectors.
    int wv = 2 + static_cast<int>(r_.below(2));
    static const std::vector<std::string> v2 = {"[0.5, 0.25]", "[1, 2]", "[a, 0.5]", "[0.0, -1.0]"};
    static const std::vector<std::string> v3 = {"[0.5, 0.25, 1.0]", "[1, 2, 3]", "[a, 0.5, -0.0]",
                                                "[0.0, 0.0, 1.0]"};
    priv.push_back("v := " + r_.pick(wv == 2 ? v2 : v3));
    vectors_.push_back({"v", wv});
    discVectors_.push_back({"v", wv});
    int ww = r_.chance(70) ? wv : 5 - wv;
    priv.push_back(std::string("w := ") + (ww == 2 ? "[0.0, 0.0]" : "[0.0, 0.0, 0.0]"));
    vectors_.push_back({"w", ww});
    eqVectors_.push_back({"w", ww});
    if (r_.chance(35)) {  // a vector state variable
      int wq = 2 + static_cast<int>(r_.below(2));
      priv.push_back(std::string("q := ") + (wq == 2 ? "[1.0, 0.0]" : "[1.0, 0.0, 0.5]"));
      priv.push_back(std::string("q' := ") + (wq == 2 ? "[0.0, 1.0]" : "[0.0, 1.0, 0.0]"));
      vectors_.push_back({"q", wq});
      vectors_.push_back({"q'", wq});
      eqVectors_.push_back({"q'", wq});
    }
    if (!modeParam_)
      priv.push_back("mode := \"" + r_.pick(std::vector<std::string>{"A", "B"}) + "\"");
    privates_.clear();
    for (size_t i = 0; i < priv.size(); ++i) privates_ += (i ? "; " : "") + priv[i];
    // The cases of the switches: usually the modes that can start, sometimes one less.
    switchCases_ = {"A", "B"};
    if (r_.chance(60)) switchCases_.push_back("C");
    if (r_.chance(8)) switchCases_.erase(switchCases_.begin() + r_.below(2));
  }

  std::string vecLit(int width, int depth) {
    std::string s = "[";
    for (int i = 0; i < width; ++i) {
      if (i) s += ", ";
      s += r_.chance(50) ? lit() : scalar(depth);
    }
    return s + "]";
  }

  const VecField* vecOfWidth(int width) {
    std::vector<const VecField*> c;
    for (const VecField& v : vectors_)
      if (v.width == width) c.push_back(&v);
    if (c.empty()) return nullptr;
    return c[r_.below(static_cast<uint32_t>(c.size()))];
  }

  std::string vec(int width, int depth) {
    if (r_.chance(3)) width = 5 - width;  // a length mismatch (QUIRK-8)
    uint32_t k = depth <= 0 ? r_.below(2) : r_.below(7);
    const VecField* f = vecOfWidth(width);
    switch (k) {
      case 0:
        if (f) return f->name;
        [[fallthrough]];
      case 1:
        return vecLit(width, depth - 1);
      case 2:
      case 3:
        return "(" + vec(width, depth - 1) + (r_.chance(50) ? " + " : " - ") +
               vec(width, depth - 1) + ")";
      case 4:
        return "(" + scalar(depth - 1) + "*" + vec(width, depth - 1) + ")";
      case 5:
        return "(" + vec(width, depth - 1) + "*" + scalar(depth - 1) + ")";
      default:
        return f ? f->name : vecLit(width, depth - 1);
    }
  }

  std::string scalar(int depth) {
    if (depth <= 0 || r_.chance(18)) {
      if (r_.chance(55)) return r_.chance(8) ? "-" + field() : field();
      return lit();
    }
    uint32_t k = r_.below(100);
    if (k < 38) {
      static const std::vector<std::string> ops = {" + ", " - ", "*", "/"};
      return "(" + scalar(depth - 1) + r_.pick(ops) + scalar(depth - 1) + ")";
    }
    if (k < 48) {
      static const std::vector<std::string> ex = {"2", "3", "0.5", "(-1)", "2.0"};
      return "((" + scalar(depth - 1) + ")^" + r_.pick(ex) + ")";
    }
    if (k < 55) return "(-(" + scalar(depth - 1) + "))";
    if (k < 80) {
      static const std::vector<std::string> fns = {"sin", "cos", "sqrt", "abs", "exp"};
      std::string f = r_.pick(fns);
      std::string arg = scalar(depth - 1);
      if (f == "sqrt" && r_.chance(70)) arg = "abs(" + arg + ")";
      if (f == "exp" && r_.chance(70)) arg = "sin(" + arg + ")";
      return f + "(" + arg + ")";
    }
    if (k < 87) return "atan2(" + scalar(depth - 1) + ", " + scalar(depth - 1) + ")";
    if (k < 99) {
      int w = 2 + static_cast<int>(r_.below(2));
      return "dot(" + vec(w, depth - 1) + ", " + vec(w, depth - 1) + ")";
    }
    const VecField& v = r_.pick(vectors_);
    return v.name + "(" + std::to_string(r_.below(static_cast<uint32_t>(v.width))) + ")";
  }

  std::string cond(int depth) {
    uint32_t k = depth <= 0 ? r_.below(60) : r_.below(100);
    static const std::vector<std::string> rel = {" < ", " > ", " <= ", " >= "};
    if (k < 35) return field() + r_.pick(rel) + lit();
    if (k < 45) return scalar(1) + r_.pick(rel) + scalar(1);
    if (k < 52) {
      static const std::vector<std::string> eqs = {"x == 0.5", "y == 0",   "y == 0.0", "a == 1",
                                                   "a == 1.0", "z ~= 0.0", "x' == 0",  "x' ~= 0.0",
                                                   "z == 0.5", "s == 1.0", "a == 0.25"};
      if (r_.chance(10)) return r_.pick(std::vector<std::string>{"k == 0", "k == 1", "k ~= 0"});
      return r_.pick(eqs);
    }
    if (k < 60) return "mode == \"" + r_.pick(modes_) + "\"";
    if (k < 75) return "(" + cond(depth - 1) + " && " + cond(depth - 1) + ")";
    if (k < 88) return "(" + cond(depth - 1) + " || " + cond(depth - 1) + ")";
    if (k < 97) return "not(" + cond(depth - 1) + ")";
    if (k < 98) return "v == " + vecLit(vectors_[0].width, 0);
    return r_.chance(50) ? "true" : "false";
  }

  // Picks a target, usually one not yet written on this path (so most models are conflict-free).
  template <class T>
  const T* target(const std::vector<T>& pool, std::set<std::string>& used,
                  std::string (*nameOf)(const T&)) {
    for (int tries = 0; tries < 4; ++tries) {
      const T& t = r_.pick(pool);
      if (!used.count(nameOf(t))) {
        used.insert(nameOf(t));
        return &t;
      }
    }
    if (r_.chance(3)) return &r_.pick(pool);  // written twice: a conflict when the values differ
    return nullptr;
  }
  static std::string nameS(const std::string& s) { return s; }
  static std::string nameV(const VecField& v) { return v.name; }

  // Does `expr` read the field `name` (x is not x', x' is not x'')?
  static bool mentions(const std::string& expr, const std::string& name) {
    auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (size_t at = expr.find(name); at != std::string::npos; at = expr.find(name, at + 1)) {
      size_t after = at + name.size();
      if (at > 0 && word(expr[at - 1])) continue;
      if (after < expr.size() && (word(expr[after]) || expr[after] == '\'')) continue;
      return true;
    }
    return false;
  }

  // "" when every target is taken on this path.
  std::string equation(std::set<std::string>& used) {
    if (r_.chance(25)) {
      if (const VecField* v = target(eqVectors_, used, nameV))
        return v->name + " = " + vec(v->width, 1 + static_cast<int>(r_.below(2)));
    }
    if (const std::string* s = target(eqScalars_, used, nameS))
      return *s + " = " + scalar(1 + static_cast<int>(r_.below(3)));
    return "";
  }

  // A discrete assignment whose value usually does not read its target (a fixed point comes).
  std::string discrete(std::set<std::string>& used) {
    if (r_.chance(12)) {
      if (const VecField* v = target(discVectors_, used, nameV)) {
        std::string e = vec(v->width, 1);
        for (int i = 0; i < 3 && mentions(e, v->name); ++i) e = vec(v->width, 1);
        return v->name + " := " + e;
      }
    }
    if (const std::string* s = target(discScalars_, used, nameS)) {
      if (*s == "k") return "k := " + std::string(r_.chance(50) ? "1" : "2");
      if (r_.chance(35)) return *s + " := " + lit();
      std::string e = scalar(1 + static_cast<int>(r_.below(2)));
      for (int i = 0; i < 4 && mentions(e, *s); ++i) e = scalar(1 + static_cast<int>(r_.below(2)));
      return *s + " := " + e;
    }
    return "";
  }

  std::string modeChange(std::set<std::string>& used) {
    if (used.count("mode") && !r_.chance(5)) return "";
    used.insert("mode");
    return "mode := \"" + r_.pick(modes_) + "\"";
  }

  // A guarded discrete block: if cond  d1; d2  end (often with a mode change or a reset).
  std::string guarded(int depth, std::set<std::string>& disc, const std::string& ind) {
    std::string c;
    std::vector<std::string> ds;
    std::set<std::string> local = disc;
    uint32_t g = r_.below(100);
    if (g < 15 && (!local.count("x'") || r_.chance(5))) {  // the bouncing ball's reset
      c = "x < 0 && x' < 0";
      ds.push_back(r_.chance(50) ? "x' := -0.8*x'" : "x' := -(x'*0.9) + 0.0");
      local.insert("x'");
    } else if (g < 30 && std::find(scalars_.begin(), scalars_.end(), "t") != scalars_.end() &&
               !local.count("t")) {  // a clock that restarts
      c = "t > " + r_.pick(std::vector<std::string>{"0.1", "0.2", "0.05", "0.3"});
      ds.push_back("t := 0.0");
      local.insert("t");
    } else if (g < 30 && !local.count("k") && r_.chance(25)) {  // an integer counter
      c = r_.chance(70) ? "k < 3" : "k < 2 && " + cond(0);
      ds.push_back("k := k + 1");
      local.insert("k");
    } else {
      c = cond(depth + 1);
    }
    int n = (ds.empty() ? 1 : 0) + static_cast<int>(r_.below(2));
    for (int i = 0; i < n; ++i) {
      std::string d = r_.chance(25) ? modeChange(local) : discrete(local);
      if (!d.empty()) ds.push_back(d);
    }
    if (ds.empty()) ds.push_back("s := 1.0");  // never a conflict: always the same value
    disc.insert(local.begin(), local.end());
    std::string s = "if " + c + "\n";
    for (size_t i = 0; i < ds.size(); ++i)
      s += ind + "  " + ds[i] + (i + 1 < ds.size() ? ";\n" : "\n");
    return s + ind + "end";
  }

  std::string stmts(int n, int depth, std::set<std::string>& eq, std::set<std::string>& disc,
                    const std::string& ind) {
    std::string out;
    for (int i = 0; i < n; ++i) {
      if (i) out += ";\n";
      out += ind + stmt(depth, eq, disc, ind);
    }
    return out;
  }

  std::string stmt(int depth, std::set<std::string>& eq, std::set<std::string>& disc,
                   const std::string& ind) {
    uint32_t k = r_.below(100);
    if (depth >= 2 && k >= 40 && k < 75) k = 0;
    if (k < 40) {
      std::string e = equation(eq);
      if (!e.empty()) return e;
      k = 80;
    }
    if (k < 55 && depth < 2) {  // if / else
      std::string c = cond(2);
      std::set<std::string> eqT = eq, eqE = eq, dT = disc, dE = disc;
      std::string s = "if " + c + "\n" +
                      stmts(1 + static_cast<int>(r_.below(2)), depth + 1, eqT, dT, ind + "  ") +
                      "\n";
      if (r_.chance(60))
        s += ind + "else\n" +
             stmts(1 + static_cast<int>(r_.below(2)), depth + 1, eqE, dE, ind + "  ") + "\n";
      eq.insert(eqT.begin(), eqT.end());
      eq.insert(eqE.begin(), eqE.end());
      disc.insert(dT.begin(), dT.end());
      disc.insert(dE.begin(), dE.end());
      return s + ind + "end";
    }
    if (k < 67 && depth < 1) {  // switch on the mode
      std::string s = "switch mode\n";
      std::set<std::string> eqAll = eq, dAll = disc;
      for (const std::string& c : switchCases_) {
        std::set<std::string> e = eq, d = disc;
        s += ind + "  case \"" + c + "\"\n";
        s += stmts(1 + static_cast<int>(r_.below(2)), depth + 1, e, d, ind + "    ") + "\n";
        eqAll.insert(e.begin(), e.end());
        dAll.insert(d.begin(), d.end());
      }
      eq = eqAll;
      disc = dAll;
      return s + ind + "end";
    }
    if (k < 92) return guarded(depth, disc, ind);
    std::string d = k < 96 ? modeChange(disc) : discrete(disc);  // unconditional
    return d.empty() ? guarded(depth, disc, ind) : d;
  }

  // Arguments of one create: x, a (and the mode), from the loop variable `i` (an integer).
  std::string args(const std::string& i, const std::string& mode) {
    static const std::vector<std::string> xs = {"0.05*@", "0.1*@ - 0.5", "@",
                                                "0.5",    "1 - 0.03*@",  "-0.01*@"};
    static const std::vector<std::string> as = {"@",           "0.25*@",       "1.5",   "@ % 4",
                                                "1.0*(@ % 3)", "0.5 - 0.02*@", "-0.75", "0.1*@"};
    auto subst = [&](const std::string& t) {
      std::string s;
      for (char c : t) s += c == '@' ? i : std::string(1, c);
      return s;
    };
    std::string s = subst(r_.pick(xs)) + ", " + subst(r_.pick(as));
    if (modeParam_) s += ", \"" + mode + "\"";
    return s;
  }

  std::string mainClass() {
    int n = 1 + static_cast<int>(r_.below(70));
    uint32_t variant = r_.below(100);
    bool holdOne = variant < 20, holders = variant >= 20 && variant < 35;
    static const std::vector<std::string> ends = {"0.05", "0.1", "0.2", "0.3", "0.5", "0.15"};
    std::string priv = "done := false";
    std::string body;
    if (holdOne) {
      priv += "; c := create C(" + args("7", "A") + "); cx := 0.0";
      --n;
    }
    int n1 = n, n2 = 0;
    if (n > 1 && r_.chance(40)) {
      n1 = 1 + static_cast<int>(r_.below(static_cast<uint32_t>(n - 1)));
      n2 = n - n1;
    }
    std::string holderClass;
    if (holders) {
      int m = 1 + static_cast<int>(r_.below(6));
      body += "    for j = 1:" + std::to_string(m) + "  create P(j)  end;\n";
      holderClass = "class P(h)\n  private c := create C(" + args("h", "B") +
                    "); r := 0.0 end\n  r = c.x*2.0 + h;\n  c.u = " +
                    r_.pick(std::vector<std::string>{"r", "sin(r)", "r*0.5 - c.y", "-r"}) +
                    "\nend\n";
    }
    if (n1 > 0)
      body += "    for i = 1:" + std::to_string(n1) + "  create C(" + args("i", "A") + ")  end;\n";
    if (n2 > 0)
      body += "    for i = 1:" + std::to_string(n2) + "  create C(" + args("i", "B") + ")  end;\n";
    std::string text = "class Main(simulator)\n  private " + priv + " end\n" +
                       "  simulator.endTime := " + r_.pick(ends) + ";\n" +
                       "  simulator.timeStep := 0.01;\n" + "  if not(done)\n" + body +
                       "    done := true\n  end";
    if (holdOne)
      text += ";\n  cx = c.x;\n  c.u = " +
              r_.pick(std::vector<std::string>{"cx*2.0", "sin(cx) + 0.5", "c.y - cx", "-cx"});
    return text + "\nend\n" + holderClass;
  }
};

// ---------------------------------------------------------------------------------------------

// `native`: every object runs alone (no batches) and kernels become native code at once (else
// kernels stay interpreted).
std::unique_ptr<Run> runWith(const std::string& text, const std::string& semantics, bool kernels,
                             bool native = false) {
  auto r = compileOnly(text);
  if (!r->model) return r;
  const sim::Semantics* s = sim::registry().find(semantics);
  if (!s) {
    ADD_FAILURE() << "no semantics " << semantics;
    return r;
  }
  sim::SimulationOptions opts;
  opts.limits.maxDiscreteSteps = 60;  // a discrete loop is an error, quickly
  r->sim = std::make_unique<sim::Simulation>(*r->model, *s, opts);
  r->sim->addListener(&r->trace);
  r->sim->state().machine.useKernels = kernels;
  r->sim->state().machine.jitThreshold = native ? 0 : Machine::kNoJit;
  r->sim->state().machine.useBatches = !native;
  r->status = r->sim->run();
  return r;
}

size_t envSize(const char* name, size_t dflt) {
  const char* v = std::getenv(name);
  return v && *v ? static_cast<size_t>(std::strtoull(v, nullptr, 10)) : dflt;
}

struct Outcome {
  bool compiled = false;
  bool error = false;
  bool native = false;  // native code ran
  uint64_t lanes = 0, lanesTried = 0;
  std::string diff;
};

// Runs one model with and without kernels under `semantics`; reports the first difference.
Outcome check(const std::string& text, const std::string& semantics, uint32_t seed) {
  Outcome out;
  // Odd seeds with native code (every object alone), even seeds with the interpreted kernels.
  auto k = runWith(text, semantics, true, seed % 2 == 1);
  if (!k->model) return out;
  out.compiled = true;
  auto t = runWith(text, semantics, false);
  out.diff = firstDifference(*k, *t);
  out.error = k->status == sim::RunStatus::Error;
  out.lanes = kernelLanesDone(k->sim->state().machine.kernelReport());
  out.lanesTried = kernelLanesTried(k->sim->state().machine.kernelReport());
  out.native = k->sim->state().machine.kernelReport().find("native code") != std::string::npos;
  EXPECT_EQ(out.diff, "") << "seed " << seed << ", semantics " << semantics
                          << ", kernels on vs off\nerror (kernels): " << k->errorText()
                          << "\nkernel report:\n"
                          << k->sim->state().machine.kernelReport() << "model:\n"
                          << text;
  if (std::getenv("KERNEL_FUZZ_VERBOSE"))
    std::fprintf(stderr, "seed %u %s: %s lanes=%llu %s\n%s%s\n", seed, semantics.c_str(),
                 out.error ? "ERROR" : "ok", static_cast<unsigned long long>(out.lanes),
                 k->errorText().c_str(), k->sim->state().machine.kernelReport().c_str(),
                 text.c_str());
  return out;
}

}  // namespace

// Seeds beyond the default range that found mismatches (found with KERNEL_FUZZ_MODELS=20000
// KERNEL_FUZZ_FIRST=1000), fixed since. All were NaN sign bits: in a batch of two or more lanes the
// kernel's commutative Add and Mul (vectorised loops over lanes) return the NaN of the second
// operand where the tree walk (and a single-object kernel) returns the first one's; the fixed point
// test compares doubles by bit pattern, so even the number of discrete steps differs
// (seed 11633, traditional: stepCount 23 vs 18).
TEST(KernelFuzz, SeedsThatFoundMismatches) {
  // 24062: a discrete assignment of a folded integer constant in a kernel without registers
  // (the dead-code pass indexed an empty register table: a crash).
  // 41275 (rk4, native code): native code settled an unchanged discrete write (its stamp set)
  // and the lane failed later; the tree walk running the body then saw a second write, NaN
  // against NaN: "repeated discrete assignment". Pends are now settled after the last test.
  for (uint32_t seed : {4312u, 7282u, 7546u, 7687u, 8653u, 11401u, 11633u, 24062u, 41275u}) {
    const std::string text = ModelGen(seed).generate();
    Outcome o = check(text, "traditional", seed);
    ASSERT_TRUE(o.compiled) << seed;
    if (seed % 3 == 1) check(text, "rk4", seed);
    if (seed % 3 == 2) check(text, "forward-euler", seed);
  }
}

// The reduced form: y holds a NaN with a clear sign bit, -y the same NaN with the sign set.
// `y + -y` and `y*(-y)` must give the first operand's NaN (0x7ff8...) in every lane, as the
// tree walk does; `-y + y` the second's. One object (a single-object kernel) agreed; two or
// more (a batch) did not. The fix: a kernel lane whose + or * has two NaN operands is left to
// the tree walk (the compiler may swap a commutative operation's operands), so these lanes
// run the kernel's code, fall back, and agree; `y - y` keeps its order and stays in the kernel.
TEST(KernelFuzz, NaNOperandOrderInBatches) {
  for (const char* e : {"y + -y", "-y + y", "y*(-y)", "(-y)*y", "y - y", "(-y) - y"}) {
    const std::string text = std::string(
                                 "class Main(simulator)\n"
                                 "  private done := false end\n"
                                 "  simulator.endTime := 0.05;\n"
                                 "  if not(done)\n"
                                 "    for i = 1:3  create C(-(0.0/0.0))  end;\n"
                                 "    done := true\n"
                                 "  end\n"
                                 "end\n"
                                 "class C(y)\n"
                                 "  private a := 0.0; b := 0.0 end\n"
                                 "  a := ") +
                             e + ";\n  b = " + e + "\nend\n";
    Outcome o = check(text, "traditional", 0);
    EXPECT_TRUE(o.compiled) << e;
    EXPECT_GT(o.lanesTried, 0u) << e;  // the kernels ran (and handed these lanes back)
    const std::string ex = e;
    if (ex == "y - y" || ex == "(-y) - y") {
      EXPECT_GT(o.lanes, 0u) << e;  // a subtraction keeps its operand order: kernel lanes
    }
  }
}

// KERNEL_FUZZ_FILE=model.acm [KERNEL_FUZZ_SEMANTICS=rk4]: checks one model from a file (for
// reducing a failing model by hand).
TEST(KernelFuzz, ModelFromFile) {
  const char* path = std::getenv("KERNEL_FUZZ_FILE");
  if (!path) GTEST_SKIP() << "KERNEL_FUZZ_FILE not set";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const char* sem = std::getenv("KERNEL_FUZZ_SEMANTICS");
  Outcome o = check(text.str(), sem ? sem : "traditional", 0);
  EXPECT_TRUE(o.compiled) << compileOnly(text.str())->diagText();
}

TEST(KernelFuzz, GeneratedModelsAgreeWithAndWithoutKernels) {
  const size_t models = envSize("KERNEL_FUZZ_MODELS", 300);
  const size_t first = envSize("KERNEL_FUZZ_FIRST", 1);
  size_t compiled = 0, errors = 0, withLanes = 0, withNative = 0, extraRuns = 0, mismatches = 0;
  for (size_t m = 0; m < models; ++m) {
    const uint32_t seed = static_cast<uint32_t>(first + m);
    const std::string text = ModelGen(seed).generate();
    Outcome o = check(text, "traditional", seed);
    if (!o.compiled) {
      if (std::getenv("KERNEL_FUZZ_VERBOSE")) {
        auto r = compileOnly(text);
        std::fprintf(stderr, "seed %u does not compile:\n%s\n%s\n", seed, r->diagText().c_str(),
                     text.c_str());
      }
      continue;
    }
    ++compiled;
    errors += o.error;
    withLanes += o.lanes > 0;
    withNative += o.native;
    mismatches += !o.diff.empty();
    // Every third model also under rk4, every third (another one) under forward-euler.
    if (seed % 3 == 1) {
      mismatches += !check(text, "rk4", seed).diff.empty();
      ++extraRuns;
    } else if (seed % 3 == 2) {
      mismatches += !check(text, "forward-euler", seed).diff.empty();
      ++extraRuns;
    }
  }
  std::fprintf(stderr,
               "kernel fuzz: %zu models, %zu compiled, %zu ended in a run-time error, %zu ran "
               "kernel lanes (%zu native code), %zu runs under rk4/forward-euler, %zu mismatches\n",
               models, compiled, errors, withLanes, withNative, extraRuns, mismatches);
  // Most generated models are valid Acumen, and kernels really ran in many of them.
  EXPECT_GE(compiled * 10, models * 9) << "too many generated models do not compile";
  EXPECT_GE(withLanes * 5, compiled * 2)
      << "kernels ran lanes in too few models (observed: 185 of 300)";
  // Both successful runs and run-time errors are well represented.
  EXPECT_GE(errors * 20, compiled) << "too few models end in a run-time error";
  EXPECT_GE((compiled - errors) * 2, compiled) << "too many models end in a run-time error";
}
