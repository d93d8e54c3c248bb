// Re-checking the editor text with the core front end (core/sim/pipeline.h: parse, symbolic
// pass, resolve, as `acumen-cli check` does) for the underlines, gutter marks and completion.
// Runs off the GUI thread; the result is plain data.
#pragma once

#include <QString>
#include <QStringList>
#include <QVector>

#include "app/ide/code_editor.h"
#include "app/ide/derived_equations.h"

namespace acumen::ide {

struct ClassInfo {
  QString name;
  int begin = 0;  // editor positions of the whole class
  int end = 0;
  QStringList fields;  // with primes: x, x', x''
};

struct CheckResult {
  QVector<EditorDiagnostic> diagnostics;  // editor positions
  QStringList rendered;                   // clang-style text per diagnostic, same order
  QVector<ClassInfo> classes;
  int errors = 0;
  int warnings = 0;
  // The semantics a run chooses when the menu leaves it to the file (pipeline.h's
  // chooseSemantics: its #semantics line, else the dialect's default); empty when none.
  QString fileSemanticsId;
  QString fileSemanticsName;
  // The systems derived from implicit/lagrange (the Derived equations pane); only a check
  // without errors derives (`ok`).
  QVector<DerivedInfo> derived;
  bool ok = false;
};

// Thread-safe: no state.
CheckResult checkModel(const QString& text, const QString& fileName);

// Keywords and built-in names, for completion (spec 11.3).
QStringList completionWords();
// The fields of the class around `position`, from the last check.
QStringList fieldsAt(const QVector<ClassInfo>& classes, int position);

}  // namespace acumen::ide
