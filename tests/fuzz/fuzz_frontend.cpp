// libFuzzer target (issue 17 item 1a): arbitrary bytes through the front end — lexer, parser,
// symbolic pass (EXT), resolver and compiler (acumen::compile, the one pipeline every caller
// uses) — and the rendering of every diagnostic with its source line and caret. Any crash,
// sanitizer report, hang or out-of-memory is a bug: bad input must give a positioned error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/sim/model.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  acumen::SourceFile file("fuzz.acm", std::string(reinterpret_cast<const char*>(data), size));
  acumen::Diagnostics diags;
  auto model = acumen::compile(file, diags);
  const std::string text = acumen::renderDiagnostics(file, diags.all());
  // An accepted model has no errors; a rejected one has at least one, each rendered.
  if (!model && diags.all().empty()) __builtin_trap();
  if (!diags.all().empty() && text.empty()) __builtin_trap();
  return 0;
}
