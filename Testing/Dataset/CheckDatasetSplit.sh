#!/usr/bin/env bash
# A dataset split over processes is the single run, byte for byte (issue 14): shards run one after
# another or all at once into one folder, an MPI run, and runs killed part way (a shard, an MPI
# rank) whose rerun keeps what was finished and renders only the rest; and one process rendering
# several batches at once (--workers).
#   CheckDatasetSplit.sh SCENARIO VDRR_DATASET MANIFEST WORK [MPIRUN]
# SCENARIO: reference | workers | shards-in-turn | shards-at-once | slurm-array | mpi | mpi-bad-input | killed-shard |
#           killed-rank | merge | per-view-draws
set -euo pipefail
scenario=$1 dataset=$2 manifest=$3 work=$4 mpirun=${5:-}
reference=$work/reference
out=$work/$scenario
rm -rf "$out"
mkdir -p "$work"
fail() { echo "FAIL ($scenario): $*" >&2; exit 1; }

# mpirun on this machine only: loopback and shared memory, more ranks than cores allowed, as root
# too (CI's containers run as root).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpi() { "$mpirun" --oversubscribe --mca btl self,vader --mca oob_tcp_if_include lo "$@"; }

# The single run every split is compared with: made by the `reference` scenario (ctest's fixture
# Dataset.SplitReference, run before the others, so that it is never a stale binary's).
if [ "$scenario" = reference ]; then
  rm -rf "$reference"
  "$dataset" "$manifest" -o "$reference" --workers 1 >/dev/null 2>&1 || fail "the single run failed"
  echo "reference: $(($(wc -l <"$reference/index.csv") - 1)) images"
  exit 0
fi
[ -f "$reference/index.csv" ] || fail "no reference in $reference: run the scenario 'reference' first"

same() {
  diff -r "$reference" "$out" >/dev/null || { diff -rq "$reference" "$out" | head -5 >&2; fail "differs from the single run"; }
  echo "$scenario: identical to the single run"
}

# Wait until at least one item is finished in $out, then kill $1 (a pid) with SIGKILL.
kill_after_first_item() {
  local pid=$1
  for _ in $(seq 1 600); do
    if compgen -G "$out/tree-*/view-*/done" >/dev/null; then
      kill -9 "$pid" 2>/dev/null || true
      return 0
    fi
    sleep 0.05
  done
  fail "no item finished within 30 s"
}

