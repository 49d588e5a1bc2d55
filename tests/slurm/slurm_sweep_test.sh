#!/usr/bin/env bash
# `mavex sweep --emit slurm` under a real Slurm (Debian 12's slurm-wlm 22.05): a one-node cluster
# of this machine (munged, slurmctld, slurmd with a generated slurm.conf, all in a temporary
# folder, as root), a small sweep submitted with sbatch, one task made to fail and resubmitted,
# the summaries compared with those of `mavex sweep --jobs 2`, and `mavex report` of the folder.
# Every daemon it started is stopped when it ends, whatever happens; the test fails if any is left.
#   slurm_sweep_test.sh MAVEX SOURCE_DIR
# Exit 0: passed; 77: skipped (not root). Slurm missing fails it: scripts/setup.sh test installs it.
set -uo pipefail

mavex="$1"
source_dir="$2"
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "starting slurmctld, slurmd and munged needs root"
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol scancel python3 ps pkill setsid; do
  command -v "$tool" > /dev/null || { echo "FAILED: $tool is not installed (scripts/setup.sh test installs slurmctld, slurmd, slurm-client, munge, procps)"; exit 1; }
done

work="$(mktemp -d /tmp/mavex_slurm.XXXXXX)"
chmod 755 "$work"  # munged wants every folder above its socket searchable by all
export SLURM_CONF="$work/slurm.conf"
pids=()
failed=0
check() {  # check "what" command...: a failed check is reported and fails the test at the end
  local what="$1"
  shift
  if "$@"; then echo "ok: $what"; else echo "FAILED: $what"; failed=1; fi
}

# wait_for SECONDS command...: polls every 0.5 s; false when the time ran out.
wait_for() {
  local deadline=$((SECONDS + $1))
  shift
  until "$@"; do
    [ "$SECONDS" -ge "$deadline" ] && return 1
    sleep 0.5
  done
}

