// The front-end pipeline facade (pipeline.h).
#include "core/sim/pipeline.h"

#include "core/lang/parser.h"
#include "core/lang/source_parser.h"
#include "core/sim/sweep.h"

namespace acumen {

namespace {

// A `#semantics` directive this tool cannot run is shown where it is written by every check
// (`acumen-cli check`, the IDE's live checker) as a warning: only a run that would use it fails,
// and chooseSemantics then turns this warning into that error.
void warnUnknownSemantics(const SourceFile& file, Diagnostics& diags) {
  FileHeader header = readFileHeader(file);
  std::string why;
  const Directive* directive = nullptr;
  std::string id = defaultSemanticsId(header, &why, &directive);
  if (!directive) return;
  if (id.empty()) {
    diags.warning(DiagKind::UnknownSemantics, directive->range,
                  why + " (a run needs a semantics chosen by --semantics or the Semantics menu)");
  } else if (!sim::registry().find(id)) {
    diags.warning(DiagKind::UnknownSemantics, directive->range,
                  "semantics " + id +
                      " is not available (a run needs a semantics chosen by --semantics or the "
                      "Semantics menu)");
  }
}

// The warning of warnUnknownSemantics at `at`, if check() gave one.
Diagnostic* unknownSemanticsWarning(Diagnostics& diags, SourceRange at) {
  for (Diagnostic& d : diags.all()) {
    if (d.kind == DiagKind::UnknownSemantics && d.severity == Severity::Warning && d.range == at)
      return &d;
  }
  return nullptr;
}

}  // namespace

CheckedProgram check(std::shared_ptr<const SourceFile> file, const FrontEndOptions& options) {
  CheckedProgram out;
  out.file = std::move(file);
  ParseOptions po;
  po.ext = options.ext;
  po.strict2013 = options.strict2013;
  po.maxDepth = options.maxNestingDepth;
  ParseResult parsed = parseSource(*out.file, out.diags, po);
  out.program = std::move(parsed.program);
  warnUnknownSemantics(*out.file, out.diags);
  out.parsed = parsed.ok() && !out.diags.hasErrors();
  if (!out.parsed) return out;
  out.notation2016 = sym::firstNotation2016(out.program);
  sym::ExpandOptions eo;
  eo.share = options.shareSubexpressions;
  eo.maxNodes = options.maxExpansionNodes;
  if (options.collectDerived) eo.derived = &out.derived;
  out.expanded = sym::expandSymbolic(out.program, out.diags, eo) && !out.diags.hasErrors();
  if (!out.expanded) return out;
  resolve(out.program, out.diags, out.resolved);
  return out;
}

CheckedProgram check(const SourceFile& file, const FrontEndOptions& options) {
  return check(std::make_shared<const SourceFile>(file), options);
}

std::string CheckedProgram::rendered() const {
  return renderDiagnostics(*file, diags.all());
}

std::optional<CompiledModel> compile(const CheckedProgram& checked) {
  if (!checked.ok()) return std::nullopt;
  return compileProgram(checked.resolved, checked.file);
}

std::optional<CompiledModel> compile(const SourceFile& file, Diagnostics& diags,
                                     const FrontEndOptions& options) {
  CheckedProgram checked = check(file, options);
  std::optional<CompiledModel> model = compile(checked);
  for (Diagnostic& d : checked.diags.all()) diags.add(std::move(d));
  return model;
}

const sim::Semantics* chooseSemantics(const CheckedProgram& checked,
                                      const sim::Semantics* requested, Diagnostics& diags) {
  FileHeader header = readFileHeader(*checked.file);
  std::string why;
  const Directive* directive = nullptr;
  std::string id = defaultSemanticsId(header, &why, &directive);
  SourceRange at = directive ? directive->range : SourceRange{};
  Diagnostic* warned = directive ? unknownSemanticsWarning(diags, at) : nullptr;
  if (requested) {
    if (directive && id.empty()) {
      std::string msg = why + " (ignored: the run uses " + requested->info().id + ")";
      if (warned)
        warned->message = msg;
      else
        diags.warning(DiagKind::UnknownSemantics, directive->range, msg);
    } else if (warned) {
      warned->message = "semantics " + id + " is not available (ignored: the run uses " +
                        requested->info().id + ")";
    }
    return requested;
  }
  // The run would use the directive: the warning of check() becomes the error.
  auto fail = [&](std::string msg) {
    if (warned) {
      warned->severity = Severity::Error;
      warned->message = std::move(msg);
    } else {
      diags.error(DiagKind::UnknownSemantics, at, std::move(msg));
    }
  };
  if (id.empty()) {
    fail(why);
    return nullptr;
  }
  const sim::Semantics* s = sim::registry().find(id);
  if (!s) fail("semantics " + id + " is not available");
  return s;
}

const sim::Semantics& chooseSemantics(const CompiledModel& model, const sim::Semantics* requested) {
  if (requested) return *requested;
  const sim::Semantics* s = nullptr;
  if (model.source) {
    FileHeader header = readFileHeader(*model.source);
    std::string id = defaultSemanticsId(header);
    if (id.empty()) id = header.dialect == Dialect::Acumen2015 ? "reference-2015" : "traditional";
    s = sim::registry().find(id);
  }
  return s ? *s : sim::registry().defaultSemantics();
}

std::string LoadedModel::rendered() const {
  return renderDiagnostics(*file, diags.all());
}

LoadedModel load(std::shared_ptr<const SourceFile> file, const RunRequest& request) {
  CheckedProgram checked = check(std::move(file), request.frontEnd);
  LoadedModel out;
  out.file = checked.file;
  std::optional<CompiledModel> model = compile(checked);
  const sim::Semantics* semantics =
      model ? chooseSemantics(checked, request.semantics, checked.diags) : nullptr;
  if (semantics && semantics->referenceRules() &&
      !checkReferenceRules(checked.program, checked.diags))
    semantics = nullptr;
  if (semantics && !semantics->runs2015Only() &&
      !checkReference2015Only(checked.program, checked.diags))
    semantics = nullptr;
  if (semantics && semantics->symbolicDifWithoutBta() && checked.notation2016)  // FIX-20
    checked.diags.warning(
        DiagKind::SemanticsRule, *checked.notation2016,
        "under " + semantics->info().displayName +
            " the real Acumen refuses the 2016 derivative notation and undirected equations "
            "('Support for "
            "symbolic differentiation needs to be enabled'); this tool solves them with its "
            "symbolic pass, as Reference 2015 would (FIX-20)");
  out.diags = std::move(checked.diags);
  if (!model) return out;
  out.model = std::make_unique<const CompiledModel>(std::move(*model));
  if (!semantics) return out;
  sim::SimulationOptions options = request.simulation;
  if (!request.initialValues.empty()) {
    std::vector<InitOverride> overrides;
    if (!sim::overridesFor(*out.model, request.initialValues, overrides, out.requestError))
      return out;
    options.initOverrides.insert(options.initOverrides.end(), overrides.begin(), overrides.end());
  }
  out.simulation = std::make_unique<sim::Simulation>(*out.model, *semantics, std::move(options));
  return out;
}

LoadedModel load(const SourceFile& file, const RunRequest& request) {
  return load(std::make_shared<const SourceFile>(file), request);
}

}  // namespace acumen
