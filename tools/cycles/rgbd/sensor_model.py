"""Our own RGB-D sensor model, applied to Cycles' linear render (numpy only).

Colour (a rolling-shutter CMOS colour camera such as the D435's RGB imager):
  1. auto exposure: gain so the image's mean luminance is 0.18 * 2^exposure_ev of full
     scale (exposure_ev is the per-view error of the camera's exposure control);
  2. white balance error: per-channel gains wb_gain (1 = perfect white balance);
  2b. optics: a Gaussian point spread of OPTICS_BLUR_PX (lens, anti-alias filter and
     demosaicing of a small-pixel CMOS; it also softens the render's sampling noise);
  3. shot noise (Gaussian approximation of Poisson with full_well electrons at full
     scale) plus read noise (sigma read_noise of full scale); clip to [0, 1];
  4. gamma 1/gamma, 8 bits; the caller writes JPEG at jpeg_quality.

Depth (D435-like active stereo; our model, not Intel's code). Input: camera-frame Z of
the surface seen (mm; Cycles' Z pass) and its IR return (a per-material AOV in [0, 1]:
diffuse albedo for paint, low for polished metal and dark surfaces).
  1. Range: no data below MIN_RANGE_MM (the D435's minimum Z at 640x480) or beyond
     MAX_RANGE_MM, or where nothing was hit.
  2. Occlusion: the right IR imager sits BASELINE_MM to the right (+x); a pixel whose
     surface point it cannot see (a nearer surface to its right covers it in the right
     image) has no data (the shadow beside foreground edges). The depth imager is taken
     as coincident with the colour camera (ideal alignment).
  3. Depth edges: a pixel whose 3x3 neighbourhood spans more than
     max(EDGE_JUMP_MM, 2 % of Z) is a hole with probability EDGE_HOLE_P, else a flying
     pixel at a random depth between the neighbourhood's nearest and farthest.
  4. Dark and specular surfaces: hole probability clip((IR_HOLE_FULL + IR_HOLE_SPAN -
     ir) / IR_HOLE_SPAN, 0, 1), drawn from a smoothed random field so holes come in blobs.
  5. Noise: RMS sigma(Z) = Z^2 * SUBPIXEL / (FOCAL_PX * BASELINE_MM) (stereo depth
     error of a disparity error of SUBPIXEL px), correlated over ~5 px (the stereo
     matcher's window: neighbouring pixels share most of their matching cost).
  6. Random dropouts (DROPOUT_P per pixel), then rounding to 1 mm steps, uint16.
"""

import numpy as np

MIN_RANGE_MM = 170.0
MAX_RANGE_MM = 4000.0
BASELINE_MM = 50.0
FOCAL_PX = 383.0  # the depth imager at 640x480
SUBPIXEL = 0.08
EDGE_JUMP_MM = 8.0
EDGE_HOLE_P = 0.5
IR_HOLE_FULL = 0.05
IR_HOLE_SPAN = 0.25
DROPOUT_P = 0.002
OPTICS_BLUR_PX = 0.6


def depth_noise_rms_mm(z_mm):
    return z_mm * z_mm * SUBPIXEL / (FOCAL_PX * BASELINE_MM)


def _box_blur(a, r):
    """Mean over a (2r+1)^2 window, edges replicated."""
    p = np.pad(a, r, mode="edge")
    c = np.cumsum(np.cumsum(p, axis=0), axis=1)
    c = np.pad(c, ((1, 0), (1, 0)))
    k = 2 * r + 1
    return (c[k:, k:] - c[:-k, k:] - c[k:, :-k] + c[:-k, :-k]) / (k * k)


def _smooth_normal_field(rng, shape, r):
    f = _box_blur(_box_blur(rng.standard_normal(shape), r), r)
    return f / max(f.std(), 1e-9)


def _normal_cdf(x):
    return 0.5 * (1.0 + np.tanh(0.7978845608 * (x + 0.044715 * x ** 3)))


