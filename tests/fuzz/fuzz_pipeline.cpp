// libFuzzer target (issue 17 item 1b): the whole pipeline — compile, then a bounded run under
// one of the semantics (at most kMaxRows output rows, 200 live objects, 2000 discrete steps
// at an instant, simulated time at most 10 s), with every output row turned into a `_3D` frame
// (core/scene/frames.h, as `render` and the IDE do). A model may be rejected or stop with a
// run-time error; it must never crash, trip a sanitizer, hang or exhaust memory.
//
// The inputs are models, so a grammar-aware mutator (LLVMFuzzerCustomMutator) works on tokens:
// it splits the text into identifiers, numbers, strings, operators and spaces, then deletes,
// duplicates, swaps or replaces token runs, or inserts a token from the Acumen vocabulary
// (keywords, operators, built-ins, `_3D` shape names, edge-case numbers), keeping the text a
// near-model; one mutation in eight is libFuzzer's own byte-level mutation. An input that
// starts with a byte 0-5 runs under the semantics of that index (kSemantics), any other input
// under "traditional", so plain models (examples/, tests/data/) are seeds as they are.
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "core/scene/frames.h"
#include "core/scene/scene.h"
#include "core/sim/model.h"
#include "core/sim/semantics.h"
#include "core/sim/simulation.h"
#include "core/sim/trace.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t maxSize);

namespace {

constexpr size_t kMaxRows = 300;
constexpr size_t kMaxSource = 16 * 1024;
const char* const kSemantics[] = {"traditional", "forward-euler", "sequential-2012",
                                  "rk4",         "dopri45",       "bdf"};

// Builds the frame of every output row, as `acumen-cli render` and the IDE's 3D view do.
class FrameChecker : public acumen::sim::RowListener {
 public:
  explicit FrameChecker(const acumen::CompiledModel& m) : builder_(m, "/nonexistent/_3D") {}
  void onRow(const acumen::sim::RowView& row) override {
    if (failed_) return;
    acumen::Diagnostic diag;
    if (!builder_.build(row, scene_, diag)) {
      failed_ = true;
      if (diag.message.empty()) __builtin_trap();  // a refused scene always says why
    }
  }

