// libFuzzer target for the program frontend. Any input must be handled without crash, hang or UB;
// an input that parses must print to text that parses back to an equal AST, and printing must be
// idempotent. A violation aborts, which libFuzzer reports as a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "pgcd/frontend/parser.h"
#include "pgcd/frontend/printer.h"

namespace {

using namespace pgcd::frontend;

[[noreturn]] void fail(const char* what, const std::string& printed) {
  std::fprintf(stderr, "parser_fuzzer: %s\n--- printed program ---\n%s\n---\n", what, printed.c_str());
  std::abort();
}

// Walks every statement so that the summary code runs on all the shapes the parser can produce.
void summarise(const Stmt& stmt, std::size_t& total) {
  total += statement_summary(stmt).size();
  for (const StmtPtr& inner : stmt.stmts) summarise(*inner, total);
  for (const ReceiveCase& c : stmt.cases) summarise(*c.body, total);
  if (stmt.body) summarise(*stmt.body, total);
  if (stmt.else_body) summarise(*stmt.else_body, total);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Diagnostics diags;
  const std::optional<Program> program = parse_program_text(text, "fuzz.pgcd", diags);
  for (const Diagnostic& d : diags.all()) (void)format_diagnostic(d);
  if (!program) {
    if (!diags.has_errors()) fail("parse failed without an error", "");
    return 0;
  }
  if (diags.has_errors()) fail("parse succeeded with errors", "");

  std::size_t total = 0;
  for (const StmtPtr& stmt : program->body) summarise(*stmt, total);

  const std::string printed = print_program(*program);
  Diagnostics reparse_diags;
  const std::optional<Program> reparsed = parse_program_text(printed, "printed.pgcd", reparse_diags);
  if (!reparsed) {
    std::string errors;
    for (const Diagnostic& d : reparse_diags.all()) errors += format_diagnostic(d);
    fail(("printed program does not parse:\n" + errors).c_str(), printed);
  }
  if (!ast_equal(*program, *reparsed)) fail("printed program parses to a different AST", printed);
  if (print_program(*reparsed) != printed) fail("printing is not idempotent", printed);
  return 0;
}