def _gaussian_blur(img, sigma):
    r = max(1, int(3 * sigma + 0.5))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    k /= k.sum()
    p = np.pad(img, ((r, r), (r, r), (0, 0)), mode="edge")
    h, w = img.shape[:2]
    rows = sum(k[i] * p[i:i + h, :, :] for i in range(2 * r + 1))
    return sum(k[j] * rows[:, j:j + w, :] for j in range(2 * r + 1))


def colour_from_linear(rgb_linear, s, rng):
    """rgb_linear: HxWx3 float (scene-linear). Returns HxWx3 uint8 RGB."""
    rgb = np.clip(np.nan_to_num(rgb_linear.astype(np.float64)), 0, None)
    lum = 0.2126 * rgb[..., 0] + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]
    gain = 0.18 * 2.0 ** s["exposure_ev"] / max(lum.mean(), 1e-9)
    x = _gaussian_blur(rgb * gain * np.asarray(s["wb_gain"])[None, None, :], OPTICS_BLUR_PX)
    x = x + rng.standard_normal(x.shape) * np.sqrt(np.clip(x, 0, 1) / s["full_well"])
    x = x + rng.standard_normal(x.shape) * s["read_noise"]
    x = np.clip(x, 0, 1) ** (1.0 / s["gamma"])
    return np.round(x * 255).astype(np.uint8)


def depth_from_z(z_mm, ir, rng):
    """z_mm: HxW camera-frame Z (mm, >= 1e9 or non-finite where nothing was hit);
    ir: HxW IR return in [0, 1]. Returns HxW uint16 depth in mm, 0 = no data."""
    z = np.where(np.isfinite(z_mm), z_mm, 0).astype(np.float64)
    valid = (z >= MIN_RANGE_MM) & (z <= MAX_RANGE_MM)
    h, w = z.shape

    # 2. Occlusion for the right imager: a point at column u lands at u - d(u) in the right
    # image, d = f b / Z; it is hidden when a point to its right lands at or left of it.
    zc = np.where(z > 0, z, 1e9)
    xr = np.arange(w)[None, :] - FOCAL_PX * BASELINE_MM / zc * (w / 640.0)
    run_min = np.minimum.accumulate(xr[:, ::-1], axis=1)[:, ::-1]
    hidden = np.zeros_like(valid)
    hidden[:, :-1] = xr[:, :-1] > run_min[:, 1:] + 0.5
    valid &= ~hidden

    # 3. Depth edges.
    zp = np.pad(zc, 1, mode="edge")
    stack = np.stack([zp[i:i + h, j:j + w] for i in range(3) for j in range(3)])
    zmin, zmax = stack.min(axis=0), np.where(stack >= 1e9, 0, stack).max(axis=0)
    edge = (zmax - zmin) > np.maximum(EDGE_JUMP_MM, 0.02 * z)
    edge_hole = edge & (rng.uniform(size=z.shape) < EDGE_HOLE_P)
    flying = edge & ~edge_hole & (zmax > 0)
    z = np.where(flying, zmin + rng.uniform(size=z.shape) * (zmax - zmin), z)
    valid &= ~edge_hole

    # 4. Dark and specular surfaces.
    p_hole = np.clip((IR_HOLE_FULL + IR_HOLE_SPAN - ir) / IR_HOLE_SPAN, 0, 1)
    u = _normal_cdf(_smooth_normal_field(rng, z.shape, 2))
    valid &= u >= p_hole

    # 5. Noise.
    sigma = depth_noise_rms_mm(z)
    n = _smooth_normal_field(rng, z.shape, 2)
    z = z + sigma * n

    # 6. Dropouts, 1 mm steps.
    valid &= rng.uniform(size=z.shape) >= DROPOUT_P
    valid &= (z >= MIN_RANGE_MM) & (z <= MAX_RANGE_MM)
    return np.where(valid, np.round(z), 0).astype(np.uint16)
