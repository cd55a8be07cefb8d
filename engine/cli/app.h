// The `shs` command line as a function, so that build/shs and the argument fuzzer
// (tests/fuzz/fuzz_cli.cpp) go through one parser.
#pragma once

namespace shs::cli {

// Builds the CLI11 parser with every subcommand, parses argv and, with `run`, runs the chosen
// subcommand (the default one when none is named). Returns the exit code: 0 success (--help
// and --version too), 1 an error while working, 2 a usage error. Errors go to stderr as
// "shs: error: ...".
//
// With `run` false it stops after parsing and returns 0 for a command line that parses: usage
// errors found by the parser are reported exactly as a full run reports them, while those
// only a subcommand finds (UsageError, e.g. "--degree is required without --plan") are not.
int Main(int argc, char** argv, bool run);

}  // namespace shs::cli
