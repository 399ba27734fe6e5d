#include "pgcd/frontend/diagnostics.h"

namespace pgcd::frontend {
namespace {

const char* severity_name(Severity severity) {
  switch (severity) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
  }
  return "error";
}

// "FILE:LINE:COL", "FILE", "LINE:COL" or "" for what `d` knows of its place.
std::string location(const Diagnostic& d) {
  std::string out = d.file ? d.file->path : std::string();
  if (d.pos.line != 0) {
    if (!out.empty()) out += ':';
    out += std::to_string(d.pos.line) + ':' + std::to_string(d.pos.col);
  }
  return out;
}

}  // namespace

void Diagnostics::error(SourceFilePtr file, SourcePos pos, std::string message) {
  items_.push_back({Severity::Error, std::move(file), pos, std::move(message)});
  ++error_count_;
}

void Diagnostics::warning(SourceFilePtr file, SourcePos pos, std::string message) {
  items_.push_back({Severity::Warning, std::move(file), pos, std::move(message)});
}

void Diagnostics::note(SourceFilePtr file, SourcePos pos, std::string message) {
  items_.push_back({Severity::Note, std::move(file), pos, std::move(message)});
}

void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
  error_count_ += other.error_count_;
}

void Diagnostics::print(std::ostream& out) const {
  for (const Diagnostic& d : items_) out << format_diagnostic(d);
}

std::string format_diagnostic(const Diagnostic& d) {
  std::string out = location(d);
  if (!out.empty()) out += ": ";
  out += severity_name(d.severity);
  out += ": ";
  out += d.message;
  out += '\n';
  if (!d.file || d.pos.line == 0) return out;

  const std::string_view line = d.file->line_text(d.pos.line);
  out += line;
  out += '\n';
  // The caret line copies the tabs of the source line so that the caret stays aligned whatever the
  // terminal's tab width; every other byte becomes one space (columns count bytes).
  const std::size_t caret_index = d.pos.col == 0 ? 0 : d.pos.col - 1;
  for (std::size_t i = 0; i < caret_index; ++i) {
    out += (i < line.size() && line[i] == '\t') ? '\t' : ' ';
  }
  out += "^\n";
  return out;
}

std::string located_message(const Diagnostic& d) {
  std::string out = location(d);
  if (!out.empty()) out += ": ";
  return out + d.message;
}

std::ostream& operator<<(std::ostream& out, const Diagnostic& d) { return out << format_diagnostic(d); }

}  // namespace pgcd::frontend
