// Reading one source file: THE parse step of the pipeline (core/sim/pipeline.h calls it, and
// nothing else should call a dialect's parser directly to build a program).
//
// Today every file is read by the 2013 parser (parser.h). This is where a file's dialect is
// decided — the 2014/2015 `model ... initially ... always` parser desugars to the same
// Program — and where `#include` directives of the file are expanded, so that every caller
// (CLI, IDE, tests, benches) reads either dialect without knowing about it.
#pragma once

#include "core/lang/ast.h"
#include "core/lang/parser.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

namespace acumen {

// Lexes and parses a whole file in its dialect. Diagnostics are appended to `diags`; the
// program holds every class that could be parsed (possibly partial after errors).
ParseResult parseSource(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts = {});

}  // namespace acumen
