#!/usr/bin/env bash
# Measure what the quick presets cost on this machine and how the step cost grows with the
# particle count; prints the README's markdown tables. Usage:
#   scripts/cost-table.sh [THREADS]        (default 2; needs python3 for the JSON)
# Run it on a quiet machine: other load inflates every wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
threads="${1:-2}"
cargo build --release --quiet
bin=target/release/talus
out=$(mktemp -d)
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| preset | particles | steps | simulated t_f [s] | wall time [s] | particle-steps/s |"
echo "|---|---|---|---|---|---|"
for s in scenes/quick-*.toml; do
  name=$(basename "$s" .toml)
  if "$bin" run "$s" --out "$out/$name" --threads "$threads" --quiet > /dev/null 2> "$out/$name.err"; then
    python3 - "$out/$name/summary.json" "$name" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
ps = s["particles"] * s["steps"] / s["wall_seconds"]
print(f"| {sys.argv[2]} | {s['particles']} | {s['steps']} | {s['simulated_seconds']:.3f} | {s['wall_seconds']:.1f} | {ps:.3g} |")
PY
  else
    echo "| $name | – | – | – | failed: $(tail -1 "$out/$name.err") | – |"
  fi
done
echo
echo "| solver | size | particles | particle-steps/s (1 thread) | particle-steps/s ($threads threads) |"
echo "|---|---|---|---|---|"
# SPH at three sizes of the paper's lattice; DEM on the LAMMPS peer's settled a = 0.55 column
# (other DEM sizes would pluviate a paper column first: minutes to hours).
for method in sph dem; do
  for a in 0.55 2 5.5; do
    if [ "$method" = dem ] && [ "$a" != 0.55 ]; then continue; fi
    steps=$([ "$method" = sph ] && echo 100 || echo 5000)
    one=$("$bin" bench "$method" --aspect "$a" --steps "$steps" --threads 1 --json)
    two=$("$bin" bench "$method" --aspect "$a" --steps "$steps" --threads "$threads" --json)
    python3 - "$method" "$a" "$one" "$two" <<'PY'
import json, sys
one, two = json.loads(sys.argv[3]), json.loads(sys.argv[4])
print(f"| {sys.argv[1]} | paper a = {sys.argv[2]} | {one['particles']} | {one['particle_steps_per_second']:.3g} | {two['particle_steps_per_second']:.3g} |")
PY
  done
done
echo
echo "| paper preset | particles | estimated steps | particle-steps/s ($threads threads) | projected wall time [h] |"
echo "|---|---|---|---|---|"
# What the paper presets would cost: talus check's estimate (particles x steps to the estimated
# t_f) over the rate measured on the same column (SPH: the preset's own lattice; DEM: the settled
# a = 0.55 column for all three, since the rate per particle-step barely depends on size).
dem_rate=$("$bin" bench dem --aspect 0.55 --steps 5000 --threads "$threads" --json)
for s in scenes/paper-*.toml; do
  chk=$("$bin" check "$s" --json)
  a=$(python3 -c 'import json,sys; print(json.loads(sys.argv[1])["scene"].split("-a")[1])' "$chk")
  if [[ "$s" == *paper-sph-* ]]; then
    rate=$("$bin" bench sph --aspect "$a" --steps 100 --threads "$threads" --json)
  else
    rate=$dem_rate
  fi
  python3 - "$chk" "$rate" <<'PY'
import json, sys
c, r = json.loads(sys.argv[1]), json.loads(sys.argv[2])
ps = r["particle_steps_per_second"]
print(f"| {c['scene']} | {c['particles']} | {c['estimated_steps']} | {ps:.3g} | {c['estimated_particle_steps'] / ps / 3600:.2g} |")
PY
done
echo
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
rm -rf "$out"
