"""PSNR and SSIM of images with values in [0, 1] (SSIM: Wang et al. 2004, Gaussian window
sigma 1.5, K1 0.01, K2 0.03, averaged over the colour channels)."""

import numpy as np
from scipy.ndimage import gaussian_filter


def psnr(image, reference):
    mse = float(np.mean((np.asarray(image, float) - reference) ** 2))
    return float("inf") if mse == 0 else 10 * np.log10(1.0 / mse)


def ssim(image, reference):
    c1, c2 = 0.01**2, 0.03**2
    values = []
    for channel in range(reference.shape[2]):
        a = np.asarray(image[..., channel], float)
        b = np.asarray(reference[..., channel], float)
        mu_a, mu_b = gaussian_filter(a, 1.5), gaussian_filter(b, 1.5)
        var_a = gaussian_filter(a * a, 1.5) - mu_a**2
        var_b = gaussian_filter(b * b, 1.5) - mu_b**2
        cov = gaussian_filter(a * b, 1.5) - mu_a * mu_b
        s = ((2 * mu_a * mu_b + c1) * (2 * cov + c2)) / ((mu_a**2 + mu_b**2 + c1) * (var_a + var_b + c2))
        values.append(float(np.mean(s)))
    return float(np.mean(values))
