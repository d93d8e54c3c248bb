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

// The blocks of a derived system: for `subject to`, A = [[M, J^T], [J, 0]] and the right
// side [f; gamma] are shown as M, J, f and gamma (the J^T block is J transposed).
struct Blocks {
  size_t N = 0, n = 0, m = 0;  // all unknowns, coordinates, constraints
  explicit Blocks(const DerivedSystem& d)
      : N(d.unknowns.size()),
        n(d.unknowns.size() - d.constraints.size()),
        m(d.constraints.size()) {}
  // Rows [r0, r1) and columns [c0, c1) of the row-major N*N strings.
  std::vector<std::vector<std::string>> sub(const std::vector<std::string>& a, size_t r0, size_t r1,
                                            size_t c0, size_t c1) const {
    std::vector<std::vector<std::string>> out;
    for (size_t i = r0; i < r1; ++i) {
      out.emplace_back(a.begin() + static_cast<long>(i * N + c0),
                       a.begin() + static_cast<long>(i * N + c1));
    }
    return out;
  }
};

SystemText present(const DerivedSystem& d, const PresentOptions& options);

// One node, written out in full.
std::string formatNode(const Graph& g, NodeId n, Notation notation);

// Operations a reader meets in what present() prints with these options: every occurrence of
// a shared node counted, a definition that options.share names counted once. Known before
// printing, in time linear in the graph, so a derive whose written-out form is huge can be
// shown by its size instead (the IDE's Derived equations pane).
double printedOperations(const DerivedSystem& d, const PresentOptions& options);

// What `acumen-cli derive` prints for one system: a comment naming the class, `where`
// ("file:line:col") and the kind of system, then M and f (with `subject to` also c, J and
// gamma) and the solved unknowns, in Acumen notation (definitions first, statements ending in
// `;`) or, with Notation::Latex, one amsmath align* environment (pmatrix). The IDE's "copy as
// Acumen" and "copy as LaTeX" copy exactly this.
std::string listing(const DerivedSystem& d, const std::string& where,
                    const PresentOptions& options);

// A name in LaTeX: Greek names as letters (theta1 -> \theta_{1}), trailing digits or `_x`
// as subscripts, primes as dots (t1'' -> \ddot{t}_{1}), other long names upright.
std::string latexName(const Name& name, int index = -1);

}  // namespace acumen::sym
