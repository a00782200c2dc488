#!/usr/bin/env bash
# Slurm for real: starts munged, slurmctld and slurmd (one node, loopback only, their own config,
# state and sockets in a temp folder; stopped on exit), submits docs/farms.md's job array from a
# project folder and checks the 24 frames equal a single-process run byte for byte, that each
# task's log has one line per frame, and that re-submitting two tasks (--array=3,5) rewrites
# exactly their frames. Skipped (exit 77, with the reason) when slurm-wlm/munge are not installed
# and cannot be (root or password-less sudo: apt-get), or when the daemons do not start.
#   usage: slurm.sh MOBRENDER SOURCE_DIR SHARED_DIR
set -u
bin="$1"; src="$2"
pass=0; fail=0
ok()   { pass=$((pass+1)); }
bad()  { echo "FAIL $*"; fail=$((fail+1)); }
skip() { echo "SKIP: $*"; exit 77; }

# ---- the packages: slurm-wlm (slurmctld, slurmd, sbatch…) and munge
export PATH="$PATH:/usr/sbin:/sbin"
tools=(munged munge unmunge slurmctld slurmd sbatch squeue scontrol sinfo scancel)
missing_tools() { local t; for t in "${tools[@]}"; do command -v "$t" >/dev/null 2>&1 || return 0; done; return 1; }
if missing_tools; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    sudo -n true 2>/dev/null || skip "slurm-wlm and munge are not installed and cannot be (not root, no password-less sudo): apt-get install slurm-wlm munge"
    sudo="sudo -n"
  fi
  echo "installing slurm-wlm munge (apt-get; bounded to 5 minutes)"
  export DEBIAN_FRONTEND=noninteractive
  # a service that the package would start (no policy-rc.d in a container) is not ours to stop:
  # the test starts its own daemons, with their own config, whatever the package did
  timeout 300 $sudo apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null 2>&1 ||
    { timeout 120 $sudo apt-get update -qq >/dev/null 2>&1 &&
      timeout 300 $sudo apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null 2>&1; } ||
    skip "apt-get install slurm-wlm munge failed (offline, or the package database is locked)"
  missing_tools && skip "slurm-wlm and munge were installed but some of ${tools[*]} are missing"
fi

work="$(mktemp -d)"
chmod 755 "$work"
pids=()
job=""
cleanup() {
  [ -n "$job" ] && scancel "$job" >/dev/null 2>&1
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT

# ---- munge: its own key, socket, pid, log and seed files
md="$work/munge"
mkdir -p "$md" && chmod 755 "$md"
head -c 1024 /dev/urandom > "$md/munge.key" && chmod 400 "$md/munge.key"
munged -F --force --key-file="$md/munge.key" --socket="$md/socket" --pid-file="$md/munged.pid" \
  --log-file="$md/munged.log" --seed-file="$md/munged.seed" > "$md/out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$md/socket" ] && break; sleep 0.2; done
echo x | munge -S "$md/socket" 2>/dev/null | unmunge -S "$md/socket" >/dev/null 2>&1 ||
  skip "munged did not start: $(tail -c 400 "$md/out" 2>/dev/null)"

# ---- two free loopback ports (a port that answers is taken)
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() { local p; for _ in $(seq 50); do p=$((20000 + RANDOM % 40000)); port_free "$p" && { echo "$p"; return; }; done; echo 0; }
ctld_port=$(pick_port); d_port=$(pick_port)
[ "$ctld_port" = "$d_port" ] && d_port=$((ctld_port + 1))

