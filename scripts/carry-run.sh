#!/usr/bin/env bash
# Carry an unfinished run to another machine: copy what `talus run --resume` needs, and no
# more, from RUN_DIR to DEST (which is replaced).
#
#   scripts/carry-run.sh RUN_DIR DEST [LOG...]
#   ... on the other machine:  cp -r DEST NEWDIR && talus run --resume NEWDIR --threads 2
#
# What travels: scene.toml (its hash binds the checkpoint), the newest checkpoint,
# pieces.csv (the ledger, so the summary's wall_seconds and the cost per piece stay
# accounted for), status.json, history.csv, a DEM run's settled packing
# (dem-packing-*.bin), and any LOG files given (the progress logs of the pieces). The frames
# stay where they were written; the finished run's frames.pvd lists them all, so only the
# frames written after the carry are present on the other machine.
#
# Stop the run first (SIGTERM writes a checkpoint at the current step and exits): a
# running process would write a newer checkpoint after the copy.
set -euo pipefail
if [ $# -lt 2 ]; then
    echo "usage: $0 RUN_DIR DEST [LOG...]" >&2
    exit 2
fi
run=$1 dest=$2
shift 2
if [ ! -f "$run/scene.toml" ] || [ ! -d "$run/checkpoints" ]; then
    echo "error: $run is not a run directory with checkpoints (scene.toml, checkpoints/)" >&2
    exit 1
fi
if grep -q '"status": "running"' "$run/status.json" 2>/dev/null; then
    echo "warning: $run/status.json says running: stop the run (kill -TERM) before carrying it" >&2
fi
newest=$(ls "$run/checkpoints"/step_*.ckpt 2>/dev/null | sort | tail -n1)
if [ -z "$newest" ]; then
    echo "error: no checkpoint in $run/checkpoints" >&2
    exit 1
fi
rm -rf "$dest"
mkdir -p "$dest/checkpoints"
cp "$newest" "$dest/checkpoints/"
for f in scene.toml status.json history.csv pieces.csv; do
    if [ -f "$run/$f" ]; then cp "$run/$f" "$dest/"; fi
done
for f in "$run"/dem-packing-*.bin; do
    if [ -f "$f" ]; then cp "$f" "$dest/"; fi
done
for log in "$@"; do
    cp "$log" "$dest/"
done
echo "carried $(basename "$newest") of $run to $dest ($(du -sh "$dest" | cut -f1))"
