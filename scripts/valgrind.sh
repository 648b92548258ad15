#!/usr/bin/env bash
# Memcheck of the exported FMUs as an importer loads them (issue 8, item 2):
# crates/testkit/examples/fmu_memcheck.rs dlopens each FMU's shared library from the
# unpacked archive and runs CYCLES x (instantiate, STEPS steps, terminate,
# free) and STATES rounds of FMU-state get/set/free and
# serialize/deserialize, under valgrind memcheck. Prints the leak and
# error figures; exits non-zero if valgrind found any (goal: 0 and 0).
#
#   scripts/valgrind.sh [CYCLES=100] [STEPS=1000] [STATES=200]
set -euo pipefail
cd "$(dirname "$0")/.."
cycles="${1:-100}"
steps="${2:-1000}"
states="${3:-200}"
command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
cargo build --quiet --workspace && cargo build --quiet -p mgfmu-testkit --example fmu_memcheck
fmus="$(mktemp -d -t mgfmu-memcheck-fmus.XXXXXX)"
trap 'rm -rf "$fmus"' EXIT
target/debug/examples/fmu_memcheck --export "$fmus" >/dev/null
log="$(mktemp -t mgfmu-memcheck.XXXXXX)"
status=0
valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=1 --log-file="$log" \
    target/debug/examples/fmu_memcheck --fmus "$fmus" --cycles "$cycles" --steps "$steps" --states "$states" || status=$?
echo "--- valgrind memcheck ($log)"
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|in use at exit|total heap usage" "$log" | sed 's/^==[0-9]*== *//'
invalid="$(grep -cE "Invalid (read|write|free)|uninitialised|Mismatched free" "$log" || true)"
echo "invalid accesses / uses of uninitialised memory: $invalid"
if [ "$status" -ne 0 ]; then
    echo "memcheck FAILED (exit $status); details in $log" >&2
fi
exit "$status"
