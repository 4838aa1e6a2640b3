#!/usr/bin/env bash
# The `slurm` test: a sweep of 2 x 2 cells x 2 seeds x 20 s submitted with --slurm to a real single-node Slurm
# (scripts/slurm-local), waited for through its merge job, and compared byte for byte with the same sweep run
# locally. Skips (exit 77) where Slurm cannot start, unless GSO_REQUIRE_SLURM=1 (as .ci/run sets it).
#   tests/slurm/slurm_test.sh GSO SOURCE_DIR
set -euo pipefail
gso=$1 src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/gso_slurm_test.XXXXXX")
sl=$work/slurm-local
cleanup() { "$src/scripts/slurm-local" stop "$sl" >/dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup EXIT

rc=0
env_line=$("$src/scripts/slurm-local" start "$sl") || rc=$?
if [ $rc -ne 0 ]; then
  if [ $rc -eq 77 ] && [ "${GSO_REQUIRE_SLURM:-0}" != 1 ]; then
    echo "SKIP: Slurm cannot start on this machine (above); CI runs this test with GSO_REQUIRE_SLURM=1"
    exit 77
  fi
  echo "FAIL: scripts/slurm-local start exited $rc" >&2
  exit 1
fi
eval "$env_line"
export SLURM_CONF

args=(sweep fig3_speed --grid reward.scale=1.5,3 --grid physics.contact.rolling_friction=0.05,0.1 --runs 2
      --set duration=20s)
SECONDS=0
"$gso" "${args[@]}" --out "$work/cluster" --slurm --max-parallel 2
merge_id=$(awk '/^merge job/ {print $3}' "$work/cluster/slurm/submitted.txt")
[ -n "$merge_id" ] || { echo "FAIL: no merge job id in submitted.txt" >&2; exit 1; }
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$merge_id" 2>/dev/null)" ] && break
  sleep 0.2
done
state=$(scontrol show job "$merge_id" | grep -o 'JobState=[A-Z]*' | head -n 1)
code=$(scontrol show job "$merge_id" | grep -o ' ExitCode=[0-9:]*' | head -n 1)
echo "merge job $merge_id: $state$code after ${SECONDS} s"
if [ "$state" != JobState=COMPLETED ] || [ "$code" != " ExitCode=0:0" ]; then
  echo "FAIL: the merge job did not complete; its log and the tasks':" >&2
  tail -n 20 "$work"/cluster/slurm/*.out >&2 || true
  exit 1
fi

"$gso" "${args[@]}" --out "$work/local" --jobs 2 2>/dev/null
# Everything but the run metadata's times and the Slurm logs is the same, byte for byte.
if ! diff -r -x meta.json -x timing.json -x slurm -x .locks "$work/local" "$work/cluster"; then
  echo "FAIL: the sweep through Slurm differs from the local one" >&2
  exit 1
fi
n=$(find "$work/cluster" -name trace.csv | wc -l)
[ "$n" -eq 8 ] || { echo "FAIL: $n traces, expected 8" >&2; exit 1; }
echo "PASS: 8 runs in 4 cells through Slurm, identical to the local sweep"
