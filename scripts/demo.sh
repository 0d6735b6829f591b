#!/usr/bin/env bash
# The demo: vro, ekf and ekf-fr on the sample dataset the build generated, then the
# ATE / RPE / EPEN table of the three against its ground truth.
#   scripts/demo.sh BUILD_DIR
set -euo pipefail
build=${1:-build}
bin="$build/apps/ekfslam"
data="$build/demo/sample"
out="$build/demo/runs"

echo "== dataset =="
"$bin" info "$data"
echo
rm -rf "$out"
printf '%-8s %10s %14s %15s %8s %7s %9s\n' method "ATE [m]" "RPE [m/s]" "RPE [deg/s]" "EPEN %" resets "ms/frame"
for method in vro ekf ekf-fr; do
  "$bin" run "$data" --method "$method" --seed 0 --out "$out/$method" > "$out.$method.log"
  metrics=$("$bin" eval --gt "$data/groundtruth.txt" --est "$out/$method/trajectory.txt")
  # the number after "KEY:" on its line
  value() { awk -v key="$1" 'index($0, key) == 1 { split(substr($0, length(key) + 1), f, " "); print f[1]; exit }' <<< "$metrics"; }
  resets=$(grep -o '^[0-9]* resets' "$out.$method.log" | awk '{print $1}' || true)
  ms=$(grep -o '[0-9.]* ms/frame' "$out.$method.log" | awk '{print $1}')
  printf '%-8s %10s %14s %15s %8s %7s %9s\n' "$method" "$(value 'ATE rmse:')" \
    "$(value 'RPE trans rmse:')" "$(value 'RPE rot rmse:')" "$(value 'EPEN:')" "${resets:--}" "$ms"
  rm -f "$out.$method.log"
done
echo
echo "outputs (trajectory.txt, log.jsonl, summary.json per method): $out/"