# ---- slurm.conf: one node "mrnode" on 127.0.0.1 with 16 CPUs (config_overrides: more than the
# machine has, so the 8 two-CPU tasks of the array run at once), no cgroups, no accounting
host="$(uname -n)"; host="${host%%.*}"
user="$(id -un)"
sd="$work/slurm"
mkdir -p "$sd/state" "$sd/spool" && chmod 755 "$sd"
export SLURM_CONF="$sd/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=mobrender-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$md/socket
SlurmUser=$user
SlurmdUser=$user
StateSaveLocation=$sd/state
SlurmdSpoolDir=$sd/spool
SlurmctldPidFile=$sd/slurmctld.pid
SlurmdPidFile=$sd/slurmd.pid
SlurmctldLogFile=$sd/slurmctld.log
SlurmdLogFile=$sd/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SchedulerParameters=sched_min_interval=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
InactiveLimit=0
KillWait=5
Waittime=0
NodeName=mrnode NodeAddr=127.0.0.1 CPUs=16 State=UNKNOWN
PartitionName=test Nodes=mrnode Default=YES MaxTime=10 State=UP
EOF
slurmctld -D -f "$SLURM_CONF" > "$sd/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N mrnode -f "$SLURM_CONF" > "$sd/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 60); do
  state="$(sinfo -h -N -o %t 2>/dev/null)"
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || skip "slurmctld + slurmd did not bring node mrnode up (state '$state'): $(tail -n 3 "$sd/slurmctld.log" "$sd/slurmd.log" 2>/dev/null | head -c 800)"
echo "slurm: controller on 127.0.0.1:$ctld_port, node mrnode up"

# wait_job ID SECONDS: until no task of the job is queued or running; then every task COMPLETED
wait_job() {
  local id="$1" left=$(( $2 * 2 ))
  while [ -n "$(squeue -h -j "$id" 2>/dev/null)" ] && [ "$left" -gt 0 ]; do sleep 0.5; left=$((left - 1)); done
  if [ "$left" -le 0 ]; then
    bad "job $id still queued or running after $2 s: $(squeue -j "$id" 2>&1 | head -c 600)"
    scancel "$id" >/dev/null 2>&1
    return 1
  fi
  local states
  states="$(scontrol -o show job "$id" 2>/dev/null | grep -oE 'JobState=[A-Z_]+' | sort | uniq -c | tr -s ' ' | tr '\n' ';')"
  echo "job $id: $states"
  printf '%s' "$states" | grep -vq "JobState=COMPLETED" && { bad "job $id: not every task completed: $states"; return 1; }
  return 0
}

# ---- a project folder as docs/farms.md assumes (build/, scenes/, scripts/), so the commands
# below are the documented ones; only --size 48x36 --spp 1 is added, to keep the test small
proj="$work/proj"
mkdir -p "$proj"
ln -s "$(cd "$(dirname "$bin")" && pwd)" "$proj/build"
ln -s "$src/scenes" "$proj/scenes"
mkdir -p "$proj/scripts" && cp -R "$src/scripts/farm" "$proj/scripts/" # a copy: its ../../build is $proj/build
[ "$(basename "$bin")" = mobrender ] || export MOBRENDER="$bin"
cd "$proj" || exit 1
tiny=(--size 48x36 --spp 1)

# ---- 1. the documented job array: the default scene's 24-frame turntable as 8 tasks
mkdir -p out && job="$(sbatch --parsable --array=0-7 scripts/farm/slurm-render.sbatch 8 scenes/default.json --frames 0-23 "${tiny[@]}" 2> "$work/sbatch.err")"
job="${job%%;*}"
if [ -z "$job" ]; then
  bad "sbatch refused the job: $(head -c 600 "$work/sbatch.err")"
else
  wait_job "$job" 180 && ok
