#!/usr/bin/env bash
# ARM vs x86 from one commit (issue 21 item 5): builds the bench programs for the host
# (release preset) and for aarch64 / armhf (the aarch64-bench / armhf-bench presets) from
# this checkout, runs each program on x86 and under qemu-user in the same run, one after the
# other, and prints per bench the ARM/x86 ratio of every timed row's median and their
# geometric mean, plus whether the result fingerprints (cluster digests, pipeline model CRC)
# are the same on all three.
#
# What the figure is: TIME ratios (wall, or thread CPU where a bench prints it), ARM under
# qemu-user (TCG) / native x86, on this machine in this run.  Debian 12's qemu 7.2 ships no TCG plugins (no libinsn.so; `-plugin`
# finds nothing), so no guest instruction counts.  The ratio says nothing about real ARM
# silicon; it moves when the ARM build's code gets slower relative to the x86 build's
# (a lost NEON path, a slow libm call, a scalar fallback), which is what it is for.
# Under load, the process CPU seconds (user + sys, whole program including reading the data)
# are printed too; they are less disturbed by other processes than the wall medians.
#
# Usage: tests/bench/arm_relative.sh [--no-build] [--repeat N] [--arch aarch64|armhf|both]
#                                     [--benches "cluster preprocess track pipeline"]
#   --repeat N   passed to every bench (default 5; benches time N runs after a warm-up)
#   --no-build   use the binaries already in build/{release,aarch64-bench,armhf-bench}/bin
# Data: $OTL_DATA_DIR or ../shared/data/kitti (the benches' default); benches without it
# run their synthetic cases only.  Takes ~30 min at --repeat 3 on the shared 2-core VM
# under load (each qemu run of the cluster bench ~5-10 min); less with --benches / --arch.
# Not part of ctest or CI (qemu runs are minutes).  Outputs land in build/arm-relative/.
set -euo pipefail

cd "$(dirname "$0")/../.."
root=$PWD
repeat=5
build=1
arches="aarch64 armhf"
benches="cluster preprocess track pipeline"
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    --repeat) repeat="$2"; shift ;;
    --arch) if [ "$2" = both ]; then arches="aarch64 armhf"; else arches="$2"; fi; shift ;;
    --benches) benches="$2"; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | grep '^#'; exit 0 ;;
    *) echo "$0: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
for arch in $arches; do
  case "$arch" in aarch64|armhf) ;; *) echo "$0: --arch must be aarch64, armhf or both, not '$arch'" >&2; exit 2 ;; esac
done

targets=""
for b in $benches; do targets="$targets otl_bench_$b"; done

qemu_of() {
  case "$1" in
    aarch64) echo "qemu-aarch64 -L /usr/aarch64-linux-gnu" ;;
    armhf) echo "qemu-arm -L /usr/arm-linux-gnueabihf" ;;
  esac
}

if [ "$build" = 1 ]; then
  export CCACHE_BASEDIR=$root
  for preset in release $(for a in $arches; do echo "$a-bench"; done); do
    echo "== build $preset:$targets"
    cmake --preset "$preset" >/dev/null
    # shellcheck disable=SC2086
    cmake --build "build/$preset" -j2 --target $targets >/dev/null
  done
fi

out=$root/build/arm-relative
mkdir -p "$out"
commit=$(git rev-parse --short=12 HEAD)
if [ -n "$(git status --porcelain --untracked-files=no)" ]; then commit="$commit+changes"; fi
echo "== commit $commit, repeat $repeat, $(date -u '+%Y-%m-%d %H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg)"

# Runs one program, output to $2, process CPU seconds (user + sys of the children) to $2.cpu.
run_timed() {
  local cmd="$1" file="$2"
  local t0 t1
  t0=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
  # shellcheck disable=SC2086
  ( $cmd --repeat "$repeat" >"$file" 2>&1 ) || { echo "FAILED: $cmd (see $file)" >&2; return 1; }
  t1=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
  awk -v a="$t0" -v b="$t1" -v hz="$(getconf CLK_TCK)" 'BEGIN { printf "%.2f\n", (b - a) / hz }' >"$file.cpu"
}

status=0
for b in $benches; do
  x86=$root/build/release/bin/otl_bench_$b
  [ -x "$x86" ] || { echo "missing $x86 (build without --no-build)" >&2; exit 1; }
  run_timed "$x86" "$out/$b.x86.txt" || status=1
  for arch in $arches; do
    bin=$root/build/$arch-bench/bin/otl_bench_$b
    [ -f "$bin" ] || { echo "missing $bin (build without --no-build)" >&2; exit 1; }
    run_timed "$(qemu_of "$arch") $bin" "$out/$b.$arch.txt" || status=1
  done
  /usr/bin/python3 "$root/tests/bench/tools/arm_compare.py" "$b" "$out" $arches || status=1
done
exit $status
