// The --json report: exactly one JSON object (schema in json_report.cpp and the README).
#pragma once

#include <string>

#include "pgcd/checker/check_result.h"
#include "pgcd/frontend/diagnostics.h"

namespace pgcd::cli {

// The report of a finished check, as one line of JSON.
std::string json_report(const checker::CheckResult& r);

// The report when the inputs could not be checked (verdict "unknown", the diagnostics listed).
std::string json_input_error(const std::string& reason, const frontend::Diagnostics& diags);

}  // namespace pgcd::cli
