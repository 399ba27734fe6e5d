// libFuzzer target for the model language. Any input must be handled without crash, hang or UB; an
// input that parses must print to text that parses again and prints to the same text, and the semantic
// checks must run on it without crashing (imports are not followed: the fuzzer reads no files).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "pgcd/frontend/model_check.h"
#include "pgcd/frontend/model_parser.h"
#include "pgcd/frontend/model_printer.h"

namespace {

using namespace pgcd::frontend;

[[noreturn]] void fail(const char* what, const std::string& printed) {
  std::fprintf(stderr, "model_fuzzer: %s\n--- printed model ---\n%s\n---\n", what, printed.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Diagnostics diags;
  std::optional<ModelFile> file = parse_model_text(text, "fuzz.pgcdm", diags);
  for (const Diagnostic& d : diags.all()) (void)format_diagnostic(d);
  if (!file) {
    if (!diags.has_errors()) fail("parse failed without an error", "");
    return 0;
  }
  const std::string printed = print_model_file(*file);
  Diagnostics reparse_diags;
  const std::optional<ModelFile> reparsed = parse_model_text(printed, "printed.pgcdm", reparse_diags);
  if (!reparsed) fail("the printed model does not parse", printed);
  if (print_model_file(*reparsed) != printed) fail("printing is not idempotent", printed);

  Model model;
  model.files.push_back(std::make_unique<ModelFile>(std::move(*file)));
  Diagnostics check_diags;
  const std::optional<ModelInfo> info = check_model(model, check_diags);
  if (info.has_value() == check_diags.has_errors()) fail("check result and errors disagree", printed);
  for (const Diagnostic& d : check_diags.all()) (void)format_diagnostic(d);
  return 0;
}
