#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time: replay its saved regression inputs, then fuzz a
# corpus seeded from fuzz/seeds/<name>/ and the files that fuzz/fuzz_<name>.seeds lists.
# usage: run_fuzz.sh BINARY NAME SECONDS SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 name=$2 seconds=$3 src=$4 work=$5
[ -x "$bin" ] || { echo "run_fuzz: $bin: fuzz target not built"; exit 1; }
shared="$src/../shared/data"
rm -rf "$work" && mkdir -p "$work/corpus" "$work/artifacts"

regressions="$src/fuzz/regressions/$name"
if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
  echo "replaying $(ls "$regressions" | wc -l) regression input(s) from fuzz/regressions/$name"
  # The same watchdog as the fuzzing below: a regression input that takes seconds again fails here.
  "$bin" -runs=1 -timeout=20 -rss_limit_mb=3072 "$regressions"/* >"$work/regressions.log" 2>&1 || { tail -40 "$work/regressions.log"; exit 1; }
fi

n=0
if [ -d "$src/fuzz/seeds/$name" ]; then
  cp "$src/fuzz/seeds/$name"/* "$work/corpus/" 2>/dev/null && n=$(ls "$work/corpus" | wc -l)
fi
list="$src/fuzz/fuzz_$name.seeds"
if [ -f "$list" ]; then
  while IFS= read -r line; do
    line=${line%%#*}; line=$(echo "$line" | xargs)
    [ -n "$line" ] || continue
    case "$line" in
      repo:*) pattern="$src/${line#repo:}" ;;
      *) [ -d "$shared" ] || continue; pattern="$shared/$line" ;;
    esac
    for f in $pattern; do
      [ -f "$f" ] || continue
      cp "$f" "$work/corpus/seed_${n}_$(basename "$f")"; n=$((n + 1))
    done
  done <"$list"
fi
[ -d "$shared" ] || echo "note: ../shared/data is absent, fuzzing from the in-repo seeds only"
echo "fuzzing $name for ${seconds}s from $(ls "$work/corpus" | wc -l) seed(s)"
cd "$work"
if ! "$bin" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -print_final_stats=1 \
     -artifact_prefix="$work/artifacts/" corpus >"$work/fuzz.log" 2>&1; then
  tail -60 "$work/fuzz.log"
  echo "run_fuzz: $name found a failure; inputs in $work/artifacts (minimize and add to fuzz/regressions/$name)"
  exit 1
fi
grep -E "stat::number_of_executed_units|stat::new_units_added" "$work/fuzz.log" || true
echo "fuzz.$name: no failure"
