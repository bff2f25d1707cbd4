#!/usr/bin/env bash
# Cuts the first SECONDS (default 120) of an MR.CLAM dataset into DEST (default
# tests/data/mrclam6-excerpt): every file of the folder, same format, byte for byte the rows whose
# time is before the cut (comment lines and CRLF line ends kept). The cut is SECONDS after the
# earliest time stamp of any robot file. Landmark_Groundtruth.dat and Barcodes.dat are copied.
#   scripts/make-mrclam-excerpt.sh /tmp/mrclam/MRCLAM_Dataset6 [DEST] [SECONDS]
set -euo pipefail

usage() { echo "usage: $0 DATASET_FOLDER [DEST] [SECONDS]" >&2; exit 2; }
[[ $# -ge 1 && $# -le 3 ]] || usage
src=$1
dest=${2:-"$(cd "$(dirname "$0")/.." && pwd)/tests/data/mrclam6-excerpt"}
seconds=${3:-120}
[[ $seconds =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "$0: SECONDS '$seconds' is not a number" >&2; exit 2; }
for f in Barcodes.dat Landmark_Groundtruth.dat; do
  [[ -r $src/$f ]] || { echo "$0: $src/$f: cannot read (is this an MR.CLAM dataset folder?)" >&2; exit 2; }
done
shopt -s nullglob
robot_files=("$src"/Robot*_Odometry.dat "$src"/Robot*_Measurement.dat "$src"/Robot*_Groundtruth.dat)
[[ ${#robot_files[@]} -gt 0 ]] || { echo "$0: $src: no Robot*_*.dat files" >&2; exit 2; }

# The earliest time: the first data row (not '#') of each robot file.
start=$(awk '!/^[ \t]*#/ && NF > 0 { print $1; nextfile }' "${robot_files[@]}" | sort -g | head -n 1)
[[ -n $start ]] || { echo "$0: $src: robot files hold no data rows" >&2; exit 2; }
cut=$(awk -v s="$start" -v d="$seconds" 'BEGIN { printf "%.3f", s + d }')

mkdir -p "$dest"
cp "$src/Barcodes.dat" "$src/Landmark_Groundtruth.dat" "$dest/"
for f in "${robot_files[@]}"; do
  awk -v cut="$cut" '/^[ \t]*#/ || NF == 0 { print; next } ($1 + 0) < cut + 0 { print }' "$f" \
    > "$dest/$(basename "$f")"
done
echo "$dest: rows before $cut (the first $seconds s after $start)"
