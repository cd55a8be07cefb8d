// The `shs` command line; everything but this entry point lives in shs_cli (app.h).
#include "app.h"

int main(int argc, char** argv) { return shs::cli::Main(argc, argv, /*run=*/true); }
