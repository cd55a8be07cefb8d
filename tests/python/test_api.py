"""The module's API: round trips, the stream's semantics through every entry point, zero-copy
outputs, and errors that are exceptions naming the argument, never a crash."""
import os
import signal
import threading
import time

import numpy as np
import pytest
import shs
from reference import WORLD


def coefficients(degree, seed=1):
    rng = np.random.default_rng(seed)
    c = rng.normal(size=(degree + 1) ** 2) * 0.3
    c[0] = 1.5
    return c


def test_bake_save_load_round_trip(small_set, tmp_path):
    path = str(tmp_path / "set.shseq")
    small_set.save(path)
    loaded = shs.load(path)
    assert loaded.info() == small_set.info()
    info = loaded.info()
    assert (info["domain"], info["degree"], info["seed"]) == ("sphere", 4, 3)
    assert len(info["lobes"]) == loaded.lobe_count == 49
    assert info["lobes"][0]["name"] == "Y_0^0+"
    assert sum(lobe["samples"] for lobe in info["lobes"]) == loaded.total_samples
    # The same set samples the same stream.
    c = coefficients(4)
    a = shs.Sampler(small_set, 5).sample(shs.Density(small_set, c), 1000)
    b = shs.Sampler(loaded, 5).sample(shs.Density(loaded, c), 1000)
    np.testing.assert_array_equal(a[0], b[0])
    assert not os.path.exists(path + ".tmp")


def test_bake_is_the_same_on_any_thread_count(tmp_path):
    one = shs.bake(degree=2, candidates=4096, threads=1)
    two = shs.bake(degree=2, candidates=4096, threads=2)
    one.save(str(tmp_path / "a"))
    two.save(str(tmp_path / "b"))
    assert (tmp_path / "a").read_bytes() == (tmp_path / "b").read_bytes()
    assert shs.bake(degree=2, candidates=4096, lobes="0-1").lobe_count == 7


def test_ctrl_c_stops_a_bake():
    # A bake of about 30 s; SIGINT after 0.3 s must end it within a second, as KeyboardInterrupt.
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        shs.bake(degree=16, candidates=1 << 24)
    assert time.perf_counter() - start < 1.5
    timer.join()


@pytest.mark.parametrize("mode", ["exact", "mixture", "paper"])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_every_entry_point_continues_one_stream(small_set, mode, dtype):
    density = shs.Density(small_set, coefficients(4), mode=mode, proposal="lobes")
    whole_dirs, whole_pdf = shs.Sampler(small_set, 9).sample(density, 3000, dtype=dtype)
    assert whole_dirs.dtype == dtype and whole_dirs.shape == (3000, 3)
    assert whole_pdf.shape == (3000,)
    # In pieces, through sample, sample_into (split arrays and record views) and on threads.
    sampler = shs.Sampler(small_set, 9)
    d1, p1 = sampler.sample(density, 1000, dtype=dtype)
    d2, p2 = np.empty((700, 3), dtype), np.empty(700, dtype)
    sampler.sample_into(density, d2, p2)
    records = np.empty((800, 4), dtype)
    sampler.sample_into(density, records[:, :3], records[:, 3])
    d4, p4 = sampler.sample(density, 500, dtype=dtype, threads=2)
    np.testing.assert_array_equal(np.concatenate([d1, d2, records[:, :3], d4]), whole_dirs)
    np.testing.assert_array_equal(np.concatenate([p1, p2, records[:, 3], p4]), whole_pdf)
    parallel = shs.sample_parallel(density, 3000, stream=9, threads=2, block=128, dtype=dtype)
    np.testing.assert_array_equal(parallel[0], whole_dirs)
    # Directions only: the same directions.
    only = shs.Sampler(small_set, 9).sample_directions(density, 3000, dtype=dtype)
    np.testing.assert_array_equal(only, whole_dirs)
    counters = sampler.counters
    assert counters["samples"] == 3000 and counters["draws"] >= 3000
    if mode == "exact":
        assert counters["rejections"] == counters["draws"] - 3000
    if mode != "paper":
        np.testing.assert_allclose(whole_pdf, density.pdf(whole_dirs), rtol=1e-5 if dtype == np.float32 else 1e-12)


