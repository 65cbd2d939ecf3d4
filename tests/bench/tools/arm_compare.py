#!/usr/bin/python3
"""Compares one bench program's x86 output with its ARM outputs (tests/bench/arm_relative.sh).

arm_compare.py BENCH DIR ARCH...: reads DIR/BENCH.x86.txt and DIR/BENCH.ARCH.txt (+ .cpu),
prints per timed row the ARM / x86 ratio of its median (as the bench measured it: wall time,
or thread CPU time where the row has both),
the geometric mean over the rows, the ratio of the processes' CPU seconds, and whether the
result fingerprint lines (digest / fingerprint) are identical.  Exit status 1 when a row is
missing on one side.
"""
import math
import re
import sys

# bench.hpp rows: "NAME   median   123.45 us  (p10 ...)"; the pipeline bench's rows:
# "  NAME   wall   1234 /   2345 us  cpu   1100 /   2000 us" (median / p99): there the thread
# CPU median is taken, which other processes on a loaded machine disturb less.
ROW = re.compile(r"^(?P<name>.*?)\s+(?:median|wall)\s+(?P<us>[0-9]+(?:\.[0-9]+)?)\s*(?:us|/)")
CPU = re.compile(r"\scpu\s+(?P<us>[0-9]+(?:\.[0-9]+)?)\s*/")
FINGERPRINT = re.compile(r"digest|fingerprint", re.IGNORECASE)


def parse(path):
    rows, prints, seen = {}, [], {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if FINGERPRINT.search(line):
                prints.append(line.strip())
            m = ROW.match(line)
            if not m:
                continue
            name = m.group("name").strip()
            seen[name] = seen.get(name, 0) + 1
            if seen[name] > 1:  # a repeated name (e.g. per-clock tables): keep them apart
                name = f"{name} #{seen[name]}"
            cpu = CPU.search(line)
            rows[name] = float((cpu or m).group("us"))
    return rows, prints


def cpu_seconds(path):
    try:
        with open(path + ".cpu", encoding="utf-8") as f:
            return float(f.read().strip())
    except (OSError, ValueError):
        return float("nan")


def main():
    if len(sys.argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    bench, directory, arches = sys.argv[1], sys.argv[2], sys.argv[3:]
    base = f"{directory}/{bench}"
    x86_rows, x86_prints = parse(f"{base}.x86.txt")
    runs = {arch: parse(f"{base}.{arch}.txt") for arch in arches}
    ok = True
    print(f"\n## otl_bench_{bench}: ARM under qemu-user / native x86, median per row (wall; thread CPU where printed)")
    width = max([len(n) for n in x86_rows] + [20])
    print(f"{'row':<{width}}  {'x86 us':>10}" + "".join(f"  {a + ' us':>12}  {'ratio':>7}" for a in arches))
    logs = {arch: [] for arch in arches}
    for name, us in x86_rows.items():
        line = f"{name:<{width}}  {us:10.1f}"
        for arch in arches:
            other = runs[arch][0].get(name)
            if other is None:
                line += f"  {'missing':>12}  {'':>7}"
                ok = False
                continue
            ratio = other / us if us > 0 else float("nan")
            if ratio > 0 and math.isfinite(ratio):
                logs[arch].append(math.log(ratio))
            line += f"  {other:12.1f}  {ratio:7.2f}"
        print(line)
    if not x86_rows:
        print("(no timed rows: data missing or the bench skipped)")
    x86_cpu = cpu_seconds(f"{base}.x86.txt")
    for arch in arches:
        geo = math.exp(sum(logs[arch]) / len(logs[arch])) if logs[arch] else float("nan")
        arm_cpu = cpu_seconds(f"{base}.{arch}.txt")
        cpu_ratio = arm_cpu / x86_cpu if x86_cpu > 0 else float("nan")
        # Not a failure: the cluster digests include yaw (atan2), whose last bit libm may
        # round differently per platform (docs/benchmarks.md "## ARM"); printed to be seen.
        same = runs[arch][1] == x86_prints
        print(f"{bench} {arch}: geometric mean of {len(logs[arch])} row ratios x{geo:.2f}; "
              f"process CPU {arm_cpu:.1f} s / {x86_cpu:.1f} s = x{cpu_ratio:.2f}; "
              f"fingerprints ({len(x86_prints)} lines) {'identical to x86' if same else 'DIFFERENT from x86'}")
        if not same:
            for a, b in zip(x86_prints, runs[arch][1]):
                if a != b:
                    print(f"  x86:   {a}\n  {arch}: {b}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
