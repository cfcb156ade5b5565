#!/usr/bin/env python3
"""Makes the reference maps of docs/examples/maps.toml (docs/examples/maps/).

Run from the repository root: python3 scripts/make_maps.py
Needs numpy and Pillow, and ../shared/data for the Spot maps.

Maps are linear data (impasto reads them as byte / 255, no sRGB curve). Orientation maps
use the flow-map convention: red and green hold the direction (2R - 1, 2G - 1) in the
(U, V) frame, +U right, +V up in the image; (128, 128) is "no direction".

- plane.obj: a 3.2 x 3.2 backdrop in the XY plane facing +Z, UVs 0-1 (own data).
- vortex.png: a flow circling the image centre anticlockwise, spiralling slightly in.
- vortex_width.png: width factor red = 0.9 at the centre falling to 0.25 at the rim
  (with the scene's range [0, 2]: 1.8x to 0.5x).
- spot_flow.png: strokes along the outlines of the patches of Spot's texture (the
  tangent of its smoothed luminance edges), grey (no direction) far from any edge.
- spot_width.png: thin strokes on the patch edges (red 0.25), wider away (0.6).
"""

from pathlib import Path

import numpy as np
from PIL import Image

OUT = Path("docs/examples/maps")
SPOT = Path("../shared/data/meshes/spot/spot_texture.png")


def encode_flow(du, dv, strength):
    """RGB bytes of a flow (du, dv) of unit length scaled by strength 0-1."""
    r = 0.5 + 0.5 * du * strength
    g = 0.5 + 0.5 * dv * strength
    b = np.full_like(r, 0.5)
    return np.clip(np.round(np.stack([r, g, b], -1) * 255), 0, 255).astype(np.uint8)


def grey(v):
    c = np.clip(np.round(v * 255), 0, 255).astype(np.uint8)
    return np.stack([c, c, c], -1)


def uv_grid(n):
    # Texel centres; v up (row 0 is v = 1).
    x = (np.arange(n) + 0.5) / n
    u, v = np.meshgrid(x, 1.0 - x)
    return u, v


def plane_obj(n=4, size=3.2):
    lines = ["# A backdrop for docs/examples/maps.toml (made by scripts/make_maps.py)."]
    for j in range(n + 1):
        for i in range(n + 1):
            u, v = i / n, j / n
            lines.append(f"v {(u - 0.5) * size:.4f} {(v - 0.5) * size:.4f} 0")
            lines.append(f"vt {u:.4f} {v:.4f}")
    at = lambda i, j: j * (n + 1) + i + 1
    for j in range(n):
        for i in range(n):
            q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]
            lines.append("f " + " ".join(f"{k}/{k}" for k in q))
    return "\n".join(lines) + "\n"


def blur(a, sigma):
    r = int(3 * sigma)
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    k /= k.sum()
    pad = np.pad(a, r, mode="wrap")
    pad = np.apply_along_axis(lambda x: np.convolve(x, k, "valid"), 0, pad)
    return np.apply_along_axis(lambda x: np.convolve(x, k, "valid"), 1, pad)


def spot_maps(n=256):
    img = Image.open(SPOT).convert("RGB").resize((n, n), Image.LANCZOS)
    a = np.asarray(img, np.float64) / 255.0
    lum = blur(a @ np.array([0.2126, 0.7152, 0.0722]), 1.5)
    gy, gx = np.gradient(lum)  # gy: down the rows (-V)
    gu, gv = gx, -gy
    # Structure tensor, smoothed: the edge orientation over a neighbourhood.
    s = 5.0
    juu, jvv, juv = blur(gu * gu, s), blur(gv * gv, s), blur(gu * gv, s)
    theta = 0.5 * np.arctan2(2 * juv, juu - jvv) + np.pi / 2  # along the edge
    energy = np.sqrt((juu - jvv) ** 2 + 4 * juv**2)
    strength = np.clip(energy / (0.2 * energy.max()), 0, 1)
    strength = np.where(strength < 0.15, 0.0, strength**0.5)
    du, dv = np.cos(theta), np.sin(theta)
    flip = du < 0  # one sign for a line field: point rightwards
    du, dv = np.where(flip, -du, du), np.where(flip, -dv, dv)
    edge = np.clip(np.sqrt(gu**2 + gv**2) / (0.25 * np.sqrt(gu**2 + gv**2).max()), 0, 1)
    width = 0.6 - 0.35 * blur(edge, 2.0) / max(blur(edge, 2.0).max(), 1e-9)
    return encode_flow(du, dv, strength), grey(width)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "plane.obj").write_text(plane_obj())
    u, v = uv_grid(128)
    x, y = u - 0.5, v - 0.5
    r = np.hypot(x, y) + 1e-9
    # Anticlockwise tangent, turned 15 degrees inwards.
    t = np.arctan2(y, x) + np.pi / 2 + np.radians(15)
    Image.fromarray(encode_flow(np.cos(t), np.sin(t), 1.0)).save(OUT / "vortex.png")
    Image.fromarray(grey(0.25 + 0.65 * np.exp(-((r / 0.3) ** 2)))).save(
        OUT / "vortex_width.png"
    )
    flow, width = spot_maps()
    Image.fromarray(flow).save(OUT / "spot_flow.png")
    Image.fromarray(width).save(OUT / "spot_width.png")


if __name__ == "__main__":
    main()
