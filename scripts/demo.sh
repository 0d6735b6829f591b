#!/usr/bin/env bash
# The demo: simulates one indoor loop of the paper (paper-indoor-7, 16.45 m, SR4000-class
# ToF frames with ground truth), runs vro, ekf and ekf-fr on it once each and prints their
# EPEN / ATE / RPE table and writes their HTML report.
#   scripts/demo.sh BUILD_DIR
set -euo pipefail
build=${1:-build}
bin="$build/apps/ekfslam"
data="$build/demo/paper-indoor-7"
out="$build/demo/runs"

echo "== simulating the loop =="
rm -rf "$data" "$out"
"$bin" simulate --scenario paper-indoor-7 --seed 0 --out "$data"
echo
"$bin" info "$data"
echo
mkdir -p "$out"
printf '%-8s %8s %10s %14s %15s %7s %9s\n' method "EPEN %" "ATE [m]" "RPE [m/s]" "RPE [deg/s]" resets "ms/frame"
for method in vro ekf ekf-fr; do
  "$bin" run "$data" --method "$method" --seed 0 --out "$out/$method" > "$out/$method.log"
  metrics=$("$bin" eval --gt "$data/groundtruth.txt" --est "$out/$method/trajectory.txt")
  # the number after "KEY:" on its line
  value() { awk -v key="$1" 'index($0, key) == 1 { split(substr($0, length(key) + 1), f, " "); print f[1]; exit }' <<< "$metrics"; }
  resets=$(grep -o '^[0-9]* resets' "$out/$method.log" | awk '{print $1}' || true)
  ms=$(grep -o '[0-9.]* ms/frame' "$out/$method.log" | awk '{print $1}')
  printf '%-8s %8s %10s %14s %15s %7s %9s\n' "$method" "$(value 'EPEN:')" "$(value 'ATE rmse:')" \
    "$(value 'RPE trans rmse:')" "$(value 'RPE rot rmse:')" "${resets:--}" "$ms"
  rm -f "$out/$method.log"
done
"$bin" report "$out/vro" "$out/ekf" "$out/ekf-fr" --title "ekfslam demo: paper-indoor-7" \
  --out "$out/report.html" > /dev/null
echo
echo "dataset (ToF folder with groundtruth.txt): $data/"
echo "outputs (trajectory.txt, log.jsonl, summary.json per method): $out/"
echo "report (open in a browser): $out/report.html"
