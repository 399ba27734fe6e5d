#include "pgcd/cli/run_simulator.h"

int main(int argc, char** argv) { return pgcd::cli::run_simulator(argc, argv); }
