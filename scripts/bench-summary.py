#!/usr/bin/env python3
"""Prints the benchmarks' criterion medians as the Markdown tables of
BENCHMARKS.md.

Run after `cargo bench -p fixel-host-tests --bench raster` and/or `--bench
scene3d`; reads criterion's estimates under target/criterion (or
$CARGO_TARGET_DIR/criterion).

- raster: each group is named `<workload>_<T>tri_<P>px`; a median time t
  gives P / t pixels and T / t screen-space triangles per second through
  the rasterizer alone.
- scene3d: the benchmark sphere's frame times, `benchmark/<shading>/<mode>`
  (`draw_mesh`) and `.../cached` (`draw_mesh_cached`), frame clear included.
"""

import json
import os
import re
import sys
from pathlib import Path

GROUP = re.compile(r"^(?P<name>.+)_(?P<tri>\d+)tri_(?P<px>\d+)px$")


def median_ms(estimates: Path) -> float:
    return json.loads(estimates.read_text())["median"]["point_estimate"] / 1e6


def raster_table(root: Path) -> list:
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
        return []
    lines = [
        "| workload | shading | mode | median (ms) | Mpixel/s | triangles/s, rasterizer alone |",
        "|---|---|---|---:|---:|---:|",
    ]
    for name, shading, mode, ms, mpx, tris in rows:
        lines.append(f"| {name} | {shading} | {mode} | {ms:.3f} | {mpx:.1f} | {tris:,.0f} |")
    return lines


SCENE = re.compile(r"^benchmark/(?P<shading>[a-z]+)/(?P<mode>[a-z]+)(?P<cached>/cached)?$")
SHADINGS = {"flat": "flat", "gouraud": "Gouraud", "phong": "Phong"}


def scene3d_table(root: Path) -> list:
    times = {}
    for bench in root.glob("*/new/benchmark.json") if root.is_dir() else []:
        m = SCENE.match(json.loads(bench.read_text()).get("group_id", ""))
        if m:
            key = (m["shading"], m["mode"])
            times.setdefault(key, {})[bool(m["cached"])] = median_ms(
                bench.parent / "estimates.json"
            )
    if not times:
        return []
    lines = [
        "| shading | mode | `draw_mesh` (ms) | `draw_mesh_cached` (ms) |",
        "|---|---|---:|---:|",
    ]
    fmt = lambda t: "-" if t is None else f"{t:.3f}"
    for shading in SHADINGS:
        for mode in ("exact", "fast"):
            t = times.get((shading, mode))
            if t is not None:
                lines.append(
                    f"| {SHADINGS[shading]} | {mode} | {fmt(t.get(False))} | {fmt(t.get(True))} |"
                )
    return lines


def main() -> int:
    root = Path(os.environ.get("CARGO_TARGET_DIR", "target")) / "criterion"
    tables = [t for t in (raster_table(root), scene3d_table(root)) if t]
    if not tables:
        print(f"no criterion results under {root}", file=sys.stderr)
        return 1
    print("\n\n".join("\n".join(t) for t in tables))
    return 0


if __name__ == "__main__":
    sys.exit(main())
