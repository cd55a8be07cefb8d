// SHS_API marks what the shared library exports; everything else is built with hidden
// visibility, so the engine's internals (its Highway kernels, oneTBB glue and helpers) stay
// out of libshs.so's symbol table and cannot clash with a renderer's own copies.
#pragma once

#if defined(_WIN32)
#define SHS_API
#define SHS_INTERNAL
#else
#define SHS_API __attribute__((visibility("default")))
// For templates whose explicit specializations GCC would otherwise export despite
// -fvisibility=hidden (the Highway kernels' dispatchers).
#define SHS_INTERNAL __attribute__((visibility("hidden")))
#endif