case "$scenario" in
  workers)
    # Three batches at a time with a work unit each, then the default (one batch per core).
    for w in 3 0; do
      out=$work/$scenario-$w
      rm -rf "$out"
      "$dataset" "$manifest" -o "$out" --workers "$w" --threads 3 >/dev/null 2>&1 || fail "--workers $w failed"
      same
    done
    ;;
  shards-in-turn)
    for n in 1 2 3; do
      out=$work/$scenario-$n
      rm -rf "$out"
      for ((i = n - 1; i >= 0; i--)); do "$dataset" "$manifest" -o "$out" --shard "$i/$n" >/dev/null 2>&1; done
      same
    done
    ;;
  shards-at-once)
    pids=()
    for i in 0 1 2; do
      "$dataset" "$manifest" -o "$out" --shard "$i/3" >"$work/$scenario-$i.log" 2>&1 &
      pids+=($!)
    done
    for p in "${pids[@]}"; do wait "$p" || fail "a shard failed: $(cat "$work"/$scenario-*.log)"; done
    # Whichever finished last wrote the index; if two finished together, --merge writes it now.
    [ -f "$out/index.csv" ] || "$dataset" "$manifest" -o "$out" --merge >/dev/null
    same
    ;;
  slurm-array)
    # Data/Datasets/slurm-array.sbatch as Slurm runs it: an array 1-3, one task after another.
    sbatch_script=$(dirname "$0")/../../Data/Datasets/slurm-array.sbatch
    for id in 3 1 2; do
      SLURM_ARRAY_TASK_ID=$id SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=1 SLURM_CPUS_PER_TASK=1 \
        VDRR_DATASET=$dataset bash "$sbatch_script" "$manifest" "$out" >/dev/null 2>&1 || fail "array task $id failed"
    done
    same
    ;;
  mpi)
    mpi -np 3 "$dataset" "$manifest" -o "$out" >"$work/$scenario.log" 2>&1 || { cat "$work/$scenario.log" >&2; fail "mpirun failed"; }
    grep -q "rank 0: [0-9]* images ([0-9]* rendered, 0 kept)" "$work/$scenario.log" || fail "no summary from rank 0"
    same
    ;;
  mpi-bad-input)
    # A mistake is said once (by rank 0), not once per rank, and nothing is written.
    if mpi -np 3 "$dataset" "$manifest" -o "$out" --shard 1/2 >"$work/$scenario.log" 2>&1; then fail "mpirun exited 0"; fi
    said=$(grep -c "^vdrr-dataset: error: --shard: an MPI run hands out the items itself" "$work/$scenario.log" || true)
    [ "$said" = 1 ] || { cat "$work/$scenario.log" >&2; fail "the error was said $said times"; }
    grep -q "Segmentation\|signal" "$work/$scenario.log" && fail "a rank crashed: $(cat "$work/$scenario.log")"
    [ -e "$out" ] && fail "a refused run wrote $out"
    echo "$scenario: one line, nothing written"
    ;;
  killed-shard)
    "$dataset" "$manifest" -o "$out" --shard 0/1 >/dev/null 2>&1 &
    kill_after_first_item $!
    wait $! 2>/dev/null && fail "the killed shard exited 0"
    log=$("$dataset" "$manifest" -o "$out" 2>/dev/null)
    [[ "$log" =~ \(([0-9]+)\ rendered,\ ([0-9]+)\ kept\) ]] || fail "no summary: $log"
    [ "${BASH_REMATCH[2]}" -gt 0 ] || fail "the rerun kept nothing of the killed run: $log"
    echo "rerun: $log"
    same
    ;;
  killed-rank)
    mpi -np 3 "$dataset" "$manifest" -o "$out" >"$work/$scenario.log" 2>&1 &
    launcher=$!
    # Kill rank 1 (not the launcher) once an item is finished: mpirun ends the job.
    for _ in $(seq 1 600); do
      compgen -G "$out/tree-*/view-*/done" >/dev/null && break
      sleep 0.05
    done
    rank1=""
    for p in $(pgrep -f "$(basename "$dataset") $manifest" || true); do
      if { tr "\0" "\n" <"/proc/$p/environ"; } 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then rank1=$p; fi
    done
    [ -n "$rank1" ] || { wait $launcher || true; fail "rank 1 was gone before it could be killed (the run was too quick)"; }
    kill -9 "$rank1"
    wait $launcher && fail "mpirun exited 0 after a rank was killed"
    log=$(mpi -np 3 "$dataset" "$manifest" -o "$out" 2>/dev/null | grep "rank 0")
    [[ "$log" =~ \(([0-9]+)\ rendered,\ ([0-9]+)\ kept\) ]] || fail "no summary: $log"
    [ "${BASH_REMATCH[2]}" -gt 0 ] || fail "the rerun kept nothing of the killed run: $log"
    echo "rerun: $log"
    same
    ;;
  merge)
    "$dataset" "$manifest" -o "$out" --shard 0/2 >/dev/null 2>&1
    if msg=$("$dataset" "$manifest" -o "$out" --merge 2>&1); then fail "--merge with a shard missing exited 0"; fi
    [[ "$msg" == *"items are not finished (the first: tree-"* ]] || fail "unexpected message: $msg"
    [ -e "$out/index.csv" ] && fail "--merge wrote index.csv for an unfinished dataset"
    echo "merge refused: $msg"
    "$dataset" "$manifest" -o "$out" --shard 1/2 >/dev/null 2>&1
    rm "$out/index.csv"
    "$dataset" "$manifest" -o "$out" --merge >/dev/null
    same
    ;;
  per-view-draws)
    # A manifest that draws its imaging per view: no two views of a tree share their kVp and
    # exposure (index.csv's kvp and detector_quanta), every tree keeps its own patient
    # (anatomy_seed), and the run's manifest.json says so and runs again as it is, keeping all.
    awk -F, 'NR > 1 { key = $2 " " $13 " " $16; if (seen[key]++) bad = 1; if (anatomy[$2] != "" && anatomy[$2] != $18) bad = 2; anatomy[$2] = $18 }
             END { exit bad }' "$reference/index.csv" || fail "views of one tree share their draws, or a tree its patient"
    grep -q '"imaging_ranges_per": "view"' "$reference/manifest.json" || fail "manifest.json does not record imaging_ranges_per"
    "$dataset" "$reference/manifest.json" -o "$reference" >"$work/rerun.txt" 2>&1 || fail "manifest.json did not run"
    grep -q '(0 rendered, [0-9]* kept)' "$work/rerun.txt" || fail "manifest.json did not keep the run: $(cat "$work/rerun.txt")"
    echo "per-view-draws: every view its own draw; manifest.json reruns the dataset, keeping all"
    ;;
  *) fail "unknown scenario" ;;
esac