 private:
  acumen::scene::FrameBuilder builder_;
  acumen::scene::Scene scene_;
  bool failed_ = false;
};

// --- the token-level mutator -----------------------------------------------------------------

const std::vector<std::string>& vocabulary() {
  static const std::vector<std::string> words = {"class ",
                                                 "end ",
                                                 "private ",
                                                 "if ",
                                                 "else ",
                                                 "switch ",
                                                 "case ",
                                                 "create ",
                                                 "terminate ",
                                                 "for ",
                                                 "in ",
                                                 "sum ",
                                                 "model ",
                                                 "initially ",
                                                 "always ",
                                                 "lagrange ",
                                                 "over ",
                                                 "implicit ",
                                                 "Main(simulator)",
                                                 "simulator.",
                                                 "time",
                                                 "timeStep",
                                                 "endTime",
                                                 "self",
                                                 "children",
                                                 "className",
                                                 "dot",
                                                 "norm",
                                                 "sin",
                                                 "cos",
                                                 "sqrt",
                                                 "exp",
                                                 "log",
                                                 "abs",
                                                 "_3D",
                                                 "_3DView",
                                                 "\"Sphere\"",
                                                 "\"Box\"",
                                                 "\"Cylinder\"",
                                                 "\"Text\"",
                                                 "\"OBJ\"",
                                                 "\"Cone\"",
                                                 "'",
                                                 "''",
                                                 " = ",
                                                 " := ",
                                                 "==",
                                                 "~=",
                                                 "<",
                                                 ">",
                                                 "<=",
                                                 ">=",
                                                 "&&",
                                                 "||",
                                                 "+",
                                                 "-",
                                                 "*",
                                                 "/",
                                                 "^",
                                                 ".*",
                                                 "(",
                                                 ")",
                                                 "[",
                                                 "]",
                                                 ",",
                                                 ";",
                                                 ".",
                                                 "0",
                                                 "1",
                                                 "-1",
                                                 "0.5",
                                                 "2",
                                                 "1e308",
                                                 "-1e308",
                                                 "1e-300",
                                                 "5e-324",
                                                 "100000",
                                                 "true",
                                                 "false",
                                                 "\"s\"",
                                                 "\n",
                                                 " ",
                                                 "//x\n",
                                                 "/*",
                                                 "*/",
                                                 "#semantics \"2014 Reference\"\n"};
  return words;
}

struct Tok {
  size_t begin, end;
};

std::vector<Tok> tokenize(std::string_view s) {
  std::vector<Tok> toks;
  size_t i = 0;
  auto cls = [](unsigned char c) {
    if (std::isalnum(c) || c == '_' || c == '.' || c >= 0x80) return 0;
    if (std::isspace(c)) return 1;
    if (c == '"') return 2;
    return 3;
  };
  while (i < s.size()) {
    const size_t b = i;
    const int k = cls(static_cast<unsigned char>(s[i]));
    if (k == 2) {
      i = s.find('"', i + 1);
      i = i == std::string_view::npos ? s.size() : i + 1;
    } else if (k == 3) {
      ++i;
    } else {
      while (i < s.size() && cls(static_cast<unsigned char>(s[i])) == k) ++i;
    }
    toks.push_back({b, i});
  }
  return toks;
}

std::string mutateTokens(const std::string& text, std::mt19937& rng) {
  const std::vector<Tok> toks = tokenize(text);
  if (toks.empty()) return vocabulary()[rng() % vocabulary().size()];
  auto run = [&](size_t& a, size_t& b) {
    a = rng() % toks.size();
    b = std::min(toks.size(), a + 1 + rng() % 8);
  };
  auto piece = [&](size_t a, size_t b) {
    return text.substr(toks[a].begin, toks[b - 1].end - toks[a].begin);
  };
  size_t a, b, c, d;
  run(a, b);
  const std::string head = text.substr(0, toks[a].begin), tail = text.substr(toks[b - 1].end);
  switch (rng() % 6) {
    case 0:  // delete a run
      return head + tail;
    case 1:  // duplicate a run
      return head + piece(a, b) + piece(a, b) + tail;
    case 2:  // replace a run by a word of the vocabulary
      return head + vocabulary()[rng() % vocabulary().size()] + tail;
    case 3:  // insert a word before a token
      return head + vocabulary()[rng() % vocabulary().size()] + piece(a, b) + tail;
    case 4: {  // copy another run over this one
      run(c, d);
      return head + piece(c, d) + tail;
    }
    default: {  // replace a number or a name by another token of the same text
      run(c, d);
      return head + piece(c, c + 1) + text.substr(toks[a].end);
    }
  }
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t maxSize,
                                          unsigned int seed) {
  std::mt19937 rng(seed);
  if (size < 2 || maxSize < 2 || rng() % 8 == 0) return LLVMFuzzerMutate(data, size, maxSize);
  const bool prefixed = data[0] < std::size(kSemantics);
  std::string text(reinterpret_cast<const char*>(data) + prefixed, size - prefixed);
  for (unsigned n = 1 + rng() % 3; n > 0; --n) text = mutateTokens(text, rng);
  std::string out = prefixed ? std::string(1, static_cast<char>(data[0])) : std::string();
  if (rng() % 16 == 0)  // another semantics
    out = std::string(1, static_cast<char>(rng() % std::size(kSemantics)));
  out += text;
  const size_t n = std::min(maxSize, out.size());
  std::memcpy(data, out.data(), n);
  return n;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > kMaxSource) return -1;  // -1: not added to the corpus
  const bool prefixed = size > 0 && data[0] < std::size(kSemantics);
  const char* semanticsId = prefixed ? kSemantics[data[0]] : "traditional";
  acumen::SourceFile file(
      "fuzz.acm", std::string(reinterpret_cast<const char*>(data) + prefixed, size - prefixed));
  acumen::Diagnostics diags;
  std::optional<acumen::CompiledModel> model = acumen::compile(file, diags);
  (void)acumen::renderDiagnostics(file, diags.all());
  if (!model) return 0;
  const acumen::sim::Semantics* semantics = acumen::sim::registry().find(semanticsId);
  if (!semantics) __builtin_trap();

  acumen::sim::SimulationOptions opts;
  opts.limits.maxLiveObjects = 200;
  opts.limits.maxDiscreteSteps = 2000;
  acumen::sim::Simulation simulation(*model, *semantics, opts);
  FrameChecker frames(*model);
  simulation.addListener(&frames);
  acumen::sim::RunStatus status = simulation.init();
  for (size_t rows = 0; status == acumen::sim::RunStatus::Running && rows < kMaxRows; ++rows) {
    if (!(simulation.time() <= 10)) break;
    status = simulation.stepToNextRow();
  }
  if (status == acumen::sim::RunStatus::Error) {
    if (!simulation.error()) __builtin_trap();
    (void)acumen::renderDiagnostic(file, *simulation.error());
  }
  return 0;
}
