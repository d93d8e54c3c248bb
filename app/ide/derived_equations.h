// The systems the symbolic pass derives from `implicit` and `lagrange` (issue 14 item 6), as the
// live check saw them: plain data for the Derived equations pane, made on the checker's worker
// thread from the one pipeline's `check` (FrontEndOptions::collectDerived), printed by
// core/sym/present.h exactly as `acumen-cli derive` prints them. No second derivation.
#pragma once

#include <QString>
#include <QVector>

namespace acumen {
class SourceFile;
namespace sym {
struct DerivedSystem;
}
}  // namespace acumen

namespace acumen::ide {

class Utf8Index;

// Past this many operations written out (every occurrence of a shared subexpression counted)
// the pane does not typeset a system: it shows its size and offers the text form.
inline constexpr double kTypesetOperationLimit = 4000;
// Past this many operations even the text form (shared subexpressions named) is not printed.
inline constexpr double kTextOperationLimit = 400000;

struct DerivedInfo {
  QString className;
  bool lagrange = false;
  int line = 0;   // 1-based line of the statement
  int begin = 0;  // editor positions of the whole `lagrange` / `implicit` statement
  int end = 0;
  QString unknowns;           // "a''" or "t1'', t2''"
  double operations = 0;      // written out in full, as typeset
  double textOperations = 0;  // with shared subexpressions named, as in the text form
  // derive --latex (empty when operations > kTypesetOperationLimit): what the pane typesets
  // and "copy as LaTeX" copies.
  QString latex;
  // derive's Acumen listing, shared subexpressions named (empty past kTextOperationLimit):
  // "copy as Acumen" and the text form.
  QString acumen;
  bool typeset() const { return !latex.isEmpty(); }
};

DerivedInfo derivedInfo(const sym::DerivedSystem& d, const SourceFile& file,
                        const Utf8Index& index);

}  // namespace acumen::ide
