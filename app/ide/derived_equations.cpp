// DerivedSystem -> DerivedInfo: sizes first (printedOperations is linear in the graph), the
// listings only where their size allows, so a huge derive never hangs the checker.
#include "core/support/source.h"
#include "core/sym/expand.h"
#include "core/sym/present.h"

#include "app/ide/derived_equations.h"
#include "app/ide/text_positions.h"

namespace acumen::ide {

DerivedInfo derivedInfo(const sym::DerivedSystem& d, const SourceFile& file,
                        const Utf8Index& index) {
  DerivedInfo out;
  out.className = QString::fromStdString(d.className);
  out.lagrange = d.lagrange;
  LineCol lc = file.lineCol(d.range.begin);
  out.line = static_cast<int>(lc.line);
  out.begin = index.toChar(d.range.begin);
  out.end = index.toChar(d.range.end);
  for (size_t j = 0; j < d.unknowns.size(); ++j)
    out.unknowns +=
        (j ? QStringLiteral(", ") : QString()) + QString::fromStdString(d.unknowns[j].str());
  std::string where = file.name() + ":" + std::to_string(lc.line) + ":" + std::to_string(lc.column);

  // As derive --latex: written out in full (a formula is read whole).
  sym::PresentOptions tex;
  tex.notation = sym::Notation::Latex;
  tex.share = false;
  out.operations = sym::printedOperations(d, tex);
  if (out.operations <= kTypesetOperationLimit)
    out.latex = QString::fromStdString(sym::listing(d, where, tex));

  // As derive: shared subexpressions named.
  sym::PresentOptions text;
  out.textOperations = sym::printedOperations(d, text);
  if (out.textOperations <= kTextOperationLimit)
    out.acumen = QString::fromStdString(sym::listing(d, where, text));
  return out;
}

}  // namespace acumen::ide
