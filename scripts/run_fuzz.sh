#!/usr/bin/env bash
# Runs every libFuzzer target of a SPATIALPIN_FUZZ build for FUZZ_SECONDS
# each (default 60), starting from the committed seeds in fuzz/corpus/<name>/
# and growing a working corpus in BUILD/fuzz/work/<name>/ (not committed).
# Crashes, leaks and timeouts are written to BUILD/fuzz/artifacts/<name>/;
# the script exits non-zero when any target found one.
#   scripts/run_fuzz.sh BUILD [TARGET...]
set -u
build=${1:?usage: run_fuzz.sh BUILD [TARGET...]}
shift
seconds=${FUZZ_SECONDS:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/fuzz/*_fuzz; do targets+=("$(basename "$f" _fuzz)"); done
fi
failed=0
for t in "${targets[@]}"; do
  work="$build/fuzz/work/$t" artifacts="$build/fuzz/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  echo "fuzz $t: ${seconds} s"
  start=$(date +%s)
  # -timeout: one input may take this long (a /v1/plan runs the planner); -rss_limit_mb: memory per input run.
  if ! "$build/fuzz/${t}_fuzz" -max_total_time="$seconds" -timeout=90 -rss_limit_mb=2560 -print_final_stats=1 \
       -artifact_prefix="$artifacts/" "$work" "$root/fuzz/corpus/$t" 2>"$build/fuzz/$t.log"; then
    echo "fuzz $t: FOUND A PROBLEM, see $build/fuzz/$t.log and $artifacts/"
    failed=1
  fi
  echo "fuzz $t: $(( $(date +%s) - start )) s, $(grep -h 'stat::number_of_executed_units' "$build/fuzz/$t.log" | awk '{print $2}') runs"
done
exit $failed
