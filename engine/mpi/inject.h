// A failure on one rank, on request, for the tests of shs-mpi's failure handling:
// SHS_MPI_TEST_FAIL=RANK:error throws an shs::Error on that rank, RANK:kill kills it (SIGKILL),
// at the point each driver calls this (after its first round of work, with its output open).
#pragma once

#include <csignal>
#include <cstdlib>
#include <string>

#include "shs/error.h"

namespace shs::mpi {

inline void InjectedFailure(int rank) {
  const char* spec = std::getenv("SHS_MPI_TEST_FAIL");
  if (spec == nullptr) return;
  const std::string s = spec;
  const size_t colon = s.find(':');
  if (colon == std::string::npos || std::stoi(s.substr(0, colon)) != rank) return;
  if (s.substr(colon + 1) == "kill") std::raise(SIGKILL);
  throw Error(ErrorCode::kIo, "injected failure (SHS_MPI_TEST_FAIL)");
}

}  // namespace shs::mpi