fi
"$bin" --quiet render scenes/default.json --frames 0-23 "${tiny[@]}" -o "$work/one/pup.####.png" || bad "single-process run"
n1=$(ls out/default 2>/dev/null | wc -l); n2=$(ls "$work/one" | wc -l)
[ "$n1" -eq 24 ] && [ "$n2" -eq 24 ] && ok || bad "expected 24 frames, got $n1 (Slurm) and $n2 (single run)"
diffs=0
for f in "$work/one"/*.png; do cmp -s "$f" "out/default/$(basename "$f")" || { bad "$(basename "$f") differs between Slurm and the single run"; diffs=1; }; done
[ "$diffs" -eq 0 ] && ok
# each task's log: one "frame F (i/3): FILE" line for each of its frames K, K+8, K+16
for k in $(seq 0 7); do
  log="out/slurm-${job}_$k.log"
  got="$(grep -oE '^frame [0-9]+ \([0-9]+/3\): out/default/pup\.[0-9]{4}\.png' "$log" 2>/dev/null | awk '{print $2}' | tr '\n' ' ')"
  [ "$got" = "$k $((k + 8)) $((k + 16)) " ] && ok || bad "task $k's log names frames '$got', expected '$k $((k + 8)) $((k + 16))': $(head -c 400 "$log" 2>/dev/null)"
done

# ---- 2. re-submitting only failed tasks: shards 3 and 5 lose their frames and are re-run;
# every frame is again the single run's, and only theirs were rewritten. The survivors are
# stamped with an old mtime first: a rewritten file has a new one (inode numbers do not tell:
# the file system may give a rewritten frame the inode its deleted predecessor had)
touch -d '2001-02-03 04:05:06' out/default/*.png
stamp="$(stat -c %Y out/default/pup.0000.png)"
for fr in 3 11 19 5 13 21; do rm -f "$(printf 'out/default/pup.%04d.png' "$fr")"; done
job="$(sbatch --parsable --array=3,5 scripts/farm/slurm-render.sbatch 8 scenes/default.json --frames 0-23 "${tiny[@]}" 2> "$work/sbatch.err")"
job="${job%%;*}"
if [ -z "$job" ]; then
  bad "sbatch --array=3,5 refused: $(head -c 600 "$work/sbatch.err")"
else
  wait_job "$job" 120 && ok
fi
diffs=0; kept=0
for f in "$work/one"/*.png; do
  b="$(basename "$f")"
  cmp -s "$f" "out/default/$b" || { bad "after --array=3,5: $b differs from the single run (or is missing)"; diffs=1; }
  [ "$(stat -c %Y "out/default/$b" 2>/dev/null)" = "$stamp" ] && kept=$((kept + 1))
done
[ "$diffs" -eq 0 ] && ok
[ "$kept" -eq 18 ] && ok || bad "--array=3,5 should rewrite 6 frames and keep 18, kept $kept"
ls out/slurm-"${job}"_3.log out/slurm-"${job}"_5.log >/dev/null 2>&1 && [ "$(ls out/slurm-"${job}"_*.log | wc -l)" -eq 2 ] \
  && ok || bad "--array=3,5 should run tasks 3 and 5 only: $(ls out)"

# ---- 3. --skip-existing: the whole array again after a kill (two frames gone, one cut short):
# only those three are rendered, the other 21 files stay as they are (the old mtime stamp)
if "$bin" render --help 2>/dev/null | grep -q -- '--skip-existing'; then
  touch -d '2001-02-03 04:05:06' out/default/*.png
  rm -f out/default/pup.0002.png out/default/pup.0017.png
  head -c 300 "$work/one/pup.0009.png" > out/default/pup.0009.png
  job="$(sbatch --parsable --array=0-7 scripts/farm/slurm-render.sbatch 8 scenes/default.json --frames 0-23 "${tiny[@]}" \
         --skip-existing 2> "$work/sbatch.err")"
  job="${job%%;*}"
  if [ -z "$job" ]; then
    bad "sbatch with --skip-existing refused: $(head -c 600 "$work/sbatch.err")"
  else
    wait_job "$job" 180 && ok
  fi
  diffs=0; kept=0
  for f in "$work/one"/*.png; do
    b="$(basename "$f")"
    cmp -s "$f" "out/default/$b" || { bad "after --skip-existing: $b differs from the single run (or is missing)"; diffs=1; }
    [ "$(stat -c %Y "out/default/$b" 2>/dev/null)" = "$stamp" ] && kept=$((kept + 1))
  done
  [ "$diffs" -eq 0 ] && ok
  [ "$kept" -eq 21 ] && ok || bad "--skip-existing should render 3 frames and keep 21, kept $kept"
  n_skip=$(cat out/slurm-"${job}"_*.log 2>/dev/null | grep -c 'is current, skipped')
  [ "$n_skip" -eq 21 ] && ok || bad "--skip-existing: the logs report $n_skip skipped frames, expected 21"
else
  echo "note: this mobrender has no --skip-existing yet: part 3 not run"
fi

echo "slurm: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
