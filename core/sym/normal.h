// Canonical simplification of a DAG node (issue 15): the node is brought into a normal form
// (a sum of terms, each a coefficient times a product of atoms with integer exponents; sums
// and products are sorted multisets), reduced there, and rebuilt in a factored, canonical
// shape:
//  * constants fold, like terms and like factors are collected (x - -x -> 2*x, x*x -> x^2),
//    products of powers merge (x^2*x^-1 -> x), common factors of a quotient cancel
//    (l*m*g*sin(a)/(m*l^2) -> g*sin(a)/l), an identically zero expression becomes 0;
//  * the Pythagorean identities sin^2 + cos^2 = 1 and cosh^2 - sinh^2 = 1 are applied where
//    they shorten the sum (each angle is tried both ways, the form with fewer terms wins);
//  * odd and even functions take the argument whose first term is positive
//    (sin(t2 - t1) -> -sin(t1 - t2), cos(t2 - t1) -> cos(t1 - t2));
//  * the rebuilt sum pulls out the content of its terms (l1*m1 + l1*m2 -> l1*(m1 + m2)) and
//    then factors greedily, atom by atom (a multivariate Horner scheme), so it is short to
//    read and to evaluate.
// Atoms are symbols, locals, Ext nodes, functions of simplified arguments, non-integer powers
// and irreducible sums in a denominator. Equal expressions give the same node (the rebuilt
// graph is hash-consed and its order depends only on the expression), so they print equally.
//
// Exactness: the result denotes the same real number; its floating-point value may differ in
// the last bits from the unsimplified form (coefficients are collected in double precision).
// Expansion has a term budget; beyond it the node is returned unchanged.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "core/sym/expr.h"

namespace acumen::sym {

class Simplifier {
 public:
  explicit Simplifier(Graph& g, size_t maxTerms = 4000);
  ~Simplifier();
  Simplifier(const Simplifier&) = delete;
  Simplifier& operator=(const Simplifier&) = delete;

  NodeId simplify(NodeId root);
  SymVal simplify(const SymVal& v);

 private:
  struct Impl;
  Impl* impl_;
};

// Arithmetic operations and function calls needed to evaluate `roots`, each shared node once
// (what the engine computes when shared nodes are bound by `let`). Leaves cost nothing.
size_t operationCount(const Graph& g, const std::vector<NodeId>& roots);

}  // namespace acumen::sym
