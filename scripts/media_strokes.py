#!/usr/bin/env python3
"""The media sheet of docs/brushes.md, as a Painter recording on stdout: a dry-brush
and a sumi stroke at 48 px on mid-grey, then the two blenders (Blenders / Soft Blender
Stump, which is `blender`, and Artists' Oils / Blender Bristle, `oil-blender`) each
dragged with red across wet red and yellow bands. Render it with
`python3 scripts/media_strokes.py | impasto replay /dev/stdin -o media.png`."""

ROW = 120
out = ["script_version_number version 10", 'artist_name ""', "start_random 1 2"]


def stroke(variant, colour, size, pts):
    out.append(f'variant "Painter Brushes" "{variant[0]}" "{variant[1]}"')
    out.append(f"max_size_slider {size:.5f}")
    out.append(f"color red {colour[0]} green {colour[1]} blue {colour[2]}")
    if len(out) == 6:
        out.append(
            'new_3 "a" width 528 height 520 resolution 72.00000 width_unit 1 height_unit 1 '
            "resolution_unit 1 paper_color red 128 green 128 blue 128 movie 0 frames 1"
        )
    out.append("stroke_start")
    for i, (x, y) in enumerate(pts):
        out.append(
            f"pnt x {x:.2f} y {y:.2f} time {1000 + 10 * i} "
            "prs 1.00 tlt 0.00 brg 0.00 whl 1.00 rot 0.00"
        )
    out.append("stroke_end")


def across(k):
    return [(64 + 2 * i, 70 + k * ROW) for i in range(201)]


stroke(("Acrylics", "Dry Brush"), (90, 60, 40), 48, across(0))
stroke(("Sumi-e", "Digital Sumi-e"), (20, 20, 20), 48, across(1))
for k, blender in [(2, ("Blenders", "Soft Blender Stump")), (3, ("Artists' Oils", "Blender Bristle"))]:
    # Wet bands of red and yellow across the row, then the blender along it.
    for b in range(8):
        x = 90 + 50 * b
        colour = (200, 30, 30) if b % 2 == 0 else (240, 200, 20)
        pts = [(x, 70 + k * ROW - 40 + 2 * i) for i in range(41)]
        stroke(("Oils", "Round Camelhair"), colour, 28, pts)
    stroke(blender, (255, 1, 1), 48, across(k))
print("\n".join(out))
