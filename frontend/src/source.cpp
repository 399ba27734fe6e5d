#include "pgcd/frontend/source.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace pgcd::frontend {

std::string_view SourceFile::line_text(std::uint32_t line) const {
  if (line == 0) return {};
  std::string_view rest = text;
  for (std::uint32_t current = 1; current < line; ++current) {
    const std::size_t newline = rest.find('\n');
    if (newline == std::string_view::npos) return {};
    rest.remove_prefix(newline + 1);
  }
  std::string_view result = rest.substr(0, rest.find('\n'));
  // A CRLF file keeps its '\r' in the text; it is part of the terminator, not of the line.
  if (!result.empty() && result.back() == '\r') result.remove_suffix(1);
  return result;
}

SourceFilePtr make_source_file(std::string path, std::string text) {
  auto file = std::make_shared<SourceFile>();
  file->path = std::move(path);
  file->text = std::move(text);
  return file;
}

SourceFilePtr read_source_file(const std::string& path, std::string* error) {
  // A directory opens as an empty stream on Linux: it would read as an empty program or model.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    if (error) *error = std::strerror(EISDIR);
    return nullptr;
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = std::strerror(errno != 0 ? errno : ENOENT);
    return nullptr;
  }
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) {
    if (error) *error = std::strerror(errno != 0 ? errno : EIO);
    return nullptr;
  }
  return make_source_file(path, std::move(contents).str());
}

}  // namespace pgcd::frontend
