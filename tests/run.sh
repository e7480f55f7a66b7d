#!/bin/sh
# Runs the whole test suite: the C tests (build/tests/test_*), the Lua tests inside the ferro binary
# (FERRO_TEST_JOBS at a time, each writing its files in a folder of its own),
# the stock-Lua module check and the prompt-through-a-pty test. Ends with "N passed, N failed, N skipped"
# (TAP "ok N - ... # SKIP reason" lines are the skipped ones: tests whose reference data are absent).
# A line "# NAME finished in S s" as each test ends; a test stopped after FERRO_TEST_TIMEOUT s fails.
# Environment: FERRO (binary), MODULE (ferro.so), BUILD (object folder), FERRO_DATA (reference data
# folder, default ../shared/data beside the checkout).
FERRO=${FERRO:-./ferro}
BUILD=${BUILD:-build}
out=${BUILD}/test-output
mkdir -p "$out"
export FERRO_TMP="$out"   # where the Lua tests write their files
export FERRO BUILD        # test_standalone.lua runs the other tests again without the data
pass=0; fail=0; skip=0; todo=0; broken=""
# a test still running after FERRO_TEST_TIMEOUT seconds is stopped and counted as failed
limit=${FERRO_TEST_TIMEOUT:-900}
export FERRO_TEST_TIMEOUT="$limit"

count() {  # count() name logfile status
  s=$(grep -c '^ok .*# SKIP' "$2"); p=$(($(grep -c '^ok ' "$2") - s)); k=$(grep -c '^not ok .*# TODO' "$2")
  f=$(($(grep -c '^not ok ' "$2") - k))
  todo=$((todo + k))
  if [ "$3" != 0 ] && [ "$f" = 0 ]; then f=1; broken="$broken $1"; fi
  pass=$((pass + p)); fail=$((fail + f)); skip=$((skip + s))
  printf '%-34s %4d passed, %d failed, %d skipped\n' "$1" "$p" "$f" "$s"
  if [ "$f" != 0 ]; then grep -A3 '^not ok ' "$2" | sed 's/^/    /' | head -40; fi
}

# one test: its log and exit status in $out, its own folder for written files (FERRO_TMP)
if [ "${1:-}" = --one ]; then
  kind=$2; t=$3
  case "$kind" in c) name=$(basename "$t");; *) name=$(basename "$t" .lua);; esac
  log="$out/${kind}_$name"; mkdir -p "$log.tmp"
  t0=$(date +%s)
  if [ "$kind" = c ]; then FERRO_TMP="$log.tmp" timeout -k 10 "$limit" "$t" > "$log.log" 2>&1
  else FERRO_TMP="$log.tmp" timeout -k 10 "$limit" "$FERRO" tests/lua/runner.lua "$t" > "$log.log" 2>&1; fi
  st=$?
  echo $st > "$log.status"
  if [ $st = 124 ] || [ $st = 137 ]; then
    echo "not ok - $kind/$name stopped after $limit s (FERRO_TEST_TIMEOUT): it did not finish" >> "$log.log"
  fi
  echo "# $kind/$name finished in $(( $(date +%s) - t0 )) s (exit status $st)"
  exit 0
fi

# the tests run FERRO_TEST_JOBS at a time (default: one a processor), then are counted in order
jobs=${FERRO_TEST_JOBS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)}
list() {
  for t in "$BUILD"/tests/test_*; do
    [ -x "$t" ] || continue
    case "$t" in *.d) continue;; esac
    echo "c $t"
  done
  for t in tests/lua/test_*.lua; do [ -f "$t" ] && echo "lua $t"; done
}
rm -f "$out"/*.status
list | xargs -P "$jobs" -n 2 sh "$0" --one

for t in "$BUILD"/tests/test_*; do
  [ -x "$t" ] || continue
  case "$t" in *.d) continue;; esac
  name=$(basename "$t")
  count "c/$name" "$out/c_$name.log" "$(cat "$out/c_$name.status" 2>/dev/null || echo 1)"
done

for t in tests/lua/test_*.lua; do
  [ -f "$t" ] || continue   # no Lua tests on this branch
  name=$(basename "$t" .lua)
  count "lua/$name" "$out/lua_$name.log" "$(cat "$out/lua_$name.status" 2>/dev/null || echo 1)"
done

if [ -n "$MODULE" ] && [ -z "${FERRO_SKIP_STOCK_LUA:-}" ] && command -v lua5.4 >/dev/null \
   && [ -f tests/lua/stock_lua.lua ]; then
  lua5.4 tests/lua/stock_lua.lua "$MODULE" > "$out/stock_lua.log" 2>&1; st=$?
  count "lua/stock_lua" "$out/stock_lua.log" $st
fi

[ -n "$broken" ] && echo "crashed or exited non-zero:$broken"
if [ "$skip" != 0 ]; then
  data=${FERRO_DATA:-${FERRO_SHARED:-../shared}/data}
  if grep -qh '^ok .*# SKIP.*FERRO_DATA' "$out"/*.log 2>/dev/null; then
    echo "skipped: checks whose reference data are not in $data (set FERRO_DATA to the reference data folder)"
  fi
  # the other skips (e.g. a Slurm that cannot start here), each with its reason
  grep -h '^ok .*# SKIP' "$out"/*.log 2>/dev/null | grep -v FERRO_DATA | sed 's/^ok [0-9]* - /skipped: /' | head -10
fi
if [ "$todo" != 0 ]; then   # TAP TODO: checks known to fail, each with what is not yet right
  grep -h '^not ok .*# TODO' "$out"/*.log | sed 's/^not ok [0-9]* - /known failure: /'
  echo "$pass passed, $fail failed, $skip skipped, $todo known failures"
else
  echo "$pass passed, $fail failed, $skip skipped"
fi
[ "$fail" = 0 ]
