// Shared helpers for the engine tests: compile a model from text, run it, read fields.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>

#include "core/sim/engine.h"
#include "core/sim/pipeline.h"
#include "core/sim/simulation.h"
#include "core/sim/trace.h"

namespace acumen::testing {

struct Run {
  std::unique_ptr<SourceFile> file;
  Diagnostics diags;
  std::optional<CompiledModel> model;
  std::unique_ptr<sim::Simulation> sim;
  sim::Trace trace;
  sim::RunStatus status = sim::RunStatus::Running;

  // The store index of the object with this id (#0.1), or kNoObject.
  uint32_t object(const std::string& id) const {
    const Store& st = sim->state().store();
    for (uint32_t i = 0; i < st.objects.size(); ++i)
      if (st.objects[i].alive && st.idText(i) == id) return i;
    return kNoObject;
  }
  Value field(const std::string& id, const std::string& name) const {
    uint32_t o = object(id);
    EXPECT_NE(o, kNoObject) << id;
    if (o == kNoObject) return Value();
    const Store& st = sim->state().store();
    const ClassInfo& c = model->classes[static_cast<size_t>(st.objects[o].cls)];
    for (size_t k = 0; k < c.fields.size(); ++k)
      if (c.fields[k].str() == name) return st.slot(o, static_cast<int32_t>(k));
    ADD_FAILURE() << "no field " << name << " in " << id;
    return Value();
  }
  double num(const std::string& id, const std::string& name) const {
    return field(id, name).asDouble();
  }
  double time() const { return sim->state().time(); }
  std::string errorText() const { return sim->error() ? sim->error()->message : std::string(); }
  std::string diagText() const { return renderDiagnostics(*file, diags.all()); }
};

inline std::unique_ptr<Run> compileOnly(const std::string& text) {
  auto r = std::make_unique<Run>();
  r->file = std::make_unique<SourceFile>("test.acm", text);
  r->model = compile(*r->file, r->diags);
  return r;
}

inline std::unique_ptr<Run> start(const std::string& text,
                                  const std::string& semantics = "traditional",
                                  sim::SimulationOptions opts = {}) {
  auto r = compileOnly(text);
  if (!r->model) {
    ADD_FAILURE() << "compile failed:\n" << r->diagText();
    return r;
  }
  const sim::Semantics* s = sim::registry().find(semantics);
  EXPECT_NE(s, nullptr);
  r->sim = std::make_unique<sim::Simulation>(*r->model, *s, opts);
  r->sim->addListener(&r->trace);
  return r;
}

inline std::unique_ptr<Run> run(const std::string& text,
                                const std::string& semantics = "traditional",
                                sim::SimulationOptions opts = {}) {
  auto r = start(text, semantics, opts);
  if (r->sim) r->status = r->sim->run();
  return r;
}

// Bit-exact comparison that prints both values with all digits.
inline void expectBits(double actual, double expected, const char* what) {
  EXPECT_EQ(actual, expected) << what << ": " << formatDouble(actual) << " vs "
                              << formatDouble(expected);
}

}  // namespace acumen::testing
