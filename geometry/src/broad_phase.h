// The broad phase of the collision VCs, as collision libraries bound each body once before they pair
// bodies: per hypothesis and footprint, the bounding box of the footprint's outer enclosure over every
// state that the hypothesis admits, computed once and shared by every VC of the combination that pairs
// this footprint with another. Two boxes apart prove the pair disjoint without a box search.
//
// Why it is sound: the bounds are taken over the domain contracted by the hypothesis conjuncts linked to
// the footprint's variables (ConeOfInfluence), a superset of the states of the whole hypothesis, and the
// outer enclosure holds the footprint at every one of them (enclosure.h). Closed boxes strictly apart
// along an axis share no point, so neither do the footprints, at any state of the VC.
#pragma once

#include <array>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "pgcd/geometry/convex_piece.h"
#include "pgcd/geometry/enclosure.h"
#include "pgcd/geometry/symbolic.h"
#include "substitution.h"

namespace pgcd::geometry {

using Bounds3 = std::array<Point3, 2>;  // {lo, hi}

class BroadPhase {
 public:
  // What bounds() needs for one footprint under one hypothesis; one per pair (hypothesis, shape term for
  // term), so the same request means the same bounds.
  struct Request {
    solver::FormulaId linked = -1;
    std::vector<int> variables;  // what the linked conjuncts and the shape read
  };
  // The request for `shape` (which reads `shape_vars`) under `hypothesis`, built once per (hypothesis, shape term for term) (the VCs of
  // a combination pair each footprint with every other) and valid as long as this object. Call it before
  // the parallel part, from one thread: it builds formulas.
  const Request* request(solver::Context& ctx, ConeOfInfluence& cone, FormulaVariables& variables,
                         solver::FormulaId hypothesis, const SymShape& shape, const std::vector<int>& shape_vars);

  // The footprint's bounds under the request's hypothesis, computed once per request (safe from several
  // threads). nullopt: nothing to say (an enclosure failed, or no state: the VC's own search decides).
  std::optional<Bounds3> bounds(const solver::Context& ctx, const Request& request, const SymShape& shape,
                                const EnclosureOptions& options, const solver::Options& contract_options) const;

 private:
  std::unordered_map<std::string, Request> requests_;  // node-based: the pointers request() gives stay valid
  mutable std::mutex mutex_;
  mutable std::unordered_map<const Request*, std::optional<Bounds3>> cache_;
};

// Whether two closed boxes are strictly apart along some axis.
bool apart(const Bounds3& a, const Bounds3& b);

}  // namespace pgcd::geometry
