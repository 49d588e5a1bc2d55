#!/usr/bin/env bash
# Kills runs at random moments and checks what each leaves (docs/reliability.md): a summary.json
# that is whole JSON or none; a result whose files hold the rows and bytes it vouches for; else
# `interrupted` or `error`. Random signals (KILL, INT, TERM, HUP) after random delays, and one
# run in eight into a folder another run is still writing.
#   scripts/chaos.sh MAVEX [RUNS (100)] [MAX_DELAY_S (3.0)] [SEED (1)]
# Prints one line per outcome and a tally; exits 1 if any run directory claims more than it holds.
set -euo pipefail

mavex="${1:?usage: scripts/chaos.sh MAVEX [RUNS] [MAX_DELAY_S] [SEED]}"
runs="${2:-100}"
max_delay="${3:-3.0}"
RANDOM="${4:-1}"
config="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/data/configs/two_rooms_run.yaml"
work="$(mktemp -d /tmp/mavex_chaos.XXXXXX)"
trap 'rm -rf "$work"' EXIT
signals=(KILL INT TERM HUP)

for ((i = 0; i < runs; i++)); do
  dir="$work/run$i"
  seed=$((RANDOM % 1000))
  delay="$(awk -v r="$RANDOM" -v m="$max_delay" 'BEGIN { printf "%.3f", r / 32767 * m }')"
  signal="${signals[$((RANDOM % ${#signals[@]}))]}"
  MAVEX_PLUGIN_PATH= "$mavex" run "$config" --seed "$seed" --set map.resolution_m=0.1 --out "$dir" > "$work/log$i" 2>&1 &
  pid=$!
  if ((i % 8 == 7)); then  # a second run into the same folder while the first writes it
    sleep 0.2
    MAVEX_PLUGIN_PATH= "$mavex" run "$config" --out "$dir" >> "$work/second$i" 2>&1 || true
  fi
  sleep "$delay"
  kill -s "$signal" "$pid" 2> /dev/null || true
  wait "$pid" 2> /dev/null || true
done

# /usr/bin/python3: Debian's, whatever python3 comes first on PATH.
/usr/bin/python3 - "$work" "$runs" << 'EOF'
import json, os, sys
work, runs = sys.argv[1], int(sys.argv[2])
tally, bad = {}, []
for i in range(runs):
    d = os.path.join(work, f"run{i}")
    second = os.path.join(work, f"second{i}")
    if os.path.exists(second):  # one of the two must have been refused (or found the run finished)
        logs = open(second).read() + open(os.path.join(work, f"log{i}")).read()
        if "another mavex run is writing this run directory" not in logs and "holds a finished run" not in logs:
            bad.append(f"run{i}: two runs wrote one folder: {logs[-300:]}")
    summary_file = os.path.join(d, "summary.json")
    if not os.path.exists(summary_file):
        state = "no summary (killed before it was written)"
    else:
        try:
            s = json.load(open(summary_file))
        except ValueError as e:
            bad.append(f"run{i}: summary.json is not whole JSON ({e})")
            continue
        state = s.get("termination", "?")
        if state in ("no_frontiers", "time_limit", "stuck", "interrupted"):
            for name, record in s.get("files", {}).items():
                data = open(os.path.join(d, name), "rb").read()
                rows = data.count(b"\n") - 1
                if len(data) != record["bytes"] or rows != record["rows"]:
                    bad.append(f"run{i}: {name} holds {rows} rows in {len(data)} bytes, "
                               f"summary.json vouches for {record['rows']} in {record['bytes']}")
        elif state != "error":
            bad.append(f"run{i}: termination '{state}'")
    tally[state] = tally.get(state, 0) + 1
for state, n in sorted(tally.items(), key=lambda x: -x[1]):
    print(f"{n:4d}  {state}")
for line in bad:
    print("BAD:", line)
print(f"chaos: {runs} runs killed, {len(bad)} run directories claim more than they hold")
sys.exit(1 if bad else 0)
EOF
