#!/usr/bin/env bash
# Runs the packaged FMU under valgrind memcheck: LOOPS x (instantiate, initialize, STEPS
# communication steps with inputs set and outputs read, FMU state get / serialize /
# deserialize / set / free, a refused call, reset, terminate, free), driven by a small C
# host (scripts/memcheck_driver.c). Fails unless valgrind reports 0 bytes definitely lost
# and no invalid read or write. Usage: scripts/memcheck.sh [LOOPS] [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
LOOPS=${1:-3}
STEPS=${2:-10000}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target}
work=$CARGO_TARGET_DIR/memcheck
mkdir -p "$work"

cargo build --release --lib >&2
fmu=$CARGO_TARGET_DIR/fmu/DoubleHelicalGear.fmu
rm -rf "$work/fmu" && mkdir -p "$work/fmu"
python3 -c 'import sys, zipfile; zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])' "$fmu" "$work/fmu"

headers=$(find "${CARGO_HOME:-$HOME/.cargo}/registry/src" -path '*fmi-sys-*/fmi-standard2/headers' -type d | head -1)
[ -n "$headers" ] || { echo "fmi-sys headers not found (cargo build fetches them)" >&2; exit 2; }
gcc -std=c11 -O1 -g -Wall -Wextra -Werror -I"$headers" scripts/memcheck_driver.c -ldl -o "$work/driver"

# The GUID and the Real outputs' value references, read from the packaged description.
read -r guid outputs < <(python3 - "$work/fmu/modelDescription.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
vrs = [v.get("valueReference") for v in root.iter("ScalarVariable")
       if v.get("causality") == "output" and v.find("Real") is not None]
print(root.get("guid"), " ".join(vrs))
PY
)

status=0
valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite --error-exitcode=3 --log-file="$work/valgrind.log" \
    "$work/driver" "$work/fmu/binaries/linux64/DoubleHelicalGear.so" "$guid" "$LOOPS" "$STEPS" $outputs \
    || status=$?

definitely=$(grep -oP 'definitely lost: \K[0-9,]+(?= bytes)' "$work/valgrind.log" | tr -d , || true)
invalid=$(grep -cE 'Invalid (read|write)' "$work/valgrind.log" || true)
errors=$(grep -oP 'ERROR SUMMARY: \K[0-9]+' "$work/valgrind.log")
in_use=$(grep -oP 'in use at exit: \K[0-9,]+ bytes in [0-9,]+ blocks' "$work/valgrind.log")
printf '{"loops": %s, "steps_per_loop": %s, "definitely_lost_bytes": %s, "invalid_reads_writes": %s, "valgrind_errors": %s, "in_use_at_exit": "%s", "valgrind_log": "%s"}\n' \
    "$LOOPS" "$STEPS" "${definitely:-0}" "$invalid" "$errors" "$in_use" "$work/valgrind.log"
if [ "$status" != 0 ] || [ "${definitely:-0}" != 0 ] || [ "$invalid" != 0 ]; then
    grep -A12 'definitely lost in\|Invalid \(read\|write\)' "$work/valgrind.log" >&2 || true
    echo "memcheck: FAILED (driver/valgrind exit $status)" >&2
    exit 1
fi
echo "memcheck: passed" >&2
