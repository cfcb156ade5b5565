#!/usr/bin/env python3
"""The media sheet of docs/brushes.md: a dry-brush, a sumi and a blender stroke at
48 px on mid-grey, as a Painter recording on stdout. Render it with
`python3 scripts/media_strokes.py | impasto replay /dev/stdin -o media.png`."""
strokes = [
    (("Acrylics", "Dry Brush"), (90, 60, 40)),
    (("Sumi-e", "Digital Sumi-e"), (20, 20, 20)),
    (("Blenders", "Soft Blender Stump"), (255, 1, 1)),
]
out = ["script_version_number version 10", 'artist_name ""', "start_random 1 2"]
for k, (v, c) in enumerate(strokes):
    out.append(f'variant "Painter Brushes" "{v[0]}" "{v[1]}"')
    out.append("max_size_slider 48.00000")
    out.append(f"color red {c[0]} green {c[1]} blue {c[2]}")
    if k == 0:
        out.append(
            'new_3 "a" width 528 height 400 resolution 72.00000 width_unit 1 height_unit 1 '
            "resolution_unit 1 paper_color red 128 green 128 blue 128 movie 0 frames 1"
        )
    out.append("stroke_start")
    for i in range(201):
        out.append(
            f"pnt x {64 + 2 * i:.2f} y {70 + k * 120:.2f} time {1000 + 10 * i} "
            "prs 1.00 tlt 0.00 brg 0.00 whl 1.00 rot 0.00"
        )
    out.append("stroke_end")
print("\n".join(out))
