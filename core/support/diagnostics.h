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
