import sys
presets=[("Oils","Round Camelhair"),("Acrylics","Opaque Acrylic"),("Impasto","Opaque Round")]
cols=[(230,20,20),(20,40,230),(250,220,0)]
W,H=760,240*len(presets)
out=["script_version_number version 10",'artist_name ""',"start_random 1 2"]
first=True
y=30
for pi,pr in enumerate(presets):
    x=20
    for w in [8,24,64]:
        for c in cols:
            out.append(f'variant "Painter Brushes" "{pr[0]}" "{pr[1]}"')
            out.append(f"max_size_slider {w}.00000")
            out.append(f"color red {c[0]} green {c[1]} blue {c[2]}")
            if first:
                out.append(f'new_3 "a" width {W} height {H} resolution 72.00000 width_unit 1 height_unit 1 resolution_unit 1 paper_color red 128 green 128 blue 128 movie 0 frames 1')
                first=False
            out.append("stroke_start")
            yy=y+pi*150+(cols.index(c))*(w+10)*0.5+ (0 if w<64 else 0)
            for i in range(0,41):
                out.append(f"pnt x {x+i*2.0:.2f} y {pi*240+40+cols.index(c)*max(w+8,20):.2f} time {1000+10*i} prs 1.00 tlt 0.00 brg 0.00 whl 1.00 rot 0.00")
            out.append("stroke_end")
        x+=100+w*2
print("\n".join(out))
