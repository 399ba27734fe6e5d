// The human-readable report of --deadlock.
#pragma once

#include <ostream>

#include "pgcd/checker/check_result.h"

namespace pgcd::cli {

void print_text_report(const checker::CheckResult& r, std::ostream& out);

}  // namespace pgcd::cli
