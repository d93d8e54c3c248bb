// The pipeline entry: source text -> CompiledModel, running parse -> symbolic pass (EXT,
// core/sym/expand.h) -> resolve -> compile. Every lexical, syntax and static error goes to
// `diags`; the model is returned only when there were none.
#pragma once

#include <memory>
#include <optional>

#include "core/eval/program.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

namespace acumen {

struct CompileOptions {
  bool ext = true;          // accept the EXT syntax (partial, ddt, implicit, lagrange)
  bool strict2013 = false;  // FIX-1 / FIX-2 warnings become errors
};

std::optional<CompiledModel> compile(const SourceFile& file, Diagnostics& diags,
                                     const CompileOptions& options = {});

}  // namespace acumen
