#!/usr/bin/env bash
# Installs what is missing, builds and runs every test preset, prints ctest's summary line
# for each and exits non-zero if any preset fails.  .ci/run calls this.
#   tests/run.sh                 every preset: release asan aarch64 armhf cortex-m7 fuzz
#   tests/run.sh release armhf   only those
# Outside CI a preset whose toolchain is missing is skipped with a loud notice; in CI
# (CI=true) every preset must run.
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

"$ROOT/toolchains/install-packages.sh" all || {
  if [[ "${CI:-}" == "true" ]]; then echo "tests/run.sh: package install failed" >&2; exit 1; fi
  echo "tests/run.sh: WARNING: package install failed; presets without a toolchain are skipped" >&2
}

PRESETS=("$@")
if [[ ${#PRESETS[@]} -eq 0 ]]; then PRESETS=(release asan aarch64 armhf cortex-m7 fuzz); fi

toolchain_of() {
  case "$1" in
    aarch64) echo "aarch64-linux-gnu-g++ qemu-aarch64" ;;
    armhf) echo "arm-linux-gnueabihf-g++ qemu-arm" ;;
    cortex-m7) echo "arm-none-eabi-g++ qemu-system-arm" ;;
    fuzz) echo "clang++-14" ;;
    *) echo "g++" ;;
  esac
}

# ccache (when installed): paths relative to the checkout, so any clone of the same sources
# hits the cache; the sloppiness lets it cache the precompiled catch.hpp users.
export CCACHE_BASEDIR="$ROOT"
export CCACHE_SLOPPINESS="pch_defines,time_macros,include_file_mtime,include_file_ctime"

mkdir -p "$ROOT/build/logs"
failed=0
total_passed=0
total_failed=0
summary=()
for preset in "${PRESETS[@]}"; do
  missing_tools=()
  for tool in $(toolchain_of "$preset"); do command -v "$tool" >/dev/null || missing_tools+=("$tool"); done
  if [[ ${#missing_tools[@]} -gt 0 ]]; then
    if [[ "${CI:-}" == "true" ]]; then
      summary+=("$preset: FAILED (missing ${missing_tools[*]})"); failed=1; continue
    fi
    echo "!!!!! tests/run.sh: SKIPPING preset $preset: missing ${missing_tools[*]} !!!!!" >&2
    summary+=("$preset: SKIPPED (missing ${missing_tools[*]})"); continue
  fi
  log="$ROOT/build/logs/$preset.log"
  start=$(date +%s)
  echo "== $preset: cmake --workflow --preset $preset (log: build/logs/$preset.log)"
  cmake --workflow --preset "$preset" >"$log" 2>&1
  rc=$?
  seconds=$(( $(date +%s) - start ))
  line=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -1)
  if [[ $rc -ne 0 ]]; then
    failed=1
    echo "---- last lines of $preset log ----"; tail -40 "$log"; echo "----"
  fi
  if [[ -n "$line" ]]; then
    echo "$preset: $line"
    n=$(sed -E 's/.* out of ([0-9]+).*/\1/' <<<"$line")
    f=$(sed -E 's/.*passed, ([0-9]+) tests? failed.*/\1/' <<<"$line")
    total_passed=$((total_passed + n - f)); total_failed=$((total_failed + f))
  fi
  summary+=("$preset: $([[ $rc -eq 0 ]] && echo ok || echo FAILED) in ${seconds}s ${line:+($line)}")
done

echo
echo "== summary"
printf '  %s\n' "${summary[@]}"
if [[ $failed -ne 0 && $total_failed -eq 0 ]]; then total_failed=1; fi
echo "tests: ${total_passed} passed, ${total_failed} failed"
exit $failed
