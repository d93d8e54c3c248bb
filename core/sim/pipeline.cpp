// The front-end pipeline facade (pipeline.h).
#include "core/sim/pipeline.h"

#include "core/lang/parser.h"
#include "core/lang/source_parser.h"
#include "core/sim/sweep.h"

namespace acumen {

CheckedProgram check(std::shared_ptr<const SourceFile> file, const FrontEndOptions& options) {
  CheckedProgram out;
  out.file = std::move(file);
  ParseOptions po;
  po.ext = options.ext;
  po.strict2013 = options.strict2013;
  ParseResult parsed = parseSource(*out.file, out.diags, po);
  out.program = std::move(parsed.program);
  out.parsed = parsed.ok() && !out.diags.hasErrors();
  if (!out.parsed) return out;
  sym::ExpandOptions eo;
  eo.share = options.shareSubexpressions;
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
  if (requested) {
    if (directive && id.empty())
      diags.warning(DiagKind::UnknownSemantics, directive->range,
                    why + " (ignored: the run uses " + requested->info().id + ")");
    return requested;
  }
  SourceRange at = directive ? directive->range : SourceRange{};
  if (id.empty()) {
    diags.error(DiagKind::UnknownSemantics, at, why);
    return nullptr;
  }
  const sim::Semantics* s = sim::registry().find(id);
  if (!s) diags.error(DiagKind::UnknownSemantics, at, "semantics " + id + " is not available");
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
