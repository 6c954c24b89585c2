#!/usr/bin/env bash
# Runs every libFuzzer target of build-fuzz (make fuzz) for FUZZ_SECONDS each from its seed corpus
# fuzz/corpus/NAME/, under ASan and UBSan with a per-input time limit and an RSS limit. New inputs go to
# results/fuzz/NAME/corpus/, crashes, leaks and hangs to results/fuzz/NAME/artifacts/; the committed corpus
# is only read. Exits non-zero when any target found anything.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
timeout=${FUZZ_TIMEOUT:-10}     # seconds one input may take before it counts as a hang
rss_mb=${FUZZ_RSS_MB:-2048}     # memory one input may use before it counts as a finding
build=${FUZZ_BUILD:-build-fuzz}
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
failed=()
while read -r name; do
  [ -n "$name" ] || continue
  out="results/fuzz/$name"
  mkdir -p "$out/corpus" "$out/artifacts"
  dict=()
  [ -f "fuzz/$name.dict" ] && dict=(-dict="fuzz/$name.dict")
  echo "fuzz: $name for $seconds s (log: $out/log.txt)"
  "$build/fuzz/$name" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb="$rss_mb" \
    -malloc_limit_mb="$rss_mb" -print_final_stats=1 -artifact_prefix="$out/artifacts/" "${dict[@]}" \
    "$out/corpus" "fuzz/corpus/$name" >"$out/log.txt" 2>&1
  status=$?
  grep -E '^stat::number_of_executed_units|^Done|^SUMMARY|^==[0-9]+==ERROR|ALARM|out-of-memory' "$out/log.txt" |
    sed 's/^/  /'
  if [ $status -ne 0 ]; then
    failed+=("$name")
    echo "fuzz: $name FOUND SOMETHING (status $status): $(ls "$out/artifacts" | tr '\n' ' ')"
  fi
done <"$build/fuzz/targets.txt"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]}; each artifact replays with $build/fuzz/NAME FILE" >&2
  exit 1
fi
echo "fuzz: no crash, leak or hang"
