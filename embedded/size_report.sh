#!/bin/sh
# Size and memory report of auvmpc on the Cortex-M4F (run by `cmake --build <build> --target
# auvmpc_size_report`, which builds everything first, once per build type):
#
#   sh size_report.sh ARM_PREFIX IMAGE_BUILD_DIR [HOST_SIZES_FLOAT] [HOST_SIZES_DOUBLE] [PYTHON]
#                     [MISSION_OUTPUT]
#
# ARM_PREFIX       prefix of the GNU Arm tools, e.g. /usr/bin/arm-none-eabi-
# IMAGE_BUILD_DIR  a build of embedded/ with the cross toolchain (library, sizes object, image)
# HOST_SIZES_*     host programs built from sizes.c (-DAUVMPC_SIZES_MAIN) for float and double
# PYTHON           python3, for the stack and libm parts (m4_report.py)
# MISSION_OUTPUT   output of the image under QEMU, for the measured stack high-water mark
# ("-" for an argument not given)
# Environment (all optional):
#   BRIEF=1          only the linked code and the stack (for a second build type)
#   FLASH_BUDGET     bytes of linked library code (.text + .rodata, libm/libc excluded)
#   STACK_BUDGET     bytes of one auvmpc_autopilot_step (call graph and measured)
#   RAM_BUDGET       bytes of sizeof(auvmpc_autopilot) with N_MAX 25, KMAX_MAX 3, WAYPOINTS_MAX 17
#   SUMMARY_FILE     a file to which one summary line of this build type is appended
set -eu
prefix=$1
dir=$2
host_float=${3:-}
host_double=${4:-}
python=${5:-python3}
run_out=${6:-}
# "-" stands for an argument not given
[ "$host_float" = - ] && host_float=
[ "$host_double" = - ] && host_double=
[ "$run_out" = - ] && run_out=
here=$(cd "$(dirname "$0")" && pwd)
real=$(sed -n 's/^AUVMPC_REAL:[A-Z]*=//p' "$dir/CMakeCache.txt")
lib=auvmpc_${real:-float}   # the library target of the image build, e.g. auvmpc_float
archive=$dir/auvmpc/lib$lib.a
sizes_obj=$(find "$dir/CMakeFiles" \( -name 'sizes.c.o' -o -name 'sizes.c.obj' \) | head -n 1)
objects=$dir/auvmpc/CMakeFiles/$lib.dir/csrc
image=$dir/auvmpc_m4_mission.elf
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$dir/CMakeCache.txt")
cpu=$(sed -n 's/^AUVMPC_ARM_CPU_FLAGS:[A-Z]*=//p' "$dir/CMakeCache.txt")

echo "== auvmpc on the Cortex-M4F: build type ${build_type:-?}, ${cpu:-?}, $("${prefix}gcc" --version | head -n 1)"
echo
brief=${BRIEF:-0}
flash_budget=${FLASH_BUDGET:-0}
stack_budget=${STACK_BUDGET:-0}
ram_budget=${RAM_BUDGET:-0}
opt=$(sed -n "s/^CMAKE_C_FLAGS_$(echo "$build_type" | tr a-z A-Z):[A-Z]*=//p" "$dir/CMakeCache.txt" |
      tr ' ' '\n' | grep '^-O' | tail -n 1)
verdict() { # value budget -> "ok" / "EXCEEDED" / "" (no budget)
  if [ "${2:-0}" -gt 0 ] 2>/dev/null; then
    [ "$1" -le "$2" ] 2>/dev/null && echo "ok (<= $2)" || echo "EXCEEDED (> $2)"
  fi
}
tmp=${TMPDIR:-/tmp}/auvmpc_sizes.$$

echo "== library code linked into the image, ${build_type} (${opt:-?}): libauvmpc_<real>.a members as placed by the linker map (--gc-sections drops the unused functions), libm and libc excluded"
top=25
[ "$brief" = 1 ] && top=12
"$python" "$here/m4_report.py" linked --map "$dir/auvmpc_m4_mission.map" --elf "$image" \
  --objdump "${prefix}objdump" --ci-dir "$objects" --top "$top" --budget "$flash_budget" > "$tmp.linked"
cat "$tmp.linked"
linked=$(sed -n 's/^library code linked.* = \([0-9]*\) bytes.*/\1/p' "$tmp.linked")
firmware=$(sed -n 's/^firmware library code.*: \([0-9]*\) bytes.*/\1/p' "$tmp.linked")
if [ "$brief" != 1 ]; then
  text=$("${prefix}size" -t "$archive" | tail -n 1 | awk '{print $1 + $2}')
  echo "(the whole archive lib$lib.a, every function whether linked or not: .text + .data $text bytes)"
fi
echo

# The structs sized for the presets (N = 25 horizon steps, kmax = 3, the 17 waypoints of
# Table 2): what a firmware that sets the size macros to its settings would pay.
symbol_sizes() { # object file -> "name bytes" lines, in declaration order
  "${prefix}nm" -S -p "$1" | while read -r _addr size _kind name; do
    case $name in auvmpc_sizeof_*) printf '%s %d\n' "${name#auvmpc_sizeof_}" "0x$size" ;; esac
  done
}
"${prefix}gcc" $cpu -std=c99 -DAUVMPC_USE_FLOAT=1 -DAUVMPC_N_MAX=25 -DAUVMPC_KMAX_MAX=3 \
  -DAUVMPC_WAYPOINTS_MAX=17 -I"$here/../include" -c "$here/sizes.c" -o "$tmp.o"
