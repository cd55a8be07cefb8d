"""An independent reference for the Python tests: real SH from scipy's complex ones, and
densities integrated over (z, phi) bins by quadrature with numpy. Nothing here calls shs."""
import numpy as np
from scipy import special, stats

WORLD = "/usr/share/blender/datafiles/studiolights/world"


def real_sh(degree, x, y, z):
    """Y_i at unit directions, i = l(l+1) + m, orthonormal over the sphere, no Condon-Shortley
    phase (scipy's sph_harm has it, hence (-1)^m): shape (len(x), (degree+1)^2)."""
    polar = np.arccos(np.clip(z, -1, 1))
    azimuth = np.arctan2(y, x)
    out = np.empty((len(x), (degree + 1) ** 2))
    for l in range(degree + 1):
        for m in range(-l, l + 1):
            y_lm = special.sph_harm(abs(m), l, azimuth, polar)
            if m == 0:
                value = y_lm.real
            elif m > 0:
                value = np.sqrt(2) * (-1) ** m * y_lm.real
            else:
                value = np.sqrt(2) * (-1) ** m * y_lm.imag
            out[:, l * (l + 1) + m] = value
    return out


class Bins:
    """An equal-area grid on the sphere, nz bands of z times nphi azimuths, with q x q quadrature
    nodes per bin (Gauss-Legendre in z, midpoints in phi)."""

    def __init__(self, nz=24, nphi=48, q=12):
        self.nz, self.nphi = nz, nphi
        t, wt = np.polynomial.legendre.leggauss(q)
        band = 2.0 / nz
        z = (1 - band * (np.arange(nz)[:, None] + 0.5)) + 0.5 * band * t[None, :]  # (nz, q)
        cell = 2 * np.pi / nphi
        phi = cell * (np.arange(nphi)[:, None] + (np.arange(q)[None, :] + 0.5) / q)  # (nphi, q)
        zz = np.broadcast_to(z[:, :, None, None], (nz, q, nphi, q))
        pp = np.broadcast_to(phi[None, None, :, :], (nz, q, nphi, q))
        r = np.sqrt(np.maximum(0, 1 - zz**2))
        self.x, self.y, self.z = (r * np.cos(pp)).ravel(), (r * np.sin(pp)).ravel(), zz.ravel()
        weight = (0.5 * band * wt)[:, None] * np.full(q, cell / q)[None, :]  # (q_z, q_phi)
        self.weight = np.broadcast_to(weight[None, :, None, :], (nz, q, nphi, q)).ravel()
        self.shape = (nz, q, nphi, q)

    def integrate(self, values):
        """Per bin, the integral of a function given at the nodes: shape (nz, nphi)."""
        return (values * self.weight).reshape(self.shape).sum(axis=(1, 3))

    def counts(self, dirs):
        dirs = np.asarray(dirs, dtype=np.float64)
        band = np.clip(((1 - dirs[:, 2]) / 2 * self.nz).astype(int), 0, self.nz - 1)
        phi = np.mod(np.arctan2(dirs[:, 1], dirs[:, 0]), 2 * np.pi)
        cell = np.clip((phi / (2 * np.pi) * self.nphi).astype(int), 0, self.nphi - 1)
        return np.bincount(band * self.nphi + cell, minlength=self.nz * self.nphi).reshape(
            self.nz, self.nphi)


def chi_square_p(observed, expected):
    """Pearson's test, bins expected under 5 pooled into one: the p-value. A sample in a bin of
    zero expected mass fails it outright."""
    observed, expected = observed.ravel().astype(float), expected.ravel()
    if np.any((expected <= 0) & (observed > 0)):
        return 0.0
    small = expected < 5
    obs = np.append(observed[~small], observed[small].sum())
    exp = np.append(expected[~small], expected[small].sum())
    keep = exp > 0
    statistic = np.sum((obs[keep] - exp[keep]) ** 2 / exp[keep])
    return stats.chi2.sf(statistic, keep.sum() - 1)