def test_partitions_never_share_a_sample(small_set):
    density = shs.Density(small_set, coefficients(4), mode="mixture", proposal="lobes")
    parts = [shs.Sampler(small_set, 2, partition=(i, 4)).sample(density, 2000)[0]
             for i in range(4)]
    together = np.concatenate(parts)
    assert len(np.unique(together, axis=0)) == len(together)
    assert shs.Sampler(small_set, 2, partition=(1, 4)).partition == (1, 4)


def test_outputs_are_the_callers_buffers(small_set):
    density = shs.Density(small_set, coefficients(4))
    dirs, pdf = np.full((512, 3), np.nan, np.float32), np.full(512, np.nan, np.float32)
    address = (dirs.ctypes.data, pdf.ctypes.data)
    assert shs.Sampler(small_set).sample_into(density, dirs, pdf) is None
    assert (dirs.ctypes.data, pdf.ctypes.data) == address
    assert np.isfinite(dirs).all() and np.isfinite(pdf).all()
    # sample: two views of one record array.
    d, p = shs.Sampler(small_set).sample(density, 512)
    assert d.base is p.base and d.base.shape == (512, 4)
    np.testing.assert_array_equal(d, dirs)


def test_density_pdfs_and_properties(small_set):
    c = coefficients(4)
    exact = shs.Density(small_set, c, mode="exact", proposal="lobes")
    mixture = shs.Density(small_set, c, mode="mixture", proposal="lobes")
    w = np.array([[0, 0, 1.0], [1.0, 0, 0], [0, -1.0, 0]])
    np.testing.assert_allclose(exact.pdf(w), np.maximum(exact.evaluate(w), 0) / exact.positive_mass)
    np.testing.assert_allclose(mixture.pdf(w), mixture.proposal_pdf(w))
    assert isinstance(exact.pdf([0, 0, 1]), float)
    assert exact.pdf(w.reshape(1, 3, 3)).shape == (1, 3)
    assert 0 < exact.acceptance <= 1 and exact.proposal_mass > exact.positive_mass
    assert (exact.mode, exact.domain, exact.degree) == ("exact", "sphere", 4)
    # float32 directions (unit to float's rounding) are accepted.
    assert np.isfinite(exact.pdf(w.astype(np.float32))).all()
    # Coefficients: any real array-like.
    assert shs.Density(small_set, list(c)).degree == 4
    pruned = shs.Density(small_set, c, prune=0.05)
    assert pruned.pruned_lobes > 0 and 0 < pruned.pruned_fraction < 1


def test_hemisphere():
    sequences = shs.bake(domain="hemisphere", degree=3, candidates=1 << 12)
    density = shs.Density(sequences, coefficients(3), mode="exact", proposal="lobes")
    dirs, pdf = shs.Sampler(sequences).sample(density, 2000, dtype=np.float64)
    assert (dirs[:, 2] >= 0).all()
    np.testing.assert_allclose(pdf, density.pdf(dirs), rtol=1e-12)
    assert density.pdf([0, 0, -1.0]) == 0


def test_project_a_real_map():
    c = shs.project(f"{WORLD}/forest.exr", degree=2)
    assert c.shape == (9,) and c.dtype == np.float64 and c[0] > 0
    r = shs.project(f"{WORLD}/forest.exr", degree=2, channel="r", domain="hemisphere")
    assert r.shape == (9,) and not np.array_equal(r, c)


def expect_error(code, text, call, *args, **kwargs):
    with pytest.raises(shs.Error) as e:
        call(*args, **kwargs)
    assert e.value.code == code
    assert text in str(e.value) and e.value.message == str(e.value)


