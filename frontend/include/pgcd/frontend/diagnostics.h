// User-facing diagnostics in the clang form:
//
//   FILE:LINE:COL: error: MESSAGE
//     the source line
//         ^
//
// Errors in the user's input are values collected here, never exceptions or crashes.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "pgcd/frontend/source.h"

namespace pgcd::frontend {

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  Severity severity = Severity::Error;
  SourceFilePtr file;  // may be null for diagnostics about no file (e.g. a missing file)
  SourcePos pos;       // 1-based; line 0 means "no position"
  std::string message;
};

class Diagnostics {
 public:
  void error(SourceFilePtr file, SourcePos pos, std::string message);
  void warning(SourceFilePtr file, SourcePos pos, std::string message);
  void note(SourceFilePtr file, SourcePos pos, std::string message);

  bool has_errors() const { return error_count_ > 0; }
  std::size_t error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return items_; }

  // Appends every diagnostic of `other`.
  void append(const Diagnostics& other);

  // Prints every diagnostic in the clang form (with the source line and a caret when known).
  void print(std::ostream& out) const;

 private:
  std::vector<Diagnostic> items_;
  std::size_t error_count_ = 0;
};

// Formats one diagnostic in the clang form, ending with a newline.
std::string format_diagnostic(const Diagnostic& d);

}  // namespace pgcd::frontend
