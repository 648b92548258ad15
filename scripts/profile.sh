#!/usr/bin/env bash
# Where the time of the paper's case 3 goes: callgrind over `mgfmu run`
# (its guarded child included), then the functions with the most
# instructions, self cost. Usage:
#   scripts/profile.sh [phasor|dq] [STOP_S] [STEP_S]    (default: phasor 12 0.01)
# Needs valgrind and a release build (cargo build --release); symbols stay
# in release binaries (Cargo.toml keeps them for this). MGFMU_EXPORT_ARGS
# adds options to the export, e.g. "--platforms host" when the cross-built
# binaries (scripts/build-fmus) are not there.
set -euo pipefail
cd "$(dirname "$0")/.."
fidelity=${1:-phasor}
stop=${2:-12}
step=${3:-0.01}
case "$fidelity" in
    phasor) code=1; extra=$'[[event]]\ntime = 0.0\nset = "plant.solver.h_max_phasor"\nvalue = '"$step" ;;
    dq) code=2; extra="" ;;
    *) echo "fidelity must be phasor or dq" >&2; exit 2 ;;
esac
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
target/release/mgfmu export --out "$work/fmus" ${MGFMU_EXPORT_ARGS:-} > /dev/null
{
    cat scenarios/case3-load-steps.toml
    printf '\n[[event]]\ntime = 0.0\nset = "plant.fidelity"\nvalue = %s\n%s\n' "$code" "$extra"
} > "$work/case3.toml"
valgrind --tool=callgrind --trace-children=yes --callgrind-out-file="$work/cg.%p" \
    target/release/mgfmu run "$work/fmus/reference.ssp" --scenario "$work/case3.toml" \
    --stop "$stop" --step "$step" --out "$work/out" --quiet --no-plots \
    --outputs 'plant.dg[*].omega' 'plant.dg[*].P' > /dev/null 2> "$work/valgrind.log" || { tail -20 "$work/valgrind.log"; exit 1; }
# The largest profile is the child that ran the co-simulation.
profile=$(ls -S "$work"/cg.* | head -1)
echo "case 3, $fidelity, ${stop} s at h = ${step} s: top functions by instructions (self)"
# Library names are dropped: the three FMUs are copies of one library, and
# callgrind files a function under the first copy that loaded it.
echo "(startup included: unpacking the FMUs is the zlib and refuse_dtd lines; the CSV rows are the float formatting)"
callgrind_annotate --inclusive=no "$profile" 2> /dev/null | sed -n '/^Ir/,$p' | sed -n '3,28p' \
    | sed -E 's/ \[[^]]*\]$//; s/\?\?\?://' | cut -c1-150
