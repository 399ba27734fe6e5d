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

// Formats one diagnostic in the clang form, ending with a newline. A diagnostic with a position but
// no file (an expression that belongs to no loaded file) keeps its LINE:COL.
std::string format_diagnostic(const Diagnostic& d);

// The diagnostic on one line, "FILE:LINE:COL: MESSAGE" (without the severity and the source line), for
// reports that quote an error inside one of their own lines (a VC's reason, --show's "cannot evaluate").
std::string located_message(const Diagnostic& d);

// Writes format_diagnostic(d) (so that a test can stream a diagnostic into its failure message).
std::ostream& operator<<(std::ostream& out, const Diagnostic& d);

}  // namespace pgcd::frontend
