// The core headers come before any Qt header: Qt's `slots` macro would otherwise rewrite
// Store::slots (core/eval/store.h, reached through the pipeline's header).
#include "core/lang/lexer.h"
#include "core/lang/token.h"
#include "core/sim/pipeline.h"
#include "core/sim/semantics.h"
#include "core/support/source.h"

#include "app/ide/limits_dialog.h"
#include "app/ide/model_checker.h"
#include "app/ide/text_positions.h"

namespace acumen::ide {

QStringList completionWords() {
  QStringList words;
  for (int k = static_cast<int>(Tok::KwClass); k <= static_cast<int>(Tok::KwForces); ++k)
    if (const char* s = tokenSpelling(static_cast<Tok>(k))) words << QString::fromUtf8(s);
  // The built-in names the core lexer classifies (spec 6, 10); the candidates come from the
  // spec's tables and the lexer decides which of them are built in.
  static const char* const kCandidates[] = {
      "sin",       "cos",       "tan",     "asin",    "acos",     "atan",      "atan2",
      "exp",       "log",       "log10",   "sqrt",    "abs",      "floor",     "ceil",
      "round",     "signum",    "min",     "max",     "norm",     "dot",       "cross",
      "length",    "not",       "xor",     "format",  "pi",       "red",       "green",
      "blue",      "white",     "black",   "yellow",  "cyan",     "magenta",   "rint",
      "toRadians", "toDegrees", "self",    "parent",  "children", "className", "Main",
      "simulator", "_3D",       "_3DView", "partial", "ddt",      "dif",       "transpose",
      "inv",       "trans",     "det",     "cbrt",    "sum",      "rand",      "seed",
      "tanh",      "sinh",      "cosh"};
  for (const char* c : kCandidates)
    if (classifyName(c) != NameClass::Plain) words << QString::fromUtf8(c);
  words << QStringLiteral("Main") << QStringLiteral("simulator");
  for (const char* p : {"time", "timeStep", "endTime", "startTime", "resultType", "className"})
    words << QStringLiteral("simulator.") + QString::fromUtf8(p);
  words.removeDuplicates();
  return words;
}

CheckResult checkModel(const QString& text, const QString& fileName) {
  CheckResult out;
  QByteArray utf8 = text.toUtf8();
  // The same front end as `acumen-cli check` and a run: parse, symbolic pass, resolve, with
  // the nesting and expansion limits of Model > Limits... (as a run has them).
  FrontEndOptions options;
  sim::RunLimits unusedRunLimits;
  applyLimitSettings(options, unusedRunLimits);
  options.collectDerived = true;  // the Derived equations pane shows what this check derived
  CheckedProgram checked =
      check(std::make_shared<const SourceFile>(
                fileName.isEmpty() ? std::string("[Untitled]") : fileName.toStdString(),
                std::string(utf8.constData(), static_cast<size_t>(utf8.size()))),
            options);
  const SourceFile& file = *checked.file;
  Utf8Index index(text, utf8);
  for (const Diagnostic& d : checked.diags.all()) {
    if (d.severity == Severity::Note) continue;
    bool error = d.severity == Severity::Error;
    out.diagnostics.push_back({index.toChar(d.range.begin), index.toChar(d.range.end), error,
                               QString::fromStdString(d.message)});
    out.rendered << QString::fromStdString(renderDiagnostic(file, d));
    (error ? out.errors : out.warnings)++;
  }
  Diagnostics choiceDiags;  // a bad #semantics line is reported when a run chooses
  if (const sim::Semantics* s = chooseSemantics(checked, nullptr, choiceDiags)) {
    out.fileSemanticsId = QString::fromStdString(s->info().id);
    out.fileSemanticsName = QString::fromStdString(s->info().displayName);
  }
  out.ok = checked.ok();
  for (const sym::DerivedSystem& d : checked.derived)
    out.derived.push_back(derivedInfo(d, file, index));
  for (const ClassDecl& c : checked.program.classes) {
    ClassInfo info;
    info.name = QString::fromStdString(c.name);
    info.begin = index.toChar(c.range.begin);
    info.end = index.toChar(c.range.end);
    for (const Param& p : c.params) info.fields << QString::fromStdString(p.name.str());
    for (const PrivateInit& p : c.privates) info.fields << QString::fromStdString(p.name.str());
    out.classes.push_back(std::move(info));
  }
  return out;
}

QStringList fieldsAt(const QVector<ClassInfo>& classes, int position) {
  for (const ClassInfo& c : classes)
    if (position >= c.begin && position <= c.end) return c.fields;
  return {};
}

}  // namespace acumen::ide
