// Source files and positions. Every AST node and every diagnostic points into a SourceFile.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace pgcd::frontend {

// A loaded source text. Shared by the AST of a program and by its diagnostics, so that a
// diagnostic can always print the offending line.
struct SourceFile {
  std::string path;  // as given by the user (printed in diagnostics)
  std::string text;

  // The text of 1-based line `line`, without its line terminator (empty if out of range).
  std::string_view line_text(std::uint32_t line) const;
};

using SourceFilePtr = std::shared_ptr<const SourceFile>;

// A position in a source file: 1-based line and column (columns count bytes).
struct SourcePos {
  std::uint32_t line = 0;
  std::uint32_t col = 0;
  friend bool operator==(const SourcePos&, const SourcePos&) = default;
};

// A half-open range [begin, end) of positions in one file.
struct SourceRange {
  SourcePos begin;
  SourcePos end;
  friend bool operator==(const SourceRange&, const SourceRange&) = default;
};

// Wraps an in-memory text (tests, tools, the fuzzer) as a source file read from `path`.
SourceFilePtr make_source_file(std::string path, std::string text);

// Reads a file; returns nullptr and sets `error` (strerror text) when it cannot be read.
SourceFilePtr read_source_file(const std::string& path, std::string* error);

}  // namespace pgcd::frontend
