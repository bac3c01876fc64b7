#!/usr/bin/env bash
# Runs an experiment on a Slurm cluster (issue 22): a job array whose task i runs
# `vfsd experiment EXPERIMENT.json --shard i/N` into OUTDIR/shards/i, and a merge job that depends on the
# whole array (--dependency=afterok) and gathers the shards into OUTDIR (`vfsd experiment --merge`), so
# OUTDIR ends as one process's run would leave it (cells/, cells.csv, summary.md and the file's reports).
#
# Usage: scripts/slurm/submit.sh EXPERIMENT.json OUTDIR [--shards N] [--resume] [--vfsd PATH] [SBATCH_OPTION ...]
#   --shards N    array size (default 4); cells are dealt round-robin (cell k goes to shard k mod N)
#   --resume      resubmit a submission whose tasks failed, were cancelled or hit their time limit:
#                 only the shards that did not finish are submitted again (each resumes from its finished
#                 cell records, `vfsd experiment --resume`), then a new merge job; the old merge job,
#                 which can never start, is cancelled. Refused while tasks of the old array still run.
#   --vfsd PATH   the tool the jobs run (default: $VFSD, else `vfsd` on PATH, else build/bin/vfsd of this
#                 checkout); it must be reachable at the same path on the compute nodes
#   SBATCH_OPTION anything else goes to both sbatch calls, after this script's own options (so it wins):
#                 e.g. --partition=short --time=02:00:00 --cpus-per-task=8 --account=X
# Each task runs with --threads $SLURM_CPUS_PER_TASK (1 when not set) and --allow-failures: a failed cell
# is a result (recorded with its error, listed in summary.md), not a failed task; a task fails only when
# the tool does (bad input, killed, out of time), and then the merge waits for a --resume.
# Files: OUTDIR/shards/<i>/ (shard outputs), OUTDIR/slurm/ (submission record, job scripts, done/<i>
# markers, logs/). Prints the job ids; `squeue -j ID` follows them. OUTDIR, EXPERIMENT.json and the
# tool must be on a file system that the compute nodes share.
# Exit codes: 0 submitted (or nothing left to submit), 2 bad usage or input, 1 sbatch failed.
set -euo pipefail

die() { echo "submit.sh: $*" >&2; exit 2; }   # bad usage or input: exit 2, as the tool
usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }

[ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ] && { usage; exit 0; }
[ $# -ge 2 ] || { usage >&2; exit 2; }
experiment="$1"
outdir="$2"
shift 2
shards=""
resume=0
vfsd="${VFSD:-}"
sbatch_opts=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) [ $# -ge 2 ] || die "--shards needs a value"; shards="$2"; shift 2 ;;
    --shards=*) shards="${1#--shards=}"; shift ;;
    --resume) resume=1; shift ;;
    --vfsd) [ $# -ge 2 ] || die "--vfsd needs a value"; vfsd="$2"; shift 2 ;;
    --vfsd=*) vfsd="${1#--vfsd=}"; shift ;;
    --array|--array=*|-a|--dependency|--dependency=*|-d|--output|--output=*|-o|--error|--error=*|-e|--parsable)
      die "'$1': this script sets it (the array, the merge dependency and the logs under OUTDIR/slurm/logs)" ;;
    *) sbatch_opts+=("$1"); shift ;;
  esac
done
if [ -n "$shards" ]; then
  [[ "$shards" =~ ^[1-9][0-9]*$ ]] && [ "$shards" -le 100000 ] || die "--shards '$shards': expected an integer in 1..100000"
fi

[ -f "$experiment" ] || die "EXPERIMENT.json '$experiment': no such file"
command -v sbatch >/dev/null || die "sbatch not found: this script needs a Slurm cluster's client tools"
experiment="$(cd "$(dirname "$experiment")" && pwd)/$(basename "$experiment")"
if [ -z "$vfsd" ]; then
  if command -v vfsd >/dev/null; then vfsd="$(command -v vfsd)"
  else vfsd="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/build/bin/vfsd"; fi
fi
[ -x "$vfsd" ] || die "--vfsd '$vfsd': not an executable (build the tool with scripts/build.sh or pass --vfsd PATH)"
vfsd="$(cd "$(dirname "$vfsd")" && pwd)/$(basename "$vfsd")"
# Bad experiment files and scenarios fail here, not in N queued tasks: --report-only checks the file and
# every scenario (when the folder exists), so check them against an empty scratch folder.
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
"$vfsd" experiment "$experiment" -o "$scratch" --report-only > /dev/null 2> "$scratch.err" \
  || { cat "$scratch.err" >&2; rm -f "$scratch.err"; die "'$experiment' is not a valid experiment"; }
rm -f "$scratch.err"

mkdir -p "$outdir"
outdir="$(cd "$outdir" && pwd)"
state="$outdir/slurm"
record="$state/submission"

