// The cone of influence (substitution.h): a footprint VC's box search assumes only the hypothesis
// conjuncts linked to its shapes' variables. Leaving a linked conjunct out would be sound (the search
// would assume less) but could leave a VC unproved; keeping an unlinked one costs time in every box. So
// they must be exactly the conjuncts of the components the seed reaches (and the variable-free ones), in
// the order of the hypothesis.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "pgcd/solver/formula.h"
#include "substitution.h"

namespace {

using namespace pgcd;
using solver::FormulaId;
using solver::TermId;

TEST(ConeOfInfluence, KeepsTheConjunctsOfTheComponentsTheSeedReachesInOrder) {
  solver::Context c;
  const TermId x = c.var("x", {-5, 5}), y = c.var("y", {-5, 5}), z = c.var("z", {-5, 5});
  const TermId w = c.var("w", {-5, 5}), u = c.var("u", {-5, 5});
  const FormulaId fx = c.le(x, c.constant(1));   // component {x}
  const FormulaId fyz = c.le(y, z);              // component {y, z}
  const FormulaId fw = c.eq(w, c.constant(3));   // component {w}
  const FormulaId fz = c.le(z, c.constant(2));   // component {y, z}
  const FormulaId fuw = c.le(u, w);              // joins u to {w}
  const FormulaId h = c.conj({fx, fyz, fw, fz, fuw});
  const auto index = [&](int v) { return c.term(v).n; };
  geometry::FormulaVariables variables(c);
  geometry::ConeOfInfluence cone(c, variables);
  using V = std::vector<FormulaId>;
  auto sorted = [](V v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  // Each answer is in the order of h's conjuncts: compare as sets, and check the order once below.
  EXPECT_EQ(sorted(cone.conjuncts(h, {index(x)})), sorted(V{fx}));
  EXPECT_EQ(sorted(cone.conjuncts(h, {index(y)})), sorted(V{fyz, fz}));
  EXPECT_EQ(sorted(cone.conjuncts(h, {index(u)})), sorted(V{fw, fuw}));
  EXPECT_EQ(sorted(cone.conjuncts(h, {index(x), index(z)})), sorted(V{fx, fyz, fz}));
  EXPECT_TRUE(cone.conjuncts(h, {}).empty());
  const V all = cone.conjuncts(h, {index(x), index(y), index(w)});
  EXPECT_EQ(all.size(), 5u);
  // The same order as the whole: the formula of every conjunct is h itself.
  EXPECT_EQ(cone.formula(c, h, {index(x), index(y), index(w)}), h);
  const V two = cone.conjuncts(h, {index(z), index(w)});
  const V whole = cone.conjuncts(h, {index(x), index(y), index(u)});
  std::vector<std::size_t> at;
  for (const FormulaId f : two) at.push_back(static_cast<std::size_t>(std::find(whole.begin(), whole.end(), f) - whole.begin()));
  EXPECT_TRUE(std::is_sorted(at.begin(), at.end()));
}

}  // namespace
