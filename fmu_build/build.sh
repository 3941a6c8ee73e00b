#!/usr/bin/env bash
# Build the native LTI FMUs (FMI 2.0 and FMI 3.0) from scratch and run their C test drivers.
#
#   fmu_build/build.sh [demo|asan|all]      (default: all)
#
#   demo  build $OUT/Demo.fmu and $OUT/Demo3.fmu (demo model with constants, source, nominals,
#         DefaultExperiment; kept build folders), validate them with fmpy, build the plain C
#         drivers and run them
#   asan  the same as -fsanitize=address,undefined builds with the ASan/UBSan drivers,
#         run with ASAN_OPTIONS=detect_leaks=1
#   all   both
#
# Each target also builds the nonlinear journal-bearing FMU (bevelrotor.export.bearing_fmu: bearing 1
# of scenarios/paper_oilfilm.toml at 3000 rpm, FMI 2.0 and 3.0) and runs its C driver
# (tests/driver_bearing.c: the force against a quadrature of the film pressure, misuse, leaks).
#
# Needs: gcc (with libasan/libubsan for "asan"), python3 with numpy and fmpy (the FMI 2.0
# headers come from fmpy's c-code folder; nothing is downloaded).  The package is taken
# from ../python, installed or not.  Environment: OUT (output folder, default
# ${TMPDIR:-/tmp}/bevelrotor_fmu_build), PYTHON (default python3), CC (default gcc).
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
PY="${PYTHON:-python3}"
OUT="${OUT:-${TMPDIR:-/tmp}/bevelrotor_fmu_build}"
WHAT="${1:-all}"

export PYTHONPATH="$ROOT/python${PYTHONPATH:+:$PYTHONPATH}"
export BEVELROTOR_FMU_BUILD="$HERE"

command -v "${CC:-gcc}" >/dev/null || { echo "error: ${CC:-gcc} not found" >&2; exit 2; }
"$PY" -c "import fmpy, numpy" || { echo "error: $PY needs numpy and fmpy" >&2; exit 2; }

mkdir -p "$OUT"
SOEXT="$("$PY" -c 'import fmpy; print(fmpy.sharedLibraryExtension)')"
PLAT="$("$PY" -c 'import fmpy; print(fmpy.platform)')"
PLAT3="$("$PY" -c 'import fmpy; print(fmpy.platform_tuple)')"

build_demo() {
    for V in 2 3; do
        NAME=Demo; [ "$V" = 3 ] && NAME=Demo3
        DIR_PLAT="$PLAT"; [ "$V" = 3 ] && DIR_PLAT="$PLAT3"
        echo "== FMI $V.0 demo FMU -> $OUT/$NAME.fmu"
        "$PY" -m bevelrotor.export.fmu "$OUT/$NAME.fmu" --keep-dir "$OUT/$NAME" --extras --fmi-version "$V"
        "$PY" - "$OUT/$NAME.fmu" <<'EOF'
import sys
from fmpy.validation import validate_fmu
problems = validate_fmu(sys.argv[1])
for p in problems:
    print("  problem:", p)
print("fmpy validation:", "OK" if not problems else f"{len(problems)} problems")
sys.exit(1 if problems else 0)
EOF
        echo "== C driver (plain build)"
        "$PY" -c "from bevelrotor.export.fmu import build_driver; print(build_driver('$OUT/$NAME', sanitize=False))"
        "$OUT/$NAME/driver" "$OUT/$NAME/binaries/$DIR_PLAT/Demo$SOEXT"
    done
}

build_asan() {
    for V in 2 3; do
        NAME=DemoAsan; [ "$V" = 3 ] && NAME=Demo3Asan
        DIR_PLAT="$PLAT"; [ "$V" = 3 ] && DIR_PLAT="$PLAT3"
        echo "== FMI $V.0 ASan+UBSan FMU -> $OUT/$NAME.fmu"
        "$PY" -m bevelrotor.export.fmu "$OUT/$NAME.fmu" --keep-dir "$OUT/$NAME" --extras --sanitize --fmi-version "$V"
        "$PY" -c "from bevelrotor.export.fmu import build_driver; print(build_driver('$OUT/$NAME', sanitize=True))"
        echo "== C driver under ASan+UBSan"
        ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}" \
        UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}" \
            "$OUT/$NAME/driver_asan" "$OUT/$NAME/binaries/$DIR_PLAT/Demo$SOEXT"
    done
}

build_bearing() { # $1 = 0 (plain) or 1 (ASan+UBSan)
    for V in 2 3; do
        NAME=Bearing$V; [ "$1" = 1 ] && NAME=Bearing${V}Asan
        echo "== FMI $V.0 bearing FMU -> $OUT/$NAME.fmu"
        "$PY" - "$OUT/$NAME" "$V" "$1" "$ROOT/scenarios/paper_oilfilm.toml" <<'EOF2'
import math, sys
from pathlib import Path
from bevelrotor.export.bearing_fmu import build_bearing_driver, build_bearing_fmu
d, v, asan, scen = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3] == "1", sys.argv[4]
fmu = build_bearing_fmu(scen, 1, d.with_suffix(".fmu"), speed=3000 * math.pi / 30, fmi_version=v, sanitize=asan, keep_dir=d)
if not asan:
    from fmpy.validation import validate_fmu
    problems = validate_fmu(str(fmu))
    print("fmpy validation:", "OK" if not problems else problems)
    if problems:
        sys.exit(1)
print(build_bearing_driver(d, sanitize=asan))
EOF2
        DRV="$OUT/$NAME/driver_bearing"; [ "$1" = 1 ] && DRV="${DRV}_asan"
        LIB="$(ls "$OUT/$NAME"/binaries/*/*"$SOEXT")"
        ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}" \
        UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}" \
            "$DRV" "$LIB"
    done
}

case "$WHAT" in
    demo) build_demo; build_bearing 0 ;;
    asan) build_asan; build_bearing 1 ;;
    all) build_demo; build_bearing 0; build_asan; build_bearing 1 ;;
    *) echo "usage: $0 [demo|asan|all]" >&2; exit 2 ;;
esac
echo "== done ($OUT)"
