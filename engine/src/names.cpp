// The names of the public enums: the one spelling that messages, the CLI's options, profiles
// and plans all use.
#include "shs/basis.h"
#include "shs/density.h"
#include "shs/rng.h"
#include "shs/sampler.h"

namespace shs {

const char* DomainName(Domain domain) {
  return domain == Domain::kHemisphere ? "hemisphere" : "sphere";
}

const char* GeneratorKindName(GeneratorKind kind) {
  switch (kind) {
    case GeneratorKind::kXorshiftStep:
      return "xorshift-step";
    case GeneratorKind::kXorshiftJump:
      return "xorshift-jump";
    case GeneratorKind::kCounter:
      return "counter";
  }
  return "unknown";
}

const char* SampleModeName(SampleMode mode) {
  switch (mode) {
    case SampleMode::kMixture:
      return "mixture";
    case SampleMode::kExact:
      return "exact";
    case SampleMode::kPaper:
      return "paper";
  }
  return "unknown";
}

const char* ProposalName(Proposal proposal) {
  switch (proposal) {
    case Proposal::kLobes:
      return "lobes";
    case Proposal::kKernels:
      return "kernels";
    case Proposal::kAuto:
      return "auto";
    case Proposal::kTent:
      return "tent";
    case Proposal::kBound:
      return "bound";
  }
  return "unknown";
}

const char* ExhaustionName(Exhaustion exhaustion) {
  switch (exhaustion) {
    case Exhaustion::kWrap:
      return "wrap";
    case Exhaustion::kExtend:
      return "extend";
    case Exhaustion::kFail:
      return "fail";
  }
  return "unknown";
}

}  // namespace shs
