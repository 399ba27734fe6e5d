// Parsing throughput on the paper's programs (the largest is the Underpass arm) and on a long
// synthetic program, so a regression in the lexer or parser shows up as a number.
#include <benchmark/benchmark.h>

#include <string>

#include "pgcd/frontend/parser.h"
#include "pgcd/frontend/source.h"

namespace {

std::string underpass_arm_text() {
  std::string error;
  auto file = pgcd::frontend::read_source_file(PGCD_SOURCE_ROOT "/models/underpass/arm.pgcd", &error);
  return file ? file->text : std::string();
}

std::string long_program(int statements) {
  std::string text;
  for (int i = 0; i < statements; ++i) {
    const std::string n = std::to_string(i);
    text.append("L").append(n).append(": if (x > ").append(n).append(") { x = x + 1; Move(x, 2.5); } else skip;\n");
  }
  return text;
}

void parse_text(benchmark::State& state, const std::string& text) {
  if (text.empty()) {
    state.SkipWithError("input program missing");
    return;
  }
  for (auto _ : state) {
    pgcd::frontend::Diagnostics diags;
    auto program = pgcd::frontend::parse_program_text(text, "bench.pgcd", diags);
    if (!program) state.SkipWithError("parse failed");
    benchmark::DoNotOptimize(program);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
}

void BM_ParseUnderpassArm(benchmark::State& state) { parse_text(state, underpass_arm_text()); }
void BM_ParseLongProgram(benchmark::State& state) { parse_text(state, long_program(static_cast<int>(state.range(0)))); }

}  // namespace

BENCHMARK(BM_ParseUnderpassArm);
BENCHMARK(BM_ParseLongProgram)->Arg(100)->Arg(10000);
