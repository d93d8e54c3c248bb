// Diagnostics: model mistakes are returned as values, never thrown, and rendered like clang:
//   file:line:col: error: message
//     source line
//     ^~~~~
#pragma once

#include <string>
#include <vector>

#include "core/support/source.h"

namespace acumen {

enum class Severity { Note, Warning, Error };

// Stable identifiers of every diagnostic kind (Appendix B of the spec); tests check that each
// kind is exercised by some golden file. Add new kinds at the end of their group.
enum class DiagKind {
  // lexical
  IllegalCharacter,
  UnclosedString,
  UnclosedComment,
  IntegerTooLarge,
  InvalidUtf8,
  // syntax
  Expected,  // "X expected but Y found"
  NestingTooDeep,
  MissingSemicolonAccepted,  // warning (FIX-1)
  SumWithEqualsAccepted,     // warning (FIX-2)
  MixedDialects,             // DIALECT-2015 1.5
  Bad3DAttribute,            // DIALECT-2015 7.1: the named _3D attributes
  // static
  DuplicateClass,
  UndeclaredVariable,
  UndefinedClass,
  ContinuousTargetNotField,
  DiscreteTargetNotField,
  UnknownFunction,
  DuplicateDeclaration,
  MissingLowerDerivative,
  PrimesAfterClassName,
  NoMain,
  MainArity,
  CreateArity,
  SimulatorAssigned,  // warning (4.5)
  BadPlot,            // DIALECT-2015 5.2, FIX-25
  IncludeError,       // DIALECT-2015 1.4, FIX-17
  UnknownSemantics,   // #semantics (DIALECT-2015 1.4)
  NotSupported,       // a 2015 construct the chosen semantics cannot run (FIX-21, FIX-27, ...)
  ShadowedParameter,  // warning: a private/initially variable named like a parameter (issue 12)
  SemanticsRule,      // the static checks of Reference 2014/2015 (DIALECT-2015 2.1, 7.2)
  // symbolic (EXT, spec 14.3)
  CannotDifferentiate,
  DefinitionCycle,
  TimeDerivativeUnknown,
  NotLinear,
  UnknownsEquationsMismatch,
  ExpansionTooLarge,
  BadCoordinate,
  // run time
  Runtime,
  // _3D
  Scene,
  Other,
};

struct DiagNote {
  SourceRange range;
  std::string message;
};

struct Diagnostic {
  Severity severity = Severity::Error;
  DiagKind kind = DiagKind::Other;
  SourceRange range;
  std::string message;
  std::vector<DiagNote> notes;
};

class Diagnostics {
 public:
  void error(DiagKind kind, SourceRange range, std::string message);
  void warning(DiagKind kind, SourceRange range, std::string message);
  void add(Diagnostic d) { list_.push_back(std::move(d)); }

  bool hasErrors() const;
  size_t errorCount() const;
  const std::vector<Diagnostic>& all() const { return list_; }
  std::vector<Diagnostic>& all() { return list_; }
  void clear() { list_.clear(); }

 private:
  std::vector<Diagnostic> list_;
};

// The enumerator's name ("IllegalCharacter"), for golden files and tests.
const char* diagKindName(DiagKind kind);

// file:line:col: error: message, then the source line and a caret/tilde under the range.
std::string renderDiagnostic(const SourceFile& file, const Diagnostic& d);
std::string renderDiagnostics(const SourceFile& file, const std::vector<Diagnostic>& ds);

}  // namespace acumen