ours() { ps -eo pid=,stat=,args= | awk -v work="$work" '$2 !~ /^Z/ && !/awk/ && (index($0, work) || /slurmstepd/)'; }
no_live_steps() { ! ps -eo stat=,args= | awk '$1 !~ /^Z/ && /slurmstepd/ && !/awk/' | grep -q .; }
teardown() {
  local status=$?
  # A teardown runs to its end: a signal now (the watchdog's, a second Ctrl-C) would leave the
  # daemons running.
  trap '' INT TERM
  trap - EXIT
  pkill -P "$watchdog" 2> /dev/null  # its sleep; the watchdog then ends without signalling
  kill "$watchdog" 2> /dev/null
  scancel --quiet --user=root > /dev/null 2>&1 || true
  wait_for 20 no_live_steps || true  # the job steps end before slurmd, which reaps them
  # By the pids they wrote, too (should setsid have forked, $! would be setsid's).
  for file in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -s "$file" ] && pids+=("$(cat "$file")")
  done
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null; done
  for _ in $(seq 50); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2> /dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2> /dev/null; wait "$pid" 2> /dev/null; done
  # Nothing of ours may be left running: the daemons name the folder in their arguments, the job
  # steps are slurmstepd (a zombie, reaped by nobody in a container whose init does not, is none).
  local left
  left="$(ours)"
  if [ -n "$left" ]; then
    echo "FAILED: processes left after teardown:"
    echo "$left"
    pkill -KILL -f "$work|slurmstepd" 2> /dev/null
    status=1
  else
    echo "ok: no slurmctld, slurmd, slurmstepd or munged of this test is left"
  fi
  if [ "$status" -ne 0 ]; then
    for log in "$work"/log/* "$work"/munge/munged.log; do [ -f "$log" ] && { echo "--- $log"; tail -20 "$log"; }; done
  fi
  rm -rf "$work"
  exit "$status"
}
limit_s="${MAVEX_SLURM_TEST_LIMIT_S:-240}"
trap teardown EXIT
trap 'echo "FAILED: interrupted, or out of time ($limit_s s)"; exit 1' INT TERM
# The daemons run in sessions of their own (setsid), so a signal to this test's process group
# (timeout(1), a terminal's Ctrl-C) reaches only the test, whose teardown then stops them in
# order: jobs, then daemons. A watchdog ends the test well before ctest's TIMEOUT (300 s) would
# kill it without a teardown. `&&`: the sleep killed at teardown must not signal the test.
(sleep "$limit_s" && kill -TERM $$) > /dev/null 2>&1 < /dev/null &  # holds no pipe ctest waits on
watchdog=$!

# A free TCP port (none listening on it), from a range no daemon here uses by default.
free_port() {
  local port
  for port in $(seq "$1" "$(($1 + 200))"); do
    if ! (ss -Htln 2> /dev/null || netstat -tln 2> /dev/null) | grep -q ":$port\b"; then echo "$port"; return; fi
  done
  echo "$1"
}

# --- the cluster ---------------------------------------------------------------------------
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
mungekey --create --keyfile="$work/munge/munge.key" --bits=1024 || exit 1
chmod 600 "$work/munge/munge.key"
setsid munged --foreground --socket="$work/munge/socket" --key-file="$work/munge/munge.key" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" > "$work/log/munged.out" 2>&1 < /dev/null &
pids+=($!)
wait_for 10 test -S "$work/munge/socket" || { echo "FAILED: munged did not start"; exit 1; }

host="$(hostname -s)"
ctld_port="$(free_port 36817)"
slurmd_port="$(free_port $((ctld_port + 1)))"
cat > "$SLURM_CONF" << EOF
# Written by $0: a one-node cluster of this machine for one test.
ClusterName=mavextest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ReturnToService=2
MinJobAge=3600
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
# Their output goes to files: a daemon holding the test's stdout would keep ctest waiting.
setsid slurmctld -D -i -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 < /dev/null &
pids+=($!)
setsid slurmd -D -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 < /dev/null &
pids+=($!)
node_idle() { [ "$(sinfo --noheader --format=%T 2> /dev/null)" = "idle" ]; }
wait_for 60 node_idle || { echo "FAILED: the node did not become idle"; sinfo; exit 1; }
echo "ok: one-node cluster up ($host, ports $ctld_port/$slurmd_port)"

# --- the sweep under Slurm --------------------------------------------------------------------
sweep="$work/sweep.yaml"
cat > "$sweep" << EOF
name: slurm_test
base: $source_dir/tests/data/configs/two_rooms_run.yaml
axes:
  map.type: [octree, block]
  seed: [1..3]
EOF
out="$work/slurm_runs"
# One run is made to fail through MAVEX= (the job list's executable can be swapped).
cat > "$work/failing_mavex" << EOF
#!/bin/bash
case " \$* " in *"/runs/block-seed2 "*) echo "made to fail by the test" >&2; exit 1 ;; esac
exec "$mavex" "\$@"
EOF
chmod +x "$work/failing_mavex"

export MAVEX_PLUGIN_PATH=
"$mavex" sweep "$sweep" --out "$out" --emit slurm --jobs 2 > "$work/emit.txt" || { cat "$work/emit.txt"; exit 1; }
check "the job list has one line a run" test "$(wc -l < "$out/jobs.txt")" -eq 6
job="$(sbatch --parsable --export=ALL,MAVEX="$work/failing_mavex" "$out/slurm.sbatch")" || exit 1
job="${job%%;*}"
queue_empty() { [ -z "$(squeue --noheader --jobs="$1" 2> /dev/null)" ]; }
check "the array of 6 ran within 180 s" wait_for 180 queue_empty "$job"
states="$(scontrol show job "$job" --oneliner 2> /dev/null)"
task_state() { grep -o "ArrayTaskId=$1 .*JobState=[A-Z]*" <<< "$states" | grep -o "JobState=[A-Z]*$"; }
task_of() { grep -n -F -e "/runs/$1'" -e "/runs/$1 " "$out/jobs.txt" | cut -d: -f1; }
failing_task="$(task_of block-seed2)"
check "the failing run's task is FAILED in Slurm" test "$(task_state "$failing_task")" = "JobState=FAILED"
completed="$(grep -o "JobState=COMPLETED" <<< "$states" | wc -l)"
check "the other 5 tasks are COMPLETED" test "$completed" -eq 5
check "Slurm's output landed in OUT/slurm/" test "$(ls "$out/slurm" | grep -c "^${job}_[0-9]*\.out$")" -eq 6
"$mavex" sweep "$sweep" --out "$out" --dry-run > "$work/dry.txt"
check "mavex sweep sees 5 complete and 1 to run" grep -q "6 runs (5 complete, 1 to run" "$work/dry.txt"
check "... and that one is block-seed2" grep -Eq "^  [a-z]+ +block-seed2 " <(grep -v "complete " "$work/dry.txt")

# A second emit lists only what is left; submitted as is, it completes the sweep.
"$mavex" sweep "$sweep" --out "$out" --emit slurm > "$work/emit2.txt" || { cat "$work/emit2.txt"; exit 1; }
check "the second job list has the one run left" test "$(wc -l < "$out/jobs.txt")" -eq 1
check "... and its array one task" grep -q "^#SBATCH --array=1-1$" "$out/slurm.sbatch"
job2="$(sbatch --parsable "$out/slurm.sbatch")" || exit 1
job2="${job2%%;*}"
check "the resubmission ran within 60 s" wait_for 60 queue_empty "$job2"
check "... and completed" grep -q "JobState=COMPLETED" <(scontrol show job "$job2" --oneliner)
"$mavex" sweep "$sweep" --out "$out" --dry-run > "$work/dry2.txt"
check "now every run is complete" grep -q "6 runs (6 complete, 0 to run" "$work/dry2.txt"

# --- the same sweep without Slurm: the same summaries, wall times aside ----------------------
direct="$work/direct_runs"
"$mavex" sweep "$sweep" --out "$direct" --jobs 2 > "$work/direct.txt" 2>&1 || { cat "$work/direct.txt"; exit 1; }
same_summaries() {
  python3 - "$out/runs" "$direct/runs" << 'EOF'
import json, os, sys
wall = {"wall_time_s", "mission_time_with_planning_s", "planning_ms", "path_planning_ms", "real_time_factor", "wall_ms",
        "files"}  # files: iterations.csv holds wall times, so its bytes vary
a, b = sys.argv[1], sys.argv[2]
runs = sorted(os.listdir(a))
ok = runs == sorted(os.listdir(b)) and len(runs) == 6
for run in runs:
    x, y = (json.load(open(os.path.join(d, run, "summary.json"))) for d in (a, b))
    x, y = ({k: v for k, v in s.items() if k not in wall} for s in (x, y))
    if x != y:
        ok = False
        print(run, "differs:", sorted(k for k in x.keys() | y.keys() if x.get(k) != y.get(k)))
sys.exit(0 if ok else 1)
EOF
}
check "the 6 summaries equal those of mavex sweep --jobs 2" same_summaries

# --- the report of the folder ----------------------------------------------------------------
"$mavex" report "$out" --out "$work/report" --no-plots > "$work/report.txt" 2>&1 || { cat "$work/report.txt"; exit 1; }
check "mavex report writes its tables" test -s "$work/report/report.md" -a -s "$work/report/summary.csv" -a -s "$work/report/runs.csv"
check "... with the 6 runs in 2 groups" grep -q "6 runs in 2 groups" "$work/report.txt"

exit "$failed"
