// shs.bake, shs.load and shs.SequenceSet: baking and loading release the GIL, so other Python
// threads run meanwhile, and a bake stops at Ctrl-C.
#include <pybind11/stl.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>

#include "bindings.h"
#include "shs/error.h"
#include "shs/lobe_id.h"
#include "shs/sequence.h"

namespace shs::python {
namespace {

constexpr std::array kGenerators = {GeneratorKind::kCounter, GeneratorKind::kXorshiftJump,
                                    GeneratorKind::kXorshiftStep};

Set Bake(const std::string& domain, int degree, uint64_t candidates, uint64_t seed, int threads,
         const std::string& generator, const std::string& lobes, uint64_t kernel_candidates,
         uint32_t checkpoint_interval) {
  BakeOptions options;
  options.domain = ParseName("shs.bake", "domain", domain, DomainName, kDomains);
  options.generator = ParseName("shs.bake", "generator", generator, GeneratorKindName, kGenerators);
  options.degree = degree;
  options.candidates = candidates;
  options.seed = seed;
  options.threads = threads;
  options.kernel_candidates = kernel_candidates;
  options.checkpoint_interval = checkpoint_interval;
  if (lobes != "all") options.lobes = ParseLobeSpec(lobes, degree);
  // Ctrl-C (or a notebook's interrupt) stops a bake: oneTBB runs part of it on the calling
  // thread, whose progress calls look at Python's signals every 100 ms, with the GIL; a pending
  // KeyboardInterrupt cancels the bake and is raised in its place.
  const std::thread::id caller = std::this_thread::get_id();
  auto next_check = std::chrono::steady_clock::now();
  bool interrupted = false;
  options.progress = [&](double) {
    if (std::this_thread::get_id() != caller || std::chrono::steady_clock::now() < next_check) {
      return true;
    }
    next_check = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    const py::gil_scoped_acquire gil;
    interrupted = PyErr_CheckSignals() != 0;  // the exception stays set
    return !interrupted;
  };
  try {
    const py::gil_scoped_release release;
    return {SequenceSet::Bake(options)};
  } catch (const Error& e) {
    if (interrupted && e.code() == ErrorCode::kCancelled) throw py::error_already_set();
    throw;
  }
}

Set Load(const std::string& path) {
  const py::gil_scoped_release release;
  return {SequenceSet::Load(path)};
}

py::dict Info(const Set& s) {
  const SequenceSet& set = *s.set;
  py::list lobes;
  for (size_t k = 0; k < set.lobe_count(); ++k) {
    const StoredLobe l = set.lobe(k);
    py::dict lobe;
    lobe["name"] = l.kind == LobeKind::kKernel ? "kernel^" + std::to_string(l.id.index) + "^2"
                                               : LobeName(l.id);
    lobe["kernel"] = l.kind == LobeKind::kKernel;
    lobe["mass"] = l.mass;
    lobe["bound"] = l.bound;
    lobe["candidates"] = l.candidates;
    lobe["samples"] = l.samples;
    lobe["bytes"] = l.bytes;
    lobes.append(std::move(lobe));
  }
  py::dict info;
  info["domain"] = DomainName(set.domain());
  info["degree"] = set.degree();
  info["generator"] = GeneratorKindName(set.generator());
  info["seed"] = set.seed();
  info["checkpoint_interval"] = set.checkpoint_interval();
  info["total_samples"] = set.total_samples();
  info["memory_bytes"] = set.memory_bytes();
  info["lobes"] = std::move(lobes);
  return info;
}

}  // namespace

void RegisterSet(py::module_& m) {
  py::class_<Set>(m, "SequenceSet",
                  "A baked sequence set: immutable, shared by any number of densities and "
                  "samplers (and threads). Made by shs.bake or shs.load.")
      .def(
          "save",
          [](const Set& s, const std::string& path) {
            const py::gil_scoped_release release;
            s.set->Save(path);
          },
          py::arg("path"),
          "Writes the set to `path` (a temporary name, flushed, then renamed: never half a file).")
      .def("info", &Info, "The header and every stored lobe, as a dict.")
      .def_property_readonly("domain", [](const Set& s) { return DomainName(s.set->domain()); })
      .def_property_readonly("degree", [](const Set& s) { return s.set->degree(); })
      .def_property_readonly("seed", [](const Set& s) { return s.set->seed(); })
      .def_property_readonly("lobe_count", [](const Set& s) { return s.set->lobe_count(); })
      .def_property_readonly("total_samples", [](const Set& s) { return s.set->total_samples(); })
      .def_property_readonly("memory_bytes", [](const Set& s) { return s.set->memory_bytes(); })
      .def("__repr__", [](const Set& s) {
        return "<shs.SequenceSet " + std::string(DomainName(s.set->domain())) + " degree " +
               std::to_string(s.set->degree()) + ", " + std::to_string(s.set->lobe_count()) +
               " lobes, " + std::to_string(s.set->total_samples()) + " samples>";
      });

  m.def("bake", &Bake, py::kw_only(), py::arg("domain") = "sphere", py::arg("degree") = 4,
        py::arg("candidates") = uint64_t{1} << 20, py::arg("seed") = 1, py::arg("threads") = 0,
        py::arg("generator") = "counter", py::arg("lobes") = "all",
        py::arg("kernel_candidates") = 0, py::arg("checkpoint_interval") = 4096,
        "Bakes a sequence set on oneTBB threads (threads=0: all), bit-identical for any thread "
        "count. candidates: per lobe; lobes: 'all' or a selection as `shs bake --lobes` takes "
        "it ('0-2,3:1+'); kernel_candidates: the kernel mixture's lobe (sphere, degree <= 32).");
  m.def("load", &Load, py::arg("path"),
        "Memory-maps and validates a .shseq file; a damaged one raises shs.Error (corrupt data).");
}

}  // namespace shs::python
