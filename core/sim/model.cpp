// The pipeline entry: parse -> symbolic pass -> resolve -> compile.
#include "core/sim/model.h"

#include "core/lang/parser.h"
#include "core/lang/resolve.h"
#include "core/sym/expand.h"

namespace acumen {

std::optional<CompiledModel> compile(const SourceFile& file, Diagnostics& diags,
                                     const CompileOptions& options) {
  ParseOptions po;
  po.ext = options.ext;
  po.strict2013 = options.strict2013;
  ParseResult parsed = parseProgram(file, diags, po);
  if (!parsed.ok() || diags.hasErrors()) return std::nullopt;
  if (!expandSymbolic(parsed.program, diags) || diags.hasErrors()) return std::nullopt;
  ResolvedProgram resolved;
  if (!resolve(parsed.program, diags, resolved)) return std::nullopt;
  return compileProgram(resolved, std::make_shared<const SourceFile>(file));
}

}  // namespace acumen