if [ "$resume" -eq 1 ]; then
  [ -f "$record" ] || die "--resume: '$outdir' holds no submission (no slurm/submission); submit without --resume"
  prev_experiment="$(sed -n 's/^experiment=//p' "$record")"
  prev_shards="$(sed -n 's/^shards=//p' "$record")"
  prev_array="$(sed -n 's/^array_job=//p' "$record" | tail -n 1)"
  prev_merge="$(sed -n 's/^merge_job=//p' "$record" | tail -n 1)"
  [ "$prev_experiment" = "$experiment" ] || die "--resume: '$outdir' was submitted for '$prev_experiment', not '$experiment'"
  [ -z "$shards" ] || [ "$shards" = "$prev_shards" ] \
    || die "--resume --shards $shards: '$outdir' was submitted with --shards $prev_shards (shards cannot change)"
  shards="$prev_shards"
  if [ -n "$prev_array" ] && [ -n "$(squeue -h -j "$prev_array" -o %i 2>/dev/null || true)" ]; then
    die "--resume: tasks of array job $prev_array are still queued or running (wait, or scancel $prev_array)"
  fi
  if [ -n "$prev_merge" ] && [ -n "$(squeue -h -j "$prev_merge" -o %i 2>/dev/null || true)" ]; then
    scancel "$prev_merge"
    echo "cancelled merge job $prev_merge (its array did not finish)"
  fi
else
  [ ! -f "$record" ] || die "'$outdir' already holds a submission (slurm/submission): pass --resume to finish it, or choose another OUTDIR"
  shards="${shards:-4}"
  mkdir -p "$state/logs" "$state/done" "$outdir/shards"
  { echo "experiment=$experiment"; echo "shards=$shards"; echo "vfsd=$vfsd"; } > "$record"
fi

# The job scripts (rewritten on every submission, so a --resume may also switch --vfsd).
{
  echo '#!/usr/bin/env bash'
  echo 'set -euo pipefail'
  printf 'vfsd=%q experiment=%q outdir=%q shards=%q\n' "$vfsd" "$experiment" "$outdir" "$shards"
  echo 'i="$SLURM_ARRAY_TASK_ID"'
  echo 'rm -f "$outdir/slurm/done/$i"'
  echo '"$vfsd" experiment "$experiment" -o "$outdir/shards/$i" --shard "$i/$shards" --resume --allow-failures \'
  echo '    --threads "${SLURM_CPUS_PER_TASK:-1}"'
  echo 'touch "$outdir/slurm/done/$i"'
} > "$state/shard.sbatch"
{
  echo '#!/usr/bin/env bash'
  echo 'set -euo pipefail'
  printf 'vfsd=%q experiment=%q outdir=%q shards=%q\n' "$vfsd" "$experiment" "$outdir" "$shards"
  echo 'sources=()'
  echo 'for ((i = 0; i < shards; ++i)); do'
  echo '  [ -f "$outdir/slurm/done/$i" ] || { echo "merge: shard $i did not finish (resubmit with --resume)" >&2; exit 1; }'
  echo '  sources+=("$outdir/shards/$i")'
  echo 'done'
  echo '"$vfsd" experiment "$experiment" -o "$outdir" --merge "${sources[@]}"'
  echo 'touch "$outdir/slurm/done/merged"'
} > "$state/merge.sbatch"
chmod +x "$state/shard.sbatch" "$state/merge.sbatch"

pending=()
for ((i = 0; i < shards; ++i)); do
  [ -f "$state/done/$i" ] || pending+=("$i")
done
name="vfsd-$(basename "$experiment" .json)"
dependency=()
if [ ${#pending[@]} -gt 0 ]; then
  list="$(IFS=,; echo "${pending[*]}")"
  array_job="$(sbatch --parsable --job-name="$name" --array="$list" \
                 --output="$state/logs/shard-%a-%A.out" "${sbatch_opts[@]}" "$state/shard.sbatch")"
  array_job="${array_job%%;*}"
  echo "array_job=$array_job" >> "$record"
  echo "submitted array job $array_job: shards ${list} of 0..$((shards - 1))"
  dependency=(--dependency="afterok:$array_job")
else
  [ ! -f "$state/done/merged" ] || { echo "all $shards shards and the merge finished: nothing to submit"; exit 0; }
  echo "all $shards shards finished; submitting the merge only"
fi
rm -f "$state/done/merged"
merge_job="$(sbatch --parsable --job-name="$name-merge" "${dependency[@]}" \
               --output="$state/logs/merge-%j.out" "${sbatch_opts[@]}" "$state/merge.sbatch")"
merge_job="${merge_job%%;*}"
echo "merge_job=$merge_job" >> "$record"
echo "submitted merge job $merge_job${array_job:+ (after array job $array_job succeeds)} into $outdir"
