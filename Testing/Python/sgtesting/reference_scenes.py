"""The built-in scenes written again in numpy, from the formulas in sgScenes.h, for the tests."""

import numpy as np

MASK64 = (1 << 64) - 1


class SplitMix:
    def __init__(self, seed):
        self.state = seed & MASK64

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def uniform(self, lo, hi):
        return lo + (hi - lo) * float(self.next() >> 11) * 2.0**-53


def marschner_lobb(p, fm=6.0, alpha=0.25):
    r = np.hypot(p[:, 0], p[:, 1])
    rho = np.cos(2 * np.pi * fm * np.cos(np.pi * r / 2))
    return (1 - np.sin(np.pi * p[:, 2] / 2) + alpha * (1 + rho)) / (2 * (1 + alpha))


def galaxy(p, seed=1, blobs=64):
    rng = SplitMix(seed)
    total = np.zeros(len(p))
    for _ in range(blobs):
        centre = np.array([rng.uniform(-0.7, 0.7) for _ in range(3)])
        widths = np.array([rng.uniform(0.02, 0.25), rng.uniform(0.02, 0.12), rng.uniform(0.01, 0.06)])
        a, b, c = rng.uniform(0, 2 * np.pi), rng.uniform(0, np.pi), rng.uniform(0, 2 * np.pi)
        ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
        rot = np.array(
            [
                [ca * cc - sa * cb * sc, -ca * sc - sa * cb * cc, sa * sb],
                [sa * cc + ca * cb * sc, -sa * sc + ca * cb * cc, -ca * sb],
                [sb * sc, sb * cc, cb],
            ]
        )
        precision = rot.T @ np.diag(1 / widths**2) @ rot
        weight = rng.uniform(0.2, 1.0)
        d = p - centre
        total += weight * np.exp(-0.5 * np.einsum("ni,ij,nj->n", d, precision, d))
    return total


def orbital(p, scale=20.0):
    q = scale * p
    r2 = np.sum(q * q, axis=1)
    angular = 3 * q[:, 2] ** 2 - r2
    return angular**2 * np.exp(-2 * np.sqrt(r2) / 3) / (1296 * np.exp(-4.0) * 4)


def step_sphere(p, radius=0.6):
    return np.where(np.sum(p * p, axis=1) < radius**2, 1 + 0.25 * p[:, 2], 0.0)


def hdr(p, decades=6.0):
    shape = np.prod(np.cos(np.pi * p / 2), axis=1)
    return 10.0 ** (decades * (2 * shape - 1))


SCENES = {
    "marschner-lobb": marschner_lobb,
    "galaxy": galaxy,
    "orbital": orbital,
    "step-sphere": step_sphere,
    "hdr": hdr,
}
