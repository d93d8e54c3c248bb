// THE front-end pipeline: the one way every caller (CLI commands, the IDE's live checker and
// its runs, tests, benches, sweeps) turns a source file into diagnostics, a compiled model
// or a ready simulation. No caller assembles the stages itself.
//
//   check   SourceFile -> parse (parseSource: the file's dialect, `#include`)
//                      -> symbolic pass (EXT, core/sym/expand.h) -> resolve (spec 4)
//   compile check -> compileProgram -> CompiledModel
//   load    compile -> the semantics chosen (chooseSemantics) -> its static checks
//           (Reference 2014/2015: checkReferenceRules) -> sim::Simulation (engine options)
//
// Each stage runs only on a complete product of the one before: after a lexical or syntax
// error neither the symbolic pass nor the resolver runs (they would report follow-on
// errors), and the resolver does not run after a symbolic error. Model mistakes are returned
// as diagnostics, never thrown.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/eval/program.h"
#include "core/lang/ast.h"
#include "core/lang/resolve.h"
#include "core/sim/semantics.h"
#include "core/sim/simulation.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"
#include "core/sym/expand.h"

namespace acumen {

struct FrontEndOptions {
  bool ext = true;                  // accept the EXT syntax (partial, ddt, implicit, lagrange)
  bool strict2013 = false;          // FIX-1 / FIX-2 warnings become errors
  bool shareSubexpressions = true;  // the symbolic pass binds shared subexpressions by let
  bool collectDerived = false;      // keep the systems derived from implicit/lagrange
  // The front end's limits (core/README.md "Limits"; CLI --max-nesting-depth and
  // --max-expansion-nodes of check and run).
  unsigned maxNestingDepth = 1000;    // ParseOptions::maxDepth
  size_t maxExpansionNodes = 100000;  // sym::ExpandOptions::maxNodes, per class
};
using CompileOptions = FrontEndOptions;

// What `check` produces: every diagnostic of the front end and each stage's product.
// Move-only; `resolved` points into `program`, whose classes do not move with it.
struct CheckedProgram {
  std::shared_ptr<const SourceFile> file;
  Diagnostics diags;
  Program program;                          // after the symbolic pass; partial after syntax errors
  ResolvedProgram resolved;                 // complete only when ok()
  std::vector<sym::DerivedSystem> derived;  // with FrontEndOptions::collectDerived
  bool parsed = false;                      // no lexical or syntax error: the later stages ran
  bool expanded = false;                    // the symbolic pass succeeded: the resolver ran
  // Where the 2016 derivative notation or an undirected equation is first written (FIX-20).
  std::optional<SourceRange> notation2016;

  bool ok() const { return parsed && expanded && !diags.hasErrors(); }
  // Every diagnostic, clang-style (file:line:col: error: ..., source line, caret).
  std::string rendered() const;
};

CheckedProgram check(std::shared_ptr<const SourceFile> file, const FrontEndOptions& options = {});
CheckedProgram check(const SourceFile& file, const FrontEndOptions& options = {});

// The compiled model of a checked program; nullopt when it has errors.
std::optional<CompiledModel> compile(const CheckedProgram& checked);
// check + compile; the diagnostics (warnings too) are appended to `diags`.
std::optional<CompiledModel> compile(const SourceFile& file, Diagnostics& diags,
                                     const FrontEndOptions& options = {});

// The semantics a run uses (DIALECT-2015 1.4, FIX-19): the one asked for (the command line,
// the Semantics menu) when not null; else the file's `#semantics` directive; else the default
// of the file's dialect (`traditional` for 2013 files, `reference-2015` for 2015 files).
// A directive naming a semantics this tool does not have is an error at the directive only
// when it would choose (null is returned); an explicit choice overrides it with a warning.
const sim::Semantics* chooseSemantics(const CheckedProgram& checked,
                                      const sim::Semantics* requested, Diagnostics& diags);
// The same choice for a compiled model (its source file's header), for callers that have no
// diagnostics to add to: a directive naming an unavailable semantics falls back to the
// dialect's default (the error was reported when the model was loaded).
const sim::Semantics& chooseSemantics(const CompiledModel& model, const sim::Semantics* requested);

struct RunRequest {
  FrontEndOptions frontEnd;
  const sim::Semantics* semantics = nullptr;  // null: chooseSemantics decides
  sim::SimulationOptions simulation;          // end time, limits, engine switches
  // NAME=VALUE: values the initial store takes instead of the model's (`run --set`, a run of
  // a sweep opened again; names and values as for `sweep --set`, one value each: sweep.h).
  std::vector<std::string> initialValues;
};

// A model ready to run. The simulation refers to the model, so both live here together.
struct LoadedModel {
  std::shared_ptr<const SourceFile> file;
  Diagnostics diags;  // of the front end (warnings when it loaded)
  std::unique_ptr<const CompiledModel> model;
  std::unique_ptr<sim::Simulation> simulation;  // null when the model has errors
  // Why RunRequest::initialValues could not be applied (the model itself compiled); the
  // simulation is then null. Empty otherwise.
  std::string requestError;

  explicit operator bool() const { return simulation != nullptr; }
  std::string rendered() const;
};

LoadedModel load(std::shared_ptr<const SourceFile> file, const RunRequest& request = {});
LoadedModel load(const SourceFile& file, const RunRequest& request = {});

}  // namespace acumen
