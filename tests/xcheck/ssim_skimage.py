#!/usr/bin/env python3
"""Independent SSIM / PSNR of two PNG images with scikit-image, for the cross-check
test tests/compare_xcheck.rs.

Usage: ssim_skimage.py REFERENCE.png CANDIDATE.png
Prints one JSON object {"ssim": ..., "ssim_channels": [...], "psnr": ...} (psnr null
when infinite). 8-bit images are used as they are; 16-bit grey images are scaled to the
8-bit range (v / 65535 * 255) as impasto does (16-bit colour PNGs are refused: Pillow
reads them as 8-bit). Installs scikit-image from PyPI with
pip if it is missing. Exit code 3 means scikit-image could not be made available.
"""
import json
import subprocess
import sys


def ensure_skimage():
    try:
        import skimage  # noqa: F401
        return True
    except ImportError:
        pass
    print("installing scikit-image with pip", file=sys.stderr)
    r = subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "scikit-image"],
        stdout=sys.stderr,
        stderr=sys.stderr,
    )
    if r.returncode != 0:
        return False
    try:
        import skimage  # noqa: F401
        return True
    except ImportError:
        return False


def check_png(path):
    """Pillow reads 16-bit colour PNGs as 8-bit; refuse them rather than be wrong."""
    with open(path, "rb") as f:
        head = f.read(26)
    if head[:8] == b"\x89PNG\r\n\x1a\n" and head[24] == 16 and head[25] in (2, 6):
        sys.exit(f"{path}: 16-bit colour PNG is not supported by this helper (use grey)")


def load(path):
    import numpy as np
    from skimage import io

    check_png(path)

    img = io.imread(path)
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    img = img[..., :3]
    if img.dtype == np.uint16:
        return img.astype(np.float64) / 65535.0 * 255.0
    return img.astype(np.float64)


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    if not ensure_skimage():
        print("scikit-image is not available and could not be installed", file=sys.stderr)
        return 3
    import numpy as np
    from skimage.metrics import peak_signal_noise_ratio, structural_similarity

    a, b = load(sys.argv[1]), load(sys.argv[2])
    kw = dict(gaussian_weights=True, sigma=1.5, use_sample_covariance=False, data_range=255)
    chans = [float(structural_similarity(a[..., c], b[..., c], **kw)) for c in range(3)]
    both = float(structural_similarity(a, b, channel_axis=-1, **kw))
    with np.errstate(divide="ignore"):
        psnr = float(peak_signal_noise_ratio(a, b, data_range=255))
    print(json.dumps({
        "ssim": both,
        "ssim_channels": chans,
        "psnr": None if np.isinf(psnr) else psnr,
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main())
