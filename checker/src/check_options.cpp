#include "pgcd/checker/check_options.h"

#include <cmath>
#include <utility>

namespace pgcd::checker {

bool CheckOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (max_states == 0) return fail("the state limit must be at least 1");
  if (max_memory_mib == 0) return fail("the memory limit must be at least 1 MiB");
  if (max_memory_mib > (std::uint64_t{1} << 40)) return fail("the memory limit must be at most 2^40 MiB");
  if (!(time_limit_seconds >= 0) || !std::isfinite(time_limit_seconds))
    return fail("the time limit must be a finite number of seconds, not negative");
  if (progress && !(progress_interval_seconds > 0)) return fail("the progress interval must be positive");
  if (jobs < 1 || jobs > kMaxJobs) return fail("the number of threads must be between 1 and 256");
  return true;
}

namespace {
constexpr std::pair<CheckOptions::Store, const char*> kStoreNames[] = {{CheckOptions::Store::Auto, "auto"},
                                                                       {CheckOptions::Store::Flat, "flat"},
                                                                       {CheckOptions::Store::Codes, "codes"},
                                                                       {CheckOptions::Store::Tree, "tree"}};
}  // namespace

const char* CheckOptions::store_name(Store s) {
  for (const auto& [store, name] : kStoreNames)
    if (store == s) return name;
  return "auto";
}

std::optional<CheckOptions::Store> CheckOptions::store_named(std::string_view n) {
  for (const auto& [store, name] : kStoreNames)
    if (n == name) return store;
  return std::nullopt;
}

}  // namespace pgcd::checker
