#!/usr/bin/env bash
# Runs mock3d's libFuzzer harnesses (tests/fuzz, docs/reliability.md) and writes their figures into
# docs/reliability.md between <!-- BEGIN fuzz --> and <!-- END fuzz -->.
#   scripts/fuzz.sh BUILD_DIR [RUNS] [HARNESS...]     (`make fuzz [RUNS=N] [FUZZERS="scene mesh"]`)
#   scripts/fuzz.sh BUILD_DIR report                  (the table again from the last runs' logs)
# Each harness runs RUNS executions (default 1,000,000) from its seed corpus (tests/fuzz/corpus/
# <name> and tests/fuzz/regressions/<name>, never written to) and a working corpus in
# BUILD_DIR/corpus/<name>, which it grows and which the next run starts from. A finding (a crash, a
# sanitizer or leak report, an input over 1 s, an allocation over 512 MiB, RSS over 2 GiB) stops
# that harness and leaves the input in BUILD_DIR/findings/<name>/; the script then exits 1.
# Leaks: the harnesses whose readers stay within mock3d's code check every input for leaks as it
# runs; those that go through OpenImageIO or assimp (Debian's builds, without frame pointers, so
# that a leak's stack stops at the first of their frames) run without, and then every input of the
# grown corpus is replayed with full allocation stacks and tests/fuzz/lsan.supp, which names the
# libraries' own leaks.
# FUZZ_PARALLEL harnesses run at once (default: the number of cores).
set -euo pipefail

build=${1:?usage: scripts/fuzz.sh BUILD_DIR [RUNS] [HARNESS...]}
runs=${2:-1000000}
shift 2 || shift $#
all=(scene image mesh light_path sketch svg ora psd capture)
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=("${all[@]}")
root=$(cd "$(dirname "$0")/.." && pwd)
parallel=${FUZZ_PARALLEL:-$(nproc 2>/dev/null || echo 2)}
report_only=0
if [ "$runs" = report ]; then
  report_only=1
  harnesses=()
  for name in "${all[@]}"; do [ -f "$build/logs/$name.result" ] && harnesses+=("$name"); done
else
  case "$runs" in '' | *[!0-9]*) echo "fuzz.sh: RUNS: \"$runs\" is not a whole number of executions" >&2; exit 2 ;; esac
fi

leaks_as_it_runs() {
  case "$1" in scene | light_path | svg) return 0 ;; *) return 1 ;; esac
}

max_len() {
  case "$1" in
    light_path) echo 4096 ;;
    scene | svg) echo 8192 ;;
    sketch | mesh) echo 16384 ;;
    *) echo 65536 ;;
  esac
}

run_one() {
  local name=$1 exe="$build/fuzz/mock3d-fuzz-$1" log="$build/logs/$1.log"
  if [ ! -x "$exe" ]; then
    echo "fuzz.sh: $exe: not built (make fuzz builds it)" >&2
    return 2
  fi
  mkdir -p "$build/corpus/$name" "$build/findings/$name"
  local seeds=("$root/tests/fuzz/corpus/$name")
  [ -d "$root/tests/fuzz/regressions/$name" ] && seeds+=("$root/tests/fuzz/regressions/$name")
  local dict=()
  [ -f "$root/tests/fuzz/dict/$name.dict" ] && dict=(-dict="$root/tests/fuzz/dict/$name.dict")
  local start end status=0
  start=$(date +%s.%N)
  local leaks=0
  leaks_as_it_runs "$name" && leaks=1
  export MOCK3D_THREADS=1 OMP_NUM_THREADS=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0"
  ASAN_OPTIONS=detect_leaks=$leaks "$exe" -runs="$runs" -max_len="$(max_len "$name")" -timeout=1 -malloc_limit_mb=512 -rss_limit_mb=2048 \
    -detect_leaks=$leaks -print_final_stats=1 -artifact_prefix="$build/findings/$name/" "${dict[@]}" \
    "$build/corpus/$name" "${seeds[@]}" >"$log" 2>&1 || status=$?
  end=$(date +%s.%N)
  if [ "$status" = 0 ] && [ "$leaks" = 0 ]; then  # the leak pass over every input kept
    ASAN_OPTIONS=fast_unwind_on_malloc=0:detect_leaks=1 "$exe" -runs=0 -detect_leaks=1 -timeout=120 \
      -artifact_prefix="$build/findings/$name/leak-pass-" "$build/corpus/$name" "${seeds[@]}" >"$build/logs/$name.leaks.log" 2>&1 || status=$?
    [ "$status" = 0 ] || cat "$build/logs/$name.leaks.log" >>"$log"
  fi
  echo "$status $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')" >"$build/logs/$name.result"
}