def test_engine_errors_are_shs_errors(small_set, tmp_path):
    expect_error("invalid argument", "3 coefficients", shs.Density, small_set, [1.0, 0, 0])
    expect_error("invalid argument", "nan", shs.Density, small_set,
                 np.r_[np.nan, np.zeros(24)])
    expect_error("invalid argument", "degree", shs.bake, degree=-1)
    expect_error("i/o error", "missing", shs.load, str(tmp_path / "missing.shseq"))
    damaged = tmp_path / "damaged.shseq"
    small_set.save(str(damaged))
    data = bytearray(damaged.read_bytes())
    data[len(data) // 2] ^= 0x5A
    damaged.write_bytes(bytes(data))
    expect_error("corrupt data", "", shs.load, str(damaged))
    other = shs.bake(degree=4, candidates=1 << 10)
    density = shs.Density(other, coefficients(4))
    expect_error("invalid argument", "", shs.Sampler(small_set).sample, density, 10)
    paper = shs.Density(small_set, coefficients(4), mode="paper", proposal="lobes")
    expect_error("unsupported", "paper", paper.pdf, [0, 0, 1.0])
    expect_error("invalid argument", "", shs.Density(small_set, coefficients(4)).pdf, [0, 0, 2.0])
    with pytest.raises(shs.Error):
        shs.Sampler(small_set, partition=(4, 4))
    assert issubclass(shs.Error, RuntimeError)


def test_bad_arrays_name_the_argument(small_set):
    density = shs.Density(small_set, coefficients(4))
    sampler = shs.Sampler(small_set)
    f32 = np.empty((10, 3), np.float32)
    cases = [
        (TypeError, "dirs_out must be float32 or float64", (np.empty((10, 3), np.int32), None)),
        (TypeError, "dirs_out must be a numpy array", ([[0.0, 0, 1]], None)),
        (ValueError, "dirs_out must have shape (n, 3)", (np.empty((10, 4), np.float32), None)),
        (ValueError, "dirs_out must be C-contiguous", (np.empty((3, 10), np.float32).T, None)),
        (ValueError, "pdf_out must have shape (10,)", (f32, np.empty(9, np.float32))),
        (TypeError, "one dtype", (f32, np.empty(10, np.float64))),
        (ValueError, "pdf_out must be C-contiguous", (f32, np.empty(20, np.float32)[::2])),
        (ValueError, "overlaps", (f32, f32.reshape(-1)[:10])),
    ]
    for error, text, (dirs, pdf) in cases:
        with pytest.raises(error, match=text.replace("(", r"\(").replace(")", r"\)")):
            sampler.sample_into(density, dirs, pdf)
    read_only = np.empty((10, 3), np.float32)
    read_only.flags.writeable = False
    with pytest.raises(ValueError, match="dirs_out is read-only"):
        sampler.sample_into(density, read_only, None)
    with pytest.raises(ValueError, match="threads must be 1"):
        sampler.sample_into(density, f32, None, threads=2)
    with pytest.raises(TypeError, match="dtype must be float32 or float64"):
        sampler.sample(density, 10, dtype=np.int64)
    with pytest.raises(TypeError, match="coeffs must be an array-like of real numbers"):
        shs.Density(small_set, ["a"] * 25)
    with pytest.raises(ValueError, match="coeffs must have one axis"):
        shs.Density(small_set, np.ones((5, 5)))
    with pytest.raises(ValueError, match="dirs must have shape"):
        density.pdf(np.ones((4, 2)))
    with pytest.raises(TypeError, match="dirs must be float32 or float64"):
        density.pdf(np.ones((4, 3), np.complex128))
    with pytest.raises(ValueError, match="mode 'exakt' is not one of mixture, exact, paper"):
        shs.Density(small_set, coefficients(4), mode="exakt")
    with pytest.raises(ValueError, match="exhaustion"):
        shs.Sampler(small_set, exhaustion="never")
    # Nothing was written into a rejected output, and the stream did not move.
    assert sampler.counters["samples"] == 0
