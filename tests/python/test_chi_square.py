"""Samples of a real probe through the Python path users run (shs.sample_parallel over many
blocks, and Sampler.sample_into) against densities written here independently with
numpy/scipy (reference.py): chi-square of 2^20 samples, the returned pdfs, and no repeats."""
import numpy as np
import pytest
import shs
from reference import WORLD, Bins, chi_square_p, real_sh

DEGREE = 8
COUNT = 1 << 20
# Three chi-square tests at fixed seeds; each at 1e-3 (Sidak: 3e-3 for the file).
ALPHA = 1e-3


@pytest.fixture(scope="module")
def probe():
    coeffs = shs.project(f"{WORLD}/forest.exr", degree=DEGREE)
    # 2^21 candidates per lobe: pools larger than the draws of 2^20 samples, so none repeats.
    return shs.bake(degree=DEGREE, candidates=1 << 21, seed=11), coeffs


@pytest.fixture(scope="module")
def bins():
    return Bins()


@pytest.fixture(scope="module")
def basis_at_nodes(bins):
    return real_sh(DEGREE, bins.x, bins.y, bins.z)


def test_reference_basis_is_the_engines(probe):
    sequences, coeffs = probe
    rng = np.random.default_rng(5)
    w = rng.normal(size=(2000, 3))
    w /= np.linalg.norm(w, axis=1, keepdims=True)
    density = shs.Density(sequences, coeffs, mode="mixture", proposal="lobes")
    want = real_sh(DEGREE, w[:, 0], w[:, 1], w[:, 2]) @ coeffs
    np.testing.assert_allclose(density.evaluate(w), want, rtol=0, atol=1e-12 * np.abs(want).max())


def check_samples(density, reference_values, reference_pdf, bins):
    dirs, pdf, counters = shs.sample_parallel(density, COUNT, stream=7, threads=2, block=4096,
                                              return_counters=True)
    assert counters["reused"] == 0
    # The same stream through one Sampler, into caller arrays: the same samples, bit for bit.
    one_dirs, one_pdf = np.empty((COUNT, 3), np.float32), np.empty(COUNT, np.float32)
    shs.Sampler(density.set, 7).sample_into(density, one_dirs, one_pdf)
    np.testing.assert_array_equal(one_dirs, dirs)
    np.testing.assert_array_equal(one_pdf, pdf)
    # Distinct stored samples are distinct directions.
    assert len(np.unique(np.asarray(dirs), axis=0)) == COUNT
    expected = COUNT * bins.integrate(reference_values) / bins.integrate(reference_values).sum()
    assert chi_square_p(bins.counts(dirs), expected) > ALPHA
    # The pdfs returned are the reference's at the samples (float32 values).
    head = np.asarray(dirs[:20000], dtype=np.float64)
    np.testing.assert_allclose(pdf[:20000], reference_pdf(head), rtol=2e-4)


@pytest.mark.parametrize("proposal", ["lobes", "bound"])
def test_exact_mode_samples_f_plus(probe, bins, basis_at_nodes, proposal):
    sequences, coeffs = probe
    density = shs.Density(sequences, coeffs, mode="exact", proposal=proposal,
                          expected_samples=COUNT)
    assert density.proposal == proposal
    f_plus = np.maximum(basis_at_nodes @ coeffs, 0)
    z_plus = bins.integrate(f_plus).sum()
    np.testing.assert_allclose(density.positive_mass, z_plus, rtol=2e-4)  # the reference quadrature of kinked f+: 5e-5

    def pdf(w):
        return np.maximum(real_sh(DEGREE, w[:, 0], w[:, 1], w[:, 2]) @ coeffs, 0) / z_plus

    check_samples(density, f_plus, pdf, bins)


def test_mixture_mode_samples_the_signed_lobes(probe, bins, basis_at_nodes):
    sequences, coeffs = probe
    density = shs.Density(sequences, coeffs, mode="mixture", proposal="lobes")
    # g = sum_i max(0, c_i Y_i); W = sum_i |c_i| M_i, M_i the mass of Y_i's lobe of c_i's sign.
    g = np.maximum(basis_at_nodes * coeffs, 0).sum(axis=1)
    masses = np.array([bins.integrate(np.maximum(np.sign(c) * basis_at_nodes[:, i], 0)).sum()
                       for i, c in enumerate(coeffs)])
    mass = np.sum(np.abs(coeffs) * masses)
    np.testing.assert_allclose(density.proposal_mass, mass, rtol=2e-4)  # the reference quadrature of kinked f+: 5e-5

    def pdf(w):
        return np.maximum(real_sh(DEGREE, w[:, 0], w[:, 1], w[:, 2]) * coeffs, 0).sum(axis=1) / mass

    check_samples(density, g, pdf, bins)
