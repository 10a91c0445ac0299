#!/usr/bin/env bash
# Regenerates the simulator figures of docs/simulator.md (docs/figures/sim_*.png and the matching
# crops of real AOT frames, aot_*.png): renders the first frame of a few scenarios at the full
# 3296x2472 and cuts thumbnails and crops with ImageMagick (Debian: imagemagick).
# Usage: scripts/sim-figures.sh [path/to/aotrack]   (default build/bin/aotrack)
set -euo pipefail
cd "$(dirname "$0")/.."
AOTRACK=${1:-build/bin/aotrack}
OUT=docs/figures
AOT=../shared/data/aot
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
command -v convert >/dev/null || { echo "sim-figures: needs ImageMagick's convert" >&2; exit 1; }

render() {  # scenario-name -> $TMP/<name>
  "$AOTRACK" sim "config/scenarios/$1.yaml" --out "$TMP/$1" --duration 0.001 --quiet >/dev/null
}
# Pixel of intruder $3 in camera $2 of sequence $1 at frame 0, as "u v" (rounded).
truth_px() {
  awk -F, -v c="$2" -v id="$3" 'NR > 1 && $1 == 0 && $2 == c && $4 == id {printf "%d %d\n", $5 + 0.5, $6 + 0.5}' \
    "$TMP/$1/truth/visibility.csv"
}
thumb() { convert "$1" -resize "$3" -strip "$2"; }
# crop IN OUT cx cy size zoom: a size x size crop centred at (cx, cy), magnified (nearest).
crop() {
  local x=$(( $3 - $5 / 2 )) y=$(( $4 - $5 / 2 ))
  convert "$1" -crop "${5}x${5}+${x}+${y}" +repage -filter point -resize "$(( $5 * $6 ))x" -strip "$2"
}

for s in H_crossing_terrain_heading_corrections B_headon_sky C_headon_terrain A_headon_sky; do
  render "$s"
done
H=$TMP/H_crossing_terrain_heading_corrections
thumb "$H/frames/right/000000.png" $OUT/sim_H_right.png 824x
thumb "$H/frames/left/000000.png" $OUT/sim_H_left.png 824x
thumb "$TMP/B_headon_sky/frames/left/000000.png" $OUT/sim_B_left.png 824x
thumb "$TMP/C_headon_terrain/frames/left/000000.png" $OUT/sim_C_left.png 824x
# The sun and the top of the ghost chain at full resolution.
read -r su sv < <(awk -F, 'NR > 1 && $1 == 0 && $2 == "right" {printf "%d %d\n", $7 + 0.5, $8 + 0.5}' "$H/truth/flare.csv")
crop "$H/frames/right/000000.png" $OUT/sim_H_sun_crop.png "$su" $(( sv + 300 )) 800 1
# Intruders at full resolution, magnified 4x.
read -r u v < <(truth_px A_headon_sky left A)
crop "$TMP/A_headon_sky/frames/left/000000.png" $OUT/sim_A_intruder_crop.png "$u" "$v" 96 4
read -r u v < <(truth_px C_headon_terrain left A)
crop "$TMP/C_headon_terrain/frames/left/000000.png" $OUT/sim_C_intruder_crop.png "$u" "$v" 96 4
read -r u v < <(truth_px H_crossing_terrain_heading_corrections left A)
crop "$H/frames/left/000000.png" $OUT/sim_H_intruder_crop.png "$u" "$v" 96 4

# Real AOT frames (2448x2048) for comparison: thumbnails and crops at the same scale.
thumb $AOT/sun_heli_a.png $OUT/aot_sun_heli_a.png 612x
thumb $AOT/sun_heli_b.png $OUT/aot_sun_heli_b.png 612x
thumb $AOT/mountains.png $OUT/aot_mountains.png 612x
crop $AOT/sun_heli_a.png $OUT/aot_sun_heli_a_sun_crop.png 720 650 800 1
crop $AOT/seq1_f1.png $OUT/aot_seq1_f1_heli_crop.png 1865 1015 384 1
crop $AOT/sun_coast.png $OUT/aot_sun_coast_object_crop.png 2185 1365 96 4
ls -l $OUT/sim_*.png $OUT/aot_*.png
