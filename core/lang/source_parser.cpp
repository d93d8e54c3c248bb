// The parse step of the pipeline: one entry point for every dialect (source_parser.h).
#include "core/lang/source_parser.h"

namespace acumen {

ParseResult parseSource(const SourceFile& file, Diagnostics& diags, const ParseOptions& opts) {
  return parseProgram(file, diags, opts);
}

}  // namespace acumen
