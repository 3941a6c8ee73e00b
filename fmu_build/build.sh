#!/usr/bin/env bash
# Build the native FMI 2.0 LTI FMU from scratch and run its C test driver.
#
#   fmu_build/build.sh [demo|asan|all]      (default: all)
#
#   demo  build $OUT/Demo.fmu (kept build folder $OUT/Demo), validate it with fmpy,
#         build the plain C driver and run it
#   asan  build a -fsanitize=address,undefined FMU ($OUT/DemoAsan) and the ASan/UBSan
#         driver, run it with ASAN_OPTIONS=detect_leaks=1
#   all   both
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

build_demo() {
    echo "== Demo FMU -> $OUT/Demo.fmu"
    "$PY" -m bevelrotor.export.fmu "$OUT/Demo.fmu" --keep-dir "$OUT/Demo"
    "$PY" - "$OUT/Demo.fmu" <<'EOF'
import sys
from fmpy.validation import validate_fmu
problems = validate_fmu(sys.argv[1])
for p in problems:
    print("  problem:", p)
print("fmpy validation:", "OK" if not problems else f"{len(problems)} problems")
sys.exit(1 if problems else 0)
EOF
    echo "== C driver (plain build)"
    "$PY" -c "from bevelrotor.export.fmu import build_driver; print(build_driver('$OUT/Demo', sanitize=False))"
    "$OUT/Demo/driver" "$OUT/Demo/binaries/$PLAT/Demo$SOEXT"
}

build_asan() {
    echo "== ASan+UBSan FMU -> $OUT/DemoAsan.fmu"
    "$PY" -m bevelrotor.export.fmu "$OUT/DemoAsan.fmu" --keep-dir "$OUT/DemoAsan" --sanitize
    "$PY" -c "from bevelrotor.export.fmu import build_driver; print(build_driver('$OUT/DemoAsan', sanitize=True))"
    echo "== C driver under ASan+UBSan"
    ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}" \
    UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}" \
        "$OUT/DemoAsan/driver_asan" "$OUT/DemoAsan/binaries/$PLAT/Demo$SOEXT"
}

case "$WHAT" in
    demo) build_demo ;;
    asan) build_asan ;;
    all) build_demo; build_asan ;;
    *) echo "usage: $0 [demo|asan|all]" >&2; exit 2 ;;
esac
echo "== done ($OUT)"
