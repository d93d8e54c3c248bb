// The pipeline entry: parse -> symbolic pass -> resolve -> compile.
#include "core/sim/model.h"

#include "core/lang/parser.h"
#include "core/lang/resolve.h"
#if __has_include("core/sym/expand.h")
#include "core/sym/expand.h"
#define ACUMEN_HAVE_SYMBOLIC 1
#endif

namespace acumen {

std::optional<CompiledModel> compile(const SourceFile& file, Diagnostics& diags,
                                     const CompileOptions& options) {
  ParseOptions po;
  po.ext = options.ext;
  po.strict2013 = options.strict2013;
  ParseResult parsed = parseProgram(file, diags, po);
  if (!parsed.ok() || diags.hasErrors()) return std::nullopt;
#ifdef ACUMEN_HAVE_SYMBOLIC
  if (!expandSymbolic(parsed.program, diags) || diags.hasErrors()) return std::nullopt;
#endif
  ResolvedProgram resolved;
  if (!resolve(parsed.program, diags, resolved)) return std::nullopt;
  return compileProgram(resolved, std::make_shared<const SourceFile>(file));
}

}  // namespace acumen
