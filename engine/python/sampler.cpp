// shs.Sampler and shs.sample_parallel: samples written straight into numpy buffers, with the
// GIL released while the engine works.
//
// Sampler.sample returns its directions and pdfs as two views of one (n, 4) array of the
// engine's (x, y, z, pdf) records, so nothing is copied; sample_into takes those views, or
// separate C-contiguous (n, 3) and (n,) arrays, which the engine fills directly (on threads,
// through staged pieces of records: the stream's samples do not depend on the pieces they are
// taken in).
#include "shs/sampler.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "shs/density.h"
#include "shs/lobe_id.h"

namespace shs::python {
namespace {

static_assert(sizeof(DirectionSample<float>) == 4 * sizeof(float));
static_assert(sizeof(DirectionSample<double>) == 4 * sizeof(double));
static_assert(sizeof(Vector3<float>) == 3 * sizeof(float));
static_assert(sizeof(Vector3<double>) == 3 * sizeof(double));

constexpr std::array kExhaustions = {Exhaustion::kWrap, Exhaustion::kExtend, Exhaustion::kFail};
// Samples per staged piece of sample_into on threads.
constexpr size_t kStage = size_t{1} << 18;

// A Sampler is one stream and not thread-safe: a second Python thread that calls into one
// while the first has released the GIL gets an error, not a race.
struct PySampler {
  explicit PySampler(Sampler s) : sampler(std::move(s)) {}
  Sampler sampler;
  std::atomic<bool> busy{false};
};

class Exclusive {
 public:
  explicit Exclusive(PySampler& s) : busy_(s.busy) {
    if (busy_.exchange(true)) {
      throw py::value_error(
          "shs.Sampler: in use by another thread; a sampler is one stream, so give each thread "
          "its own (partitions of one stream never repeat a sample)");
    }
  }
  ~Exclusive() { busy_ = false; }
  Exclusive(const Exclusive&) = delete;
  Exclusive& operator=(const Exclusive&) = delete;