mkdir -p "$build/logs"
if [ "$report_only" = 0 ]; then
  echo "fuzz.sh: ${harnesses[*]}: $runs executions each, $parallel at a time (logs in $build/logs)"
  for name in "${harnesses[@]}"; do
    while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
    run_one "$name" &
  done
  wait
fi

# The table: one row per harness from libFuzzer's final statistics, kept in BUILD_DIR/logs/<name>.row
# so that a run of some harnesses leaves the others' rows of earlier runs in the table.
failed=0
for name in "${harnesses[@]}"; do
  log="$build/logs/$name.log"
  # A report while a harness runs keeps that harness's row of its last finished run.
  if [ "$report_only" = 1 ] && [ "$log" -nt "$build/logs/$name.result" ] && [ -f "$build/logs/$name.row" ]; then continue; fi
  read -r status secs <"$build/logs/$name.result"
  execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | tail -1 | awk '{print $2}' || true)
  rss=$(grep -oE 'stat::peak_rss_mb: *[0-9]+' "$log" | tail -1 | awk '{print $2}' || true)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | awk '{print $2}')
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | awk '{print $2}')
  corp=$(echo "$last" | grep -o 'corp: [0-9]*' | awk '{print $2}')
  rate=$(awk -v e="${execs:-0}" -v s="$secs" 'BEGIN { printf "%.0f", (s > 0 ? e / s : 0) }')
  found="none"
  if [ "$status" != 0 ]; then
    failed=1
    kind=$(grep -oE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer): [a-z-]+|SUMMARY: UndefinedBehaviorSanitizer|mock3d fuzz: finding: .*' "$log" | head -1 || true)
    art=$(ls -t "$build/findings/$name" 2>/dev/null | head -1)
    found="**${kind:-exit $status}** (${art:-no input saved})"
    echo "fuzz.sh: $name: finding: ${kind:-exit status $status}; input: $build/findings/$name/$art; log: $log" >&2
  fi
  echo "| \`$name\` | $(date -u -r "$build/logs/$name.result" +%Y-%m-%d) | $(printf "%'d" "${execs:-0}") | $(printf '%.0f' "$secs") | $rate | ${cov:-?} | ${ft:-?} | ${corp:-?} | ${rss:-?} | $found |" >"$build/logs/$name.row"
done
rows=""
for name in "${all[@]}"; do
  [ -f "$build/logs/$name.row" ] && rows+="$(cat "$build/logs/$name.row")"$'\n'
done

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
table="On $(nproc) cores ($cpu), $parallel harnesses at a time; clang $(clang --version | head -1 | grep -oE '[0-9]+\.[0-9.]+' | head -1), ASan + UBSan + LeakSanitizer. Each row is the harness's latest run (\`make fuzz RUNS=N\`).

| harness | run | executions | seconds | executions/s | coverage (edges) | features | corpus | peak RSS MiB | findings |
|---|---|---|---|---|---|---|---|---|---|
$rows"

doc="$root/docs/reliability.md"
if [ -f "$doc" ] && grep -q '<!-- BEGIN fuzz -->' "$doc"; then
  printf '%s' "$table" >"$doc.table"
  awk -v tf="$doc.table" '
    /<!-- BEGIN fuzz -->/ { print; print ""; while ((getline line < tf) > 0) print line; skip = 1; next }
    /<!-- END fuzz -->/ { skip = 0 }
    !skip { print }' "$doc" >"$doc.tmp"
  rm -f "$doc.table"
  mv "$doc.tmp" "$doc"
  echo "fuzz.sh: figures written to docs/reliability.md"
else
  echo "$table"
fi
exit $failed