symbol_sizes "$tmp.o" > "$tmp.m4p"
app=$(awk '$1 == "auvmpc_autopilot" {print $2}' "$tmp.m4p")
if [ "$brief" != 1 ]; then
echo "== sizeof of the workspace structs, bytes (AUVMPC_N_MAX, AUVMPC_KMAX_MAX, AUVMPC_WAYPOINTS_MAX defaults)"
symbol_sizes "$sizes_obj" > "$tmp.m4"
: > "$tmp.hf"; : > "$tmp.hd"
[ -n "$host_float" ] && "$host_float" | grep -v '^real' > "$tmp.hf" || true
[ -n "$host_double" ] && "$host_double" | grep -v '^real' > "$tmp.hd" || true
printf '%-28s %10s %12s %13s   %s\n' struct "M4 float" "host float" "host double" \
  "M4 float with N_MAX 25, KMAX_MAX 3, WAYPOINTS_MAX 17"
for name in $(sed -n 's/^ *X(\(auvmpc_[a-z_]*\)).*/\1/p' "$here/sizes.c"); do
  m4=$(awk -v n="$name" '$1 == n {print $2}' "$tmp.m4")
  hf=$(awk -v n="$name" '$1 == n {print $2}' "$tmp.hf")
  hd=$(awk -v n="$name" '$1 == n {print $2}' "$tmp.hd")
  mp=$(awk -v n="$name" '$1 == n {print $2}' "$tmp.m4p")
  printf '%-28s %10s %12s %13s   %s\n' "$name" "${m4:--}" "${hf:--}" "${hd:--}" "${mp:--}"
done
ap=$(awk '$1 == "auvmpc_autopilot" {print $2}' "$tmp.m4")
echo "all workspaces of one autopilot (sizeof auvmpc_autopilot, M4 float): $ap bytes = $(awk "BEGIN{printf \"%.2f\", $ap/1024}") KiB; budget 12 KiB: $( [ "$ap" -le 12288 ] && echo ok || echo EXCEEDED)"
echo "with N_MAX 25, KMAX_MAX 3, WAYPOINTS_MAX 17: $app bytes $(verdict "$app" "$ram_budget")"
echo "(the M4 and host layouts differ where a struct holds an enum: arm-none-eabi uses short enums)"
rm -f "$tmp.m4" "$tmp.hf" "$tmp.hd"
echo
fi
rm -f "$tmp.m4p" "$tmp.o"

echo "== stack of one auvmpc_autopilot_step, ${build_type} (${opt:-?})"
"$python" "$here/m4_report.py" stack --ci-dir "$objects" --objdump "${prefix}objdump" --elf "$image" \
  --without recover,newton_solve,auvmpc_cgmres_start > "$tmp.stack"
cat "$tmp.stack"
stack_cg=$(sed -n 's/^worst-case stack of [a-z_]*: \([0-9]*\) bytes/\1/p' "$tmp.stack")
stack_plain=$(sed -n 's/^worst-case stack of [a-z_]* without .*: \([0-9]*\) bytes/\1/p' "$tmp.stack")
rm -f "$tmp.stack" "$tmp.linked"
measured=-
if [ -n "$run_out" ] && [ -f "$run_out" ]; then
  measured=$(sed -n 's/^E .*stack=\([0-9-]*\).*/\1/p' "$run_out")
  echo "measured in QEMU over the Table 2 segment (stack painted below the caller before each step): $measured bytes"
fi
echo "call graph $(verdict "$stack_cg" "$stack_budget"); measured $(verdict "$measured" "$stack_budget")"
echo
if [ -n "${SUMMARY_FILE:-}" ]; then
  # the code budget is the firmware's: the library as linked less the test plant of the image
  [ -s "$SUMMARY_FILE" ] || printf '%-15s %-4s %-20s %-18s %-24s %-24s %-24s %s\n' "build type" opt \
    "linked library code" "firmware" "stack: call graph" "without recovery" "measured (QEMU)" \
    "sizeof(autopilot) 25/3/17" >> "$SUMMARY_FILE"
  printf '%-15s %-4s %-20s %-18s %-24s %-24s %-24s %s\n' "$build_type" "${opt:-?}" \
    "$linked" "$firmware $(verdict "$firmware" "$flash_budget" | cut -d' ' -f1)" \
    "$stack_cg $(verdict "$stack_cg" "$stack_budget" | cut -d' ' -f1)" "$stack_plain" \
    "$measured $(verdict "$measured" "$stack_budget" | cut -d' ' -f1)" \
    "$app $(verdict "$app" "$ram_budget" | cut -d' ' -f1)" >> "$SUMMARY_FILE"
fi
[ "$brief" = 1 ] && exit 0

echo "== libm and libc members linked into the image (from the linker map)"
"$python" "$here/m4_report.py" libm --map "$dir/auvmpc_m4_mission.map"
