// The reports of `pgcd-mc --collisions`: one line per VC (verdict, time, id, title), the witness and the
// argument of every VC that is not proved, and a summary; or the same as one JSON object.
#pragma once

#include <ostream>
#include <string>

#include "pgcd/checker/check_result.h"
#include "pgcd/geometry/collisions.h"

namespace pgcd::cli {

void print_collisions_text(const checker::CheckResult& communication, const geometry::CollisionReport& report,
                           std::ostream& out);

std::string collisions_json(const checker::CheckResult& communication, const geometry::CollisionReport& report);

}  // namespace pgcd::cli
