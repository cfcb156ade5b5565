#!/usr/bin/env bash
# Renders the two temporal-coherence workloads (Spot turntable, Cesium Man walk) as a
# normal render and as the two incoherent baselines, then measures each with
# `impasto coherence`. Prints one summary line per render and writes JSON under
# out/coherence/. Usage: scripts/coherence.sh [FRAMES]   (default 1-48)
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-1-48}
bin=${IMPASTO:-target/release/impasto}
for shot in ${SHOTS:-spot walk}; do
  for mode in none reseed shower-door; do
    name=$([ "$mode" = none ] && echo normal || echo "$mode")
    out="out/coherence/$shot/$name.####.exr"
    "$bin" render "scenes/coherence-$shot.toml" --frames "$frames" --out "$out" --baseline "$mode" --quiet
    "$bin" coherence "$out" --frames "$frames" --json > "out/coherence/$shot-$name.json"
    python3 - "$shot" "$name" "out/coherence/$shot-$name.json" <<'PY'
import json, sys
shot, name, path = sys.argv[1:]
d = json.load(open(path))  # impasto coherence --json: a SequenceReport
pairs = d["pairs"]
err, pop = d["mean_warping_error"], d["max_popping_fraction"]  # null: no pixel compared
err = "n/a" if err is None else f"{err:.6f}"
pop = "n/a" if pop is None else f"{100 * pop:.3f}%"
print(f"{shot:5} {name:12} mean warping error {err}  max popping {pop} of compared pixels  ({len(pairs)} pairs)")
PY
  done
done
