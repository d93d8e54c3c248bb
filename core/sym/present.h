// Derived systems as text a student can read (issue 15): Acumen notation with spaces around
// + and - only (`l1^2*(m1 + m2)`), or LaTeX (`\frac`, `\sin^{2}(x)`, Greek names as Greek
// letters, primes as dots). Used by `acumen-cli derive` and meant for the IDE's formula view,
// which then only lays the strings out.
#pragma once

#include <string>
#include <vector>

#include "core/sym/expand.h"
#include "core/sym/expr.h"

namespace acumen::sym {

enum class Notation { Acumen, Latex };

struct PresentOptions {
  Notation notation = Notation::Acumen;
  // Name subexpressions that occur more than once in the printed parts, where that saves
  // at least two operations and the subexpression has at least two (`cos_t1_t2 = cos(t1 - t2)`).
  bool share = true;
  bool matrix = true;  // the mass matrix and the forcing vector
  bool solved = true;  // the solved unknowns (when the system has them)
};

struct Definition {
  std::string name;
  std::string text;
};

struct SystemText {
  std::vector<std::string> unknowns;       // u_1 .. u_n in the notation
  std::vector<Definition> definitions;     // each uses only earlier ones
  std::vector<std::string> mass, forcing;  // n*n row-major, n (empty unless options.matrix)
  std::vector<std::string> accel;          // n, empty unless options.solved and solvable
  std::vector<std::string> constraints;    // c_k of `subject to` (with options.matrix)
};

SystemText present(const DerivedSystem& d, const PresentOptions& options);

// One node, written out in full.
std::string formatNode(const Graph& g, NodeId n, Notation notation);

// A name in LaTeX: Greek names as letters (theta1 -> \theta_{1}), trailing digits or `_x`
// as subscripts, primes as dots (t1'' -> \ddot{t}_{1}), other long names upright.
std::string latexName(const Name& name, int index = -1);

}  // namespace acumen::sym
