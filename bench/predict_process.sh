#!/usr/bin/env bash
# Whole-process time of `smear predict` on the 20-layer, 200-station benchmark case
# (bench/data/bench20_*.json): median over N runs (default 50), JSON written to a file.
#   bash bench/predict_process.sh [SMEAR_EXE] [N]
# Uses hyperfine when installed (its median), else (or with NO_HYPERFINE=1) a Python loop
# timing each run around its fork and wait.
set -euo pipefail
cd "$(dirname "$0")/.."
exe="${1:-build/cli/smear}"
runs="${2:-50}"
[ -x "$exe" ] || { echo "predict_process: $exe not found (build first)" >&2; exit 2; }
strat=bench/data/bench20_stratigraphy.json
fault=bench/data/bench20_fault.json
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
cmd="$exe predict --strat $strat --fault $fault --uncalibrated --out $out/r.json --csv $out/s.csv"
$cmd  # fail early on bad input
echo "command: $cmd"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
if [ -z "${NO_HYPERFINE:-}" ] && command -v hyperfine >/dev/null 2>&1; then
  hyperfine -N --warmup 5 --runs "$runs" --export-json "$out/h.json" "$cmd" >/dev/null
  python3 - "$out/h.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["results"][0]
t = sorted(r["times"])
print(f"hyperfine: {len(t)} runs, median {1e3*r['median']:.2f} ms, mean {1e3*r['mean']:.2f} ms, "
      f"min {1e3*t[0]:.2f} ms, max {1e3*t[-1]:.2f} ms")
print(f"hyperfine: CPU time per run (mean) user {1e3*r['user']:.2f} ms + system {1e3*r['system']:.2f} ms "
      f"= {1e3*(r['user']+r['system']):.2f} ms")
PY
else
  # Python times each run from just before the fork to just after the wait: a `date +%s%N`
  # loop also counted starting `date` itself, which doubled the figure on a VM where any
  # process start costs milliseconds (helper review).
  python3 - "$runs" $cmd <<'PY'
import subprocess, sys, time
runs, cmd = int(sys.argv[1]), sys.argv[2:]
for _ in range(5):
    subprocess.run(cmd, check=True)
t = []
for _ in range(runs):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    t.append(time.perf_counter() - t0)
t.sort()
m = t[len(t) // 2] if len(t) % 2 else 0.5 * (t[len(t) // 2 - 1] + t[len(t) // 2])
print(f"python loop: {len(t)} runs, median {1e3*m:.2f} ms, min {1e3*t[0]:.2f} ms, max {1e3*t[-1]:.2f} ms")
PY
fi