 private:
  std::atomic<bool>& busy_;
};

SamplerOptions Options(std::pair<uint32_t, uint32_t> partition, const std::string& exhaustion,
                       uint64_t max_draws_per_sample, const char* where) {
  SamplerOptions options;
  options.partition = {partition.first, partition.second};
  options.exhaustion = ParseName(where, "exhaustion", exhaustion, ExhaustionName, kExhaustions);
  options.max_draws_per_sample = max_draws_per_sample;
  return options;
}

py::dict Counters(const SamplerCounters& c) {
  py::dict d;
  d["samples"] = c.samples;
  d["draws"] = c.draws;
  d["rejections"] = c.rejections;
  d["discarded"] = c.discarded;
  d["candidates"] = c.candidates;
  d["wraps"] = c.wraps;
  d["reused"] = c.reused;
  d["extended"] = c.extended;
  return d;
}

template <typename T>
void Take(Sampler& s, const Density& d, std::span<DirectionSample<T>> out, int threads) {
  if (threads == 1) {
    s.Sample(d, out);
  } else {
    s.SampleParallel(d, out, threads);
  }
}

// (x, y, z, pdf) records of n samples: directions and pdfs as views of them.
py::tuple Split(const py::array& records) {
  const py::ssize_t n = records.shape(0);
  const py::slice rows(0, n, 1);
  return py::make_tuple(records[py::make_tuple(rows, py::slice(0, 3, 1))],
                        records[py::make_tuple(rows, 3)]);
}

py::array Records(size_t n, const py::dtype& dtype) {
  return py::array(dtype, {static_cast<py::ssize_t>(n), py::ssize_t{4}});
}

template <typename T>
void SampleRecords(PySampler& s, const Density& d, T* records, size_t n, int threads) {
  const py::gil_scoped_release release;
  Take(s.sampler, d, std::span(reinterpret_cast<DirectionSample<T>*>(records), n), threads);
}

py::tuple Sample(PySampler& s, const Density& d, size_t n, const py::object& dtype, int threads) {
  const Exclusive exclusive(s);
  const py::dtype type = py::dtype::from_args(dtype);
  py::array records = Records(n, type);
  if (IsFloat32(type, "shs.Sampler.sample", "dtype")) {
    SampleRecords(s, d, static_cast<float*>(records.mutable_data()), n, threads);
  } else {
    SampleRecords(s, d, static_cast<double*>(records.mutable_data()), n, threads);
  }
  return Split(records);
}

// The output arrays of sample_into, checked: their rows, and whether they are the two views
// of one record array that Sampler.sample returns.
struct Outputs {
  size_t n = 0;
  bool float32 = false, records = false;
  void *dirs = nullptr, *pdf = nullptr;
};

constexpr const char* kInto = "shs.Sampler.sample_into";

[[noreturn]] void Refuse(const std::string& what) {
  throw py::value_error(std::string(kInto) + ": " + what);
}

py::array WritableArray(const py::handle& h, const char* name) {
  if (!py::isinstance<py::array>(h)) {
    throw py::type_error(std::string(kInto) + ": " + name + " must be a numpy array, not " +
                         Str(py::type::of(h).attr("__name__")));
  }
  py::array a = py::reinterpret_borrow<py::array>(h);
  if (!a.writeable()) Refuse(std::string(name) + " is read-only");
  return a;
}

// pdf_out against dirs_out (whose checks `out` holds): one dtype, one row count, and either
// the record views or contiguous arrays that do not overlap.
void CheckPdfOutput(py::array& dirs, const py::handle& pdf_handle, Outputs& out) {
  py::array pdf = WritableArray(pdf_handle, "pdf_out");
  if (IsFloat32(pdf.dtype(), kInto, "pdf_out") != out.float32) {
    throw py::type_error(std::string(kInto) + ": pdf_out is " + Str(pdf.dtype()) +
                         " and dirs_out " + Str(dirs.dtype()) + "; they must be of one dtype");
  }
  if (pdf.ndim() != 1 || static_cast<size_t>(pdf.shape(0)) != out.n) {
    Refuse("pdf_out must have shape (" + std::to_string(out.n) + ",), as dirs_out has rows, not " +
           Str(pdf.attr("shape")));
  }
  const py::ssize_t t = out.float32 ? 4 : 8;
  const bool rows = out.n < 2;  // one row or none: any stride
  out.pdf = pdf.mutable_data();
  const auto* d = static_cast<const char*>(out.dirs);
  const auto* p = static_cast<const char*>(out.pdf);
  out.records = dirs.strides(1) == t && (rows || dirs.strides(0) == 4 * t) && p == d + 3 * t &&
                (rows || pdf.strides(0) == 4 * t);
  if (out.records) return;
  if (dirs.strides(1) != t || (!rows && dirs.strides(0) != 3 * t)) {
    Refuse("dirs_out must be C-contiguous");
  }
  if (!rows && pdf.strides(0) != t) Refuse("pdf_out must be C-contiguous");
  if (out.n > 0 && d < p + out.n * t && p < d + 3 * out.n * t) Refuse("pdf_out overlaps dirs_out");
}

Outputs CheckOutputs(const py::handle& dirs_handle, const py::handle& pdf_handle, int threads) {
  py::array dirs = WritableArray(dirs_handle, "dirs_out");
  Outputs out;
  out.float32 = IsFloat32(dirs.dtype(), kInto, "dirs_out");
  if (dirs.ndim() != 2 || dirs.shape(1) != 3) {
    Refuse("dirs_out must have shape (n, 3), not " + Str(dirs.attr("shape")));
  }
  out.n = static_cast<size_t>(dirs.shape(0));
  out.dirs = dirs.mutable_data();
  if (!pdf_handle.is_none()) {
    CheckPdfOutput(dirs, pdf_handle, out);
    return out;
  }
  const py::ssize_t t = out.float32 ? 4 : 8;
  if (dirs.strides(1) != t || (out.n > 1 && dirs.strides(0) != 3 * t)) {
    Refuse("dirs_out must be C-contiguous");
  }
  if (threads != 1) {
    Refuse("directions without pdfs (pdf_out=None) run on one thread; threads must be 1, not " +
           std::to_string(threads));
  }
  return out;
}

template <typename T>
void SampleInto(PySampler& s, const Density& d, const Outputs& o, int threads) {
  const py::gil_scoped_release release;
  T* dirs = static_cast<T*>(o.dirs);
  if (o.records) {
    Take(s.sampler, d, std::span(reinterpret_cast<DirectionSample<T>*>(dirs), o.n), threads);
  } else if (!o.pdf) {
    s.sampler.SampleDirections(d, std::span(reinterpret_cast<Vector3<T>*>(dirs), o.n));
  } else if (threads == 1) {
    s.sampler.Sample(d, std::span(reinterpret_cast<Vector3<T>*>(dirs), o.n),
                     std::span(static_cast<T*>(o.pdf), o.n));
  } else {
    // SampleParallel writes records: pieces of them, staged, large enough to share out.
    std::vector<DirectionSample<T>> stage(std::min(kStage, o.n));
    T* pdf = static_cast<T*>(o.pdf);
    for (size_t first = 0; first < o.n; first += stage.size()) {
      const size_t count = std::min(stage.size(), o.n - first);
      Take(s.sampler, d, std::span(stage.data(), count), threads);
      for (size_t k = 0; k < count; ++k) {
        const DirectionSample<T>& r = stage[k];
        T* w = dirs + 3 * (first + k);
        w[0] = r.x, w[1] = r.y, w[2] = r.z;
        pdf[first + k] = r.pdf;
      }
    }
  }
}

void SampleIntoArrays(PySampler& s, const Density& d, const py::handle& dirs_out,
                      const py::handle& pdf_out, int threads) {
  const Exclusive exclusive(s);
  const Outputs o = CheckOutputs(dirs_out, pdf_out, threads);
  if (o.float32) {
    SampleInto<float>(s, d, o, threads);
  } else {
    SampleInto<double>(s, d, o, threads);
  }
}

py::array SampleDirections(PySampler& s, const Density& d, size_t n, const py::object& dtype) {
  const Exclusive exclusive(s);
  const py::dtype type = py::dtype::from_args(dtype);
  py::array dirs(type, {static_cast<py::ssize_t>(n), py::ssize_t{3}});
  const bool float32 = IsFloat32(type, "shs.Sampler.sample_directions", "dtype");
  const py::gil_scoped_release release;
  if (float32) {
    s.sampler.SampleDirections(d, std::span(static_cast<Vector3<float>*>(dirs.mutable_data()), n));
  } else {
    s.sampler.SampleDirections(d, std::span(static_cast<Vector3<double>*>(dirs.mutable_data()), n));
  }
  return dirs;
}

py::dict BusiestPool(const PySampler& s) {
  const PoolUse use = s.sampler.BusiestPool();
  py::dict d;
  d["lobe"] = use.kernel ? std::string("kernel") : LobeName(use.lobe);
  d["kernel"] = use.kernel;
  d["draws"] = use.draws;
  d["segment"] = use.segment;
  d["turns"] = use.turns();
  return d;
}

template <typename T>
SamplerCounters Parallel(const Density& d, T* records, size_t n,
                         const SampleParallelOptions& options) {
  const py::gil_scoped_release release;
  return SampleParallel(d, std::span(reinterpret_cast<DirectionSample<T>*>(records), n), options);
}

py::object SampleParallelArrays(const Density& d, size_t n, uint64_t stream,
                                std::pair<uint32_t, uint32_t> partition,
                                const std::string& exhaustion, uint64_t max_draws_per_sample,
                                int threads, size_t block, const py::object& dtype,
                                bool return_counters) {
  SampleParallelOptions options;
  options.stream = stream;
  options.sampler = Options(partition, exhaustion, max_draws_per_sample, "shs.sample_parallel");
  options.threads = threads;
  options.block = block;
  const py::dtype type = py::dtype::from_args(dtype);
  py::array records = Records(n, type);
  const SamplerCounters counters =
      IsFloat32(type, "shs.sample_parallel", "dtype")
          ? Parallel(d, static_cast<float*>(records.mutable_data()), n, options)
          : Parallel(d, static_cast<double*>(records.mutable_data()), n, options);
  py::tuple views = Split(records);
  if (!return_counters) return views;
  return py::make_tuple(views[0], views[1], Counters(counters));
}

// For bench/python/overhead.py: seconds of one C++ Sampler::Sample of n samples of stream
// `stream` (records, or with `split` directions and pdfs in arrays of their own), the baseline
// the bindings are measured against. Its memory is kept from call to call, as the benchmark's
// numpy outputs are, so that neither side pays first touches.
template <typename T>
double BaselineSeconds(const Density& d, size_t n, uint64_t stream, bool split) {
  thread_local std::vector<DirectionSample<T>> records;
  thread_local std::vector<Vector3<T>> dirs;
  thread_local std::vector<T> pdfs;
  records.resize(split ? 0 : n);
  dirs.resize(split ? n : 0);
  pdfs.resize(dirs.size());
  Sampler sampler(d.set_ptr(), stream);
  const py::gil_scoped_release release;
  const auto start = std::chrono::steady_clock::now();
  if (split) {
    sampler.Sample(d, std::span(dirs), std::span(pdfs));
  } else {
    sampler.Sample(d, std::span(records));
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void RegisterSampler(py::module_& m) {
  // A dtype's name, not numpy.float32: importing shs does not import numpy, which loads on the
  // first array.
  const py::str float32("float32");
  py::class_<PySampler>(
      m, "Sampler",
      "One sampling stream over a set: stream `stream`, or partition (i, n) of it (partitions "
      "of one stream never return the same stored sample). Successive calls continue the "
      "stream. One per thread.")
      .def(py::init([](const Set& set, uint64_t stream, std::pair<uint32_t, uint32_t> partition,
                       const std::string& exhaustion, uint64_t max_draws_per_sample) {
             return std::make_unique<PySampler>(
                 Sampler(set.set, stream,
                         Options(partition, exhaustion, max_draws_per_sample, "shs.Sampler")));
           }),
           py::arg("set"), py::arg("stream") = 0, py::kw_only(),
           py::arg("partition") = std::pair<uint32_t, uint32_t>{0, 1},
           py::arg("exhaustion") = "wrap", py::arg("max_draws_per_sample") = uint64_t{1} << 20)
      .def("sample", &Sample, py::arg("density"), py::arg("n"), py::kw_only(),
           py::arg("dtype") = float32, py::arg("threads") = 1,
           "The stream's next n samples: (dirs, pdf), views (n, 3) and (n,) of one (n, 4) "
           "array. threads != 1: the same samples on oneTBB threads (0: all).")
      .def("sample_into", &SampleIntoArrays, py::arg("density"), py::arg("dirs_out"),
           py::arg("pdf_out"), py::kw_only(), py::arg("threads") = 1,
           "Fills dirs_out (n, 3) and pdf_out (n,) (float32 or float64, C-contiguous or the "
           "views sample returns) with the stream's next n samples; pdf_out=None: directions "
           "only, the cheapest path.")
      .def("sample_directions", &SampleDirections, py::arg("density"), py::arg("n"), py::kw_only(),
           py::arg("dtype") = float32, "The stream's next n directions (n, 3), without pdfs.")
      .def_property_readonly("counters",
                             [](const PySampler& s) { return Counters(s.sampler.counters()); })
      .def("busiest_pool", &BusiestPool,
           "The lobe this stream has drawn most, against the stored samples it may use.")
      .def_property_readonly("stream", [](const PySampler& s) { return s.sampler.stream(); })
      .def_property_readonly("partition", [](const PySampler& s) {
        const StreamPartition p = s.sampler.partition();
        return std::pair<uint32_t, uint32_t>{p.index, p.count};
      });

  m.def("sample_parallel", &SampleParallelArrays, py::arg("density"), py::arg("n"), py::kw_only(),
        py::arg("stream") = 0, py::arg("partition") = std::pair<uint32_t, uint32_t>{0, 1},
        py::arg("exhaustion") = "wrap", py::arg("max_draws_per_sample") = uint64_t{1} << 20,
        py::arg("threads") = 0, py::arg("block") = 0, py::arg("dtype") = float32,
        py::arg("return_counters") = false,
        "The first n samples of a stream on oneTBB threads (0: all): exactly what "
        "Sampler(set, stream, partition=...).sample(density, n) returns. (dirs, pdf), or "
        "(dirs, pdf, counters) with return_counters.");
  m.def(
      "_baseline_seconds",
      [](const Density& d, size_t n, uint64_t stream, const py::object& dtype, bool split) {
        return IsFloat32(py::dtype::from_args(dtype), "shs._baseline_seconds", "dtype")
                   ? BaselineSeconds<float>(d, n, stream, split)
                   : BaselineSeconds<double>(d, n, stream, split);
      },
      py::arg("density"), py::arg("n"), py::arg("stream") = 0, py::arg("dtype") = float32,
      py::arg("split") = false,
      "Benchmarks only: seconds of one C++ Sampler::Sample of n samples, the bindings' baseline.");
}

}  // namespace shs::python
