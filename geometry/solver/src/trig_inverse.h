// Sound inverse images of the trigonometric operators for the HC4-revise backward pass (internal).
// Contract: each function returns a superset of {x in X : f(x) in Z} (hulled), or empty when that set is
// empty. Pieces of the inverse image are *guessed* in plain double arithmetic (asin, acos, atan and k pi)
// and every cut is *certified* by the rigorous forward enclosure: a slice of X is removed only after
// f(slice) is shown to miss Z. A bad guess therefore costs tightness, never soundness.
#pragma once

#include "pgcd/solver/interval.h"

namespace pgcd::solver::detail {

Interval sin_preimage(const Interval& z, const Interval& x);
Interval cos_preimage(const Interval& z, const Interval& x);
Interval tan_preimage(const Interval& z, const Interval& x);

// atan2(y, x) in z: narrows y and x (sign rules and y = x tan(theta), x = y cot(theta) with rigorous
// enclosures, then certified shaving). Returns false when no point of the box maps into z.
bool atan2_preimage(const Interval& z, Interval& y, Interval& x);

}  // namespace pgcd::solver::detail
