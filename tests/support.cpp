#include "support.h"

namespace shs::test {

const char* EvaluatorName(Evaluator evaluator) {
  switch (evaluator) {
    case Evaluator::kReferenceDouble:
      return "reference-double";
    case Evaluator::kReferenceLongDouble:
      return "reference-long-double";
    case Evaluator::kScalarFloat:
      return "scalar-float";
    case Evaluator::kScalarDouble:
      return "scalar-double";
    case Evaluator::kBatchFloat:
      return "batch-float";
    case Evaluator::kBatchDouble:
      return "batch-double";
  }
  return "?";
}

namespace {

// One direction at a time through eval(domain, degree, w in T, out).
template <typename T, class Eval>
std::vector<double> OneByOne(Domain domain, int degree, std::span<const Vector3d> w, Eval&& eval) {
  const size_t count = static_cast<size_t>(BasisCount(degree));
  std::vector<double> values(count * w.size());
  std::vector<T> one(count);
  for (size_t k = 0; k < w.size(); ++k) {
    eval(domain, degree, Vector3<T>{T(w[k].x), T(w[k].y), T(w[k].z)}, std::span<T>(one));
    std::copy(one.begin(), one.end(), values.begin() + static_cast<ptrdiff_t>(k * count));
  }
  return values;
}

template <typename T>
std::vector<double> Reference(Domain domain, int degree, std::span<const Vector3d> w) {
  return OneByOne<T>(domain, degree, w, [](Domain d, int l, const Vector3<T>& v, std::span<T> o) {
    EvalBasisReference<T>(d, l, v, o);
  });
}

template <typename T>
std::vector<double> Scalar(Domain domain, int degree, std::span<const Vector3d> w) {
  return OneByOne<T>(domain, degree, w, [](Domain d, int l, const Vector3<T>& v, std::span<T> o) {
    EvalBasis<T>(d, l, v, o);
  });
}

template <typename T>
std::vector<double> Batch(Domain domain, int degree, std::span<const Vector3d> w) {
  const size_t count = static_cast<size_t>(BasisCount(degree)), n = w.size();
  const SoA<T> soa(w);
  std::vector<T> out(count * n);
  EvalBasisBatch<T>(domain, degree, soa.batch(), out);
  std::vector<double> values(count * n);
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < count; ++i) values[k * count + i] = out[i * n + k];
  }
  return values;
}

}  // namespace

std::vector<double> EvaluateBasis(Evaluator evaluator, Domain domain, int degree,
                                  std::span<const Vector3d> w) {
  switch (evaluator) {
    case Evaluator::kReferenceDouble:
      return Reference<double>(domain, degree, w);
    case Evaluator::kReferenceLongDouble:
      return Reference<long double>(domain, degree, w);
    case Evaluator::kScalarFloat:
      return Scalar<float>(domain, degree, w);
    case Evaluator::kScalarDouble:
      return Scalar<double>(domain, degree, w);
    case Evaluator::kBatchFloat:
      return Batch<float>(domain, degree, w);
    case Evaluator::kBatchDouble:
      return Batch<double>(domain, degree, w);
  }
  return {};
}

}  // namespace shs::test
