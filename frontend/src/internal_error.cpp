#include "pgcd/frontend/internal_error.h"

#include <filesystem>

namespace pgcd {

void internal_error(const std::string& what, const char* file, int line) {
  throw InternalError(what + " (" + std::filesystem::path(file).filename().string() + ":" + std::to_string(line) + ")");
}

}  // namespace pgcd
