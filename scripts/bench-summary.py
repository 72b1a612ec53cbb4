#!/usr/bin/env python3
"""Prints the raster benchmarks' medians as a Markdown table.

Run after `cargo bench -p fixel-host-tests --bench raster`; reads criterion's
estimates under target/criterion (or $CARGO_TARGET_DIR/criterion). Each group
is named `<workload>_<T>tri_<P>px`; a median time t gives P / t pixels and
T / t triangles per second.
"""

import json
import os
import re
import sys
from pathlib import Path

GROUP = re.compile(r"^(?P<name>.+)_(?P<tri>\d+)tri_(?P<px>\d+)px$")


def main() -> int:
    root = Path(os.environ.get("CARGO_TARGET_DIR", "target")) / "criterion"
    rows = []
    for group in sorted(root.iterdir()) if root.is_dir() else []:
        m = GROUP.match(group.name)
        if not m:
            continue
        for bench in sorted(group.glob("*/new/benchmark.json")):
            shading, mode = json.loads(bench.read_text())["function_id"].split("/")
            estimates = json.loads((bench.parent / "estimates.json").read_text())
            median_ns = estimates["median"]["point_estimate"]
            seconds = median_ns * 1e-9
            rows.append(
                (
                    m["name"],
                    shading.replace("_z", " + Z"),
                    mode,
                    median_ns / 1e6,
                    int(m["px"]) / seconds / 1e6,
                    int(m["tri"]) / seconds,
                )
            )
    if not rows:
        print(f"no criterion results under {root}", file=sys.stderr)
        return 1
    print("| workload | shading | mode | median (ms) | Mpixel/s | triangles/s |")
    print("|---|---|---|---:|---:|---:|")
    for name, shading, mode, ms, mpx, tris in rows:
        print(f"| {name} | {shading} | {mode} | {ms:.3f} | {mpx:.1f} | {tris:,.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
