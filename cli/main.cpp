#include "pgcd/cli/run.h"

int main(int argc, char** argv) { return pgcd::cli::run(argc, argv); }
