#!/bin/sh
# Size and memory report of auvmpc on the Cortex-M4F (run by `cmake --build <build> --target
# auvmpc_size_report`, which builds everything first):
#
#   sh size_report.sh ARM_PREFIX IMAGE_BUILD_DIR [HOST_SIZES_FLOAT] [HOST_SIZES_DOUBLE] [PYTHON]
#                     [MISSION_OUTPUT]
#
# ARM_PREFIX       prefix of the GNU Arm tools, e.g. /usr/bin/arm-none-eabi-
# IMAGE_BUILD_DIR  a build of embedded/ with the cross toolchain (library, sizes object, image)
# HOST_SIZES_*     host programs built from sizes.c (-DAUVMPC_SIZES_MAIN) for float and double
# PYTHON           python3, for the stack and libm parts (m4_report.py)
# MISSION_OUTPUT   output of the image under QEMU, for the measured stack high-water mark
set -eu
prefix=$1
dir=$2
host_float=${3:-}
host_double=${4:-}
python=${5:-python3}
run_out=${6:-}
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
echo "== library sections (${prefix}size on lib$lib.a: every function, libm and libc excluded)"
"${prefix}size" -t "$archive" | sed "s|$archive|lib$lib.a|"
text=$("${prefix}size" -t "$archive" | tail -n 1 | awk '{print $1 + $2}')
echo "flash (library .text + .data): $text bytes = $(awk "BEGIN{printf \"%.1f\", $text/1024}") KiB; budget 24 KiB: $( [ "$text" -le 24576 ] && echo ok || echo EXCEEDED)"
echo

echo "== sizeof of the workspace structs, bytes (AUVMPC_N_MAX, AUVMPC_KMAX_MAX, AUVMPC_WAYPOINTS_MAX defaults)"
tmp=${TMPDIR:-/tmp}/auvmpc_sizes.$$
symbol_sizes() { # object file -> "name bytes" lines, in declaration order
  "${prefix}nm" -S -p "$1" | while read -r _addr size _kind name; do
    case $name in auvmpc_sizeof_*) printf '%s %d\n' "${name#auvmpc_sizeof_}" "0x$size" ;; esac
  done
}
symbol_sizes "$sizes_obj" > "$tmp.m4"
# The same structs sized for the presets (N = 25 horizon steps, kmax = 3, the 17 waypoints of
# Table 2): what a firmware that sets the size macros to its settings would pay.
"${prefix}gcc" $cpu -std=c99 -DAUVMPC_USE_FLOAT=1 -DAUVMPC_N_MAX=25 -DAUVMPC_KMAX_MAX=3 \
  -DAUVMPC_WAYPOINTS_MAX=17 -I"$here/../include" -c "$here/sizes.c" -o "$tmp.o"
symbol_sizes "$tmp.o" > "$tmp.m4p"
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
app=$(awk '$1 == "auvmpc_autopilot" {print $2}' "$tmp.m4p")
echo "all workspaces of one autopilot (sizeof auvmpc_autopilot, M4 float): $ap bytes = $(awk "BEGIN{printf \"%.2f\", $ap/1024}") KiB; budget 12 KiB: $( [ "$ap" -le 12288 ] && echo ok || echo EXCEEDED) ($app bytes with the preset sizes)"
echo "(the M4 and host layouts differ where a struct holds an enum: arm-none-eabi uses short enums)"
rm -f "$tmp.m4" "$tmp.m4p" "$tmp.o" "$tmp.hf" "$tmp.hd"
echo

echo "== stack of one auvmpc_autopilot_step"
"$python" "$here/m4_report.py" stack --ci-dir "$objects" --objdump "${prefix}objdump" --elf "$image"
if [ -n "$run_out" ] && [ -f "$run_out" ]; then
  measured=$(sed -n 's/^E .*stack=\([0-9-]*\).*/\1/p' "$run_out")
  echo "measured in QEMU over the Table 2 segment (stack painted below the caller before each step): $measured bytes"
fi
echo "budget 1 KiB (1024 bytes)"
echo

echo "== libm and libc members linked into the image (from the linker map)"
"$python" "$here/m4_report.py" libm --map "$dir/auvmpc_m4_mission.map"
