#!/usr/bin/python3
"""Draws the SVG charts of docs/benchmarks.md from the CSVs in docs/bench/.

Standard library only (no plotting package): every chart is SVG written by
hand. Run from the repository root:

    /usr/bin/python3 scripts/bench_charts.py

Inputs (each written from a benchmark program's output, see docs/benchmarks.md):
    docs/bench/kernel.csv          kernel_benchmark medians, before and after
    docs/bench/cost_model.csv      build/tests/cost_model
    docs/bench/brute_force.csv     build/tests/brute_force_comparison, per world
    docs/bench/ompl_comparison.csv build/tests/ompl_comparison --csv
    docs/bench/service.csv         parapath_loadgen, before and after
    docs/bench/shortest_scaling.csv shortest_benchmark's BM_ShortestScaling, lazy and full
    docs/bench/scaling_before.csv  build/tests/scaling_benchmark --benchmark_out=...
    docs/bench/scaling_after.csv     --benchmark_out_format=csv, before and after
Outputs: docs/images/bench_*.svg. Prints the fitted log-log slopes of the cost
model and of the scaling benchmark.
"""

import csv
import math
import os
import statistics
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = os.path.join(ROOT, "docs", "bench")
IMAGES = os.path.join(ROOT, "docs", "images")
COLORS = ["#4c78a8", "#f58518", "#54a24b", "#e45756", "#72b7b2", "#b279a2", "#9d755d"]
FONT = 'font-family="sans-serif" font-size="12"'


def read_csv(name):
    path = os.path.join(BENCH, name)
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def esc(text):
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


class Svg:
    def __init__(self, width, height, title):
        self.w, self.h = width, height
        self.parts = [
            f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
            f'viewBox="0 0 {width} {height}">',
            f'<rect width="{width}" height="{height}" fill="white"/>',
            f'<text x="{width / 2}" y="20" text-anchor="middle" {FONT} '
            f'font-weight="bold">{esc(title)}</text>',
        ]

    def add(self, s):
        self.parts.append(s)

    def text(self, x, y, s, anchor="start", extra=""):
        self.add(f'<text x="{x:.1f}" y="{y:.1f}" text-anchor="{anchor}" {FONT} {extra}>'
                 f"{esc(s)}</text>")

    def line(self, x1, y1, x2, y2, color="#999", width=1, dash=""):
        d = f' stroke-dasharray="{dash}"' if dash else ""
        self.add(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" '
                 f'stroke="{color}" stroke-width="{width}"{d}/>')

    def save(self, name):
        os.makedirs(IMAGES, exist_ok=True)
        with open(os.path.join(IMAGES, name), "w") as f:
            f.write("\n".join(self.parts + ["</svg>"]) + "\n")
        print("wrote docs/images/" + name)


def grouped_bars(name, title, groups, series, values, unit, log=False, fmt="{:.3g}"):
    """values[g][s]: bar of series s in group g (None: no bar)."""
    width, height = 170 + 120 * len(groups) * max(1, len(series)) // 2, 380
    width = max(width, 560)
    left, right, top, bottom = 70, 20, 40, 90
    svg = Svg(width, height, title)
    flat = [v for row in values for v in row if v is not None and v > 0]
    vmax = max(flat)
    vmin = min(flat)
    if log:
        lo = 10 ** math.floor(math.log10(vmin))
        hi = 10 ** math.ceil(math.log10(vmax))
    else:
        lo, hi = 0.0, vmax * 1.15

    def y_of(v):
        if log:
            t = (math.log10(v) - math.log10(lo)) / (math.log10(hi) - math.log10(lo))
        else:
            t = (v - lo) / (hi - lo)
        return top + (1 - t) * (height - top - bottom)

    # Axis and grid.
    if log:
        ticks = [lo * 10 ** k for k in range(int(round(math.log10(hi / lo))) + 1)]
    else:
        step = 10 ** math.floor(math.log10(hi / 5))
        for m in (1, 2, 5, 10):
            if hi / (step * m) <= 6:
                step *= m
                break
        ticks = [step * k for k in range(int(hi / step) + 1)]
    for t in ticks:
        y = y_of(t) if t > 0 or not log else None
        if y is None:
            continue
        svg.line(left, y, width - right, y, "#e0e0e0")
        svg.text(left - 6, y + 4, fmt.format(t), "end")
    svg.text(16, top + (height - top - bottom) / 2, unit, "middle",
             f'transform="rotate(-90 16 {top + (height - top - bottom) / 2})"')
    plot_w = width - left - right
    gw = plot_w / len(groups)
    bw = gw * 0.8 / max(1, len(series))
    for gi, g in enumerate(groups):
        x0 = left + gi * gw + gw * 0.1
        for si, _ in enumerate(series):
            v = values[gi][si]
            if v is None or v <= 0:
                continue
            y = y_of(v)
            base = y_of(lo) if log else y_of(0)
            svg.add(f'<rect x="{x0 + si * bw:.1f}" y="{y:.1f}" width="{bw - 2:.1f}" '
                    f'height="{base - y:.1f}" fill="{COLORS[si % len(COLORS)]}"/>')
            svg.text(x0 + si * bw + bw / 2, y - 4, fmt.format(v), "middle",
                     'font-size="10"')
        lines = g.split("\n")
        for li, ln in enumerate(lines):
            svg.text(left + gi * gw + gw / 2, height - bottom + 16 + 14 * li, ln, "middle")
    svg.line(left, y_of(lo) if log else y_of(0), width - right,
             y_of(lo) if log else y_of(0), "#333")
    # Legend: items left to right, wrapped into a second row when they would
    # run past the right edge (about 6.5 px a character at font size 12).
    advances = [16 + 6.5 * len(s) + 24 for s in series]
    rows, x = [[]], left
    for si, adv in enumerate(advances):
        if rows[-1] and x + adv - 24 > width - right:
            rows.append([])
            x = left
        rows[-1].append((si, x))
        x += adv
    for ri, row in enumerate(rows):
        y = height - 24 - 18 * (len(rows) - 1 - ri)
        for si, x in row:
            svg.add(f'<rect x="{x:.0f}" y="{y}" width="12" height="12" '
                    f'fill="{COLORS[si % len(COLORS)]}"/>')
            svg.text(x + 16, y + 10, series[si])
    svg.save(name)


def kernel_chart():
    rows = read_csv("kernel.csv")
    if not rows:
        return
    groups = [r["benchmark"].replace(" ", "\n", 1) for r in rows]
    values = [[float(r["before"]) if r["before"] else None, float(r["after"])] for r in rows]
    grouped_bars("bench_kernel.svg", "Kernel: M edge-slices/s per thread (median)", groups,
                 ["before (baseline x86-64, scalar)", "after (run-time AVX-512)"], values,
                 "M edge-slices / s / thread", fmt="{:.0f}")


def cost_model_chart():
    rows = read_csv("cost_model.csv")
    if not rows:
        return
    pts = [(int(r["edges"]), int(r["slices"]), int(r["edge_slices"]), float(r["seconds"]))
           for r in rows]
    # Least squares on log t = a + b log(E N), and on log t = c + p log E + q log N.
    xs = [math.log10(p[2]) for p in pts]
    ys = [math.log10(p[3]) for p in pts]
    n = len(pts)
    mx, my = sum(xs) / n, sum(ys) / n
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    a = my - b * mx
    per = [p[3] / p[2] for p in pts]
    big = [p[3] / p[2] for p in pts if p[2] >= 1e7]
    # Two-variable fit by normal equations.
    le = [math.log10(p[0]) for p in pts]
    ln = [math.log10(p[1]) for p in pts]
    sums = {}
    cols = [[1.0] * n, le, ln]
    ata = [[sum(ci[k] * cj[k] for k in range(n)) for cj in cols] for ci in cols]
    aty = [sum(ci[k] * ys[k] for k in range(n)) for ci in cols]
    coef = solve3(ata, aty)
    print(f"cost model: {n} points; log-log slope of time against edges x slices: {b:.3f}")
    print(f"  separately: time ~ E^{coef[1]:.3f} N^{coef[2]:.3f}")
    print(f"  time per edge-slice: median {statistics.median(per) * 1e9:.2f} ns over all "
          f"points, {statistics.median(big) * 1e9:.2f} ns over points with >= 1e7 "
          f"edge-slices ({len(big)} points)")
    width, height = 640, 440
    left, right, top, bottom = 70, 150, 40, 60
    svg = Svg(width, height, "Mapping time against edges x slices (one thread)")
    x_lo, x_hi = 10 ** math.floor(min(xs)), 10 ** math.ceil(max(xs))
    y_lo, y_hi = 10 ** math.floor(min(ys)), 10 ** math.ceil(max(ys))

    def px(v):
        return left + (math.log10(v) - math.log10(x_lo)) / (
            math.log10(x_hi) - math.log10(x_lo)) * (width - left - right)

    def py(v):
        return top + (1 - (math.log10(v) - math.log10(y_lo)) /
                      (math.log10(y_hi) - math.log10(y_lo))) * (height - top - bottom)

    for k in range(int(math.log10(x_lo)), int(math.log10(x_hi)) + 1):
        svg.line(px(10 ** k), top, px(10 ** k), height - bottom, "#e0e0e0")
        svg.text(px(10 ** k), height - bottom + 16, f"1e{k}", "middle")
    for k in range(int(math.log10(y_lo)), int(math.log10(y_hi)) + 1):
        svg.line(left, py(10 ** k), width - right, py(10 ** k), "#e0e0e0")
        svg.text(left - 6, py(10 ** k) + 4, f"1e{k} s", "end")
    svg.text((left + width - right) / 2, height - 20, "edges x slices", "middle")
    # Fitted line.
    svg.line(px(x_lo), py(10 ** (a + b * math.log10(x_lo))), px(x_hi),
             py(10 ** (a + b * math.log10(x_hi))), "#333", 1, "4 3")
    slice_counts = sorted({p[1] for p in pts})
    for ci, s in enumerate(slice_counts):
        color = COLORS[ci % len(COLORS)]
        for p in pts:
            if p[1] == s:
                svg.add(f'<circle cx="{px(p[2]):.1f}" cy="{py(p[3]):.1f}" r="4" '
                        f'fill="{color}"/>')
        svg.add(f'<circle cx="{width - right + 20}" cy="{top + 10 + 18 * ci}" r="4" '
                f'fill="{color}"/>')
        svg.text(width - right + 30, top + 14 + 18 * ci, f"N = {s}")
    svg.text(width - right + 12, top + 30 + 18 * len(slice_counts), f"slope {b:.3f}")
    svg.text(width - right + 12, top + 46 + 18 * len(slice_counts),
             f"{statistics.median(big) * 1e9:.2f} ns / edge-slice")
    svg.text(width - right + 12, top + 62 + 18 * len(slice_counts), "(dashed: fit)")
    svg.save("bench_cost_model.svg")


def shortest_scaling_chart():
    """SHORTEST's time per query against the scene's edges, lazy and full."""
    rows = read_csv("shortest_scaling.csv")
    if not rows:
        return
    modes = ["lazy", "full"]
    pts = {m: sorted((int(r["edges"]), float(r["us"])) for r in rows if r["mode"] == m)
           for m in modes}
    width, height = 640, 420
    left, right, top, bottom = 80, 170, 40, 60
    svg = Svg(width, height, "SHORTEST, a local query: time against the scene's edges")
    xs = [e for m in modes for e, _ in pts[m]]
    ys = [t for m in modes for _, t in pts[m]]
    x_lo, x_hi = 10 ** math.floor(math.log10(min(xs))), 10 ** math.ceil(math.log10(max(xs)))
    y_lo, y_hi = 10 ** math.floor(math.log10(min(ys))), 10 ** math.ceil(math.log10(max(ys)))

    def px(v):
        return left + (math.log10(v) - math.log10(x_lo)) / (
            math.log10(x_hi) - math.log10(x_lo)) * (width - left - right)

    def py(v):
        return top + (1 - (math.log10(v) - math.log10(y_lo)) /
                      (math.log10(y_hi) - math.log10(y_lo))) * (height - top - bottom)

    for k in range(int(math.log10(x_lo)), int(math.log10(x_hi)) + 1):
        svg.line(px(10 ** k), top, px(10 ** k), height - bottom, "#e0e0e0")
        svg.text(px(10 ** k), height - bottom + 16, f"1e{k}", "middle")
    for k in range(int(math.log10(y_lo)), int(math.log10(y_hi)) + 1):
        svg.line(left, py(10 ** k), width - right, py(10 ** k), "#e0e0e0")
        svg.text(left - 6, py(10 ** k) + 4, f"1e{k} us", "end")
    svg.text((left + width - right) / 2, height - 20, "edges in the scene", "middle")
    for ci, m in enumerate(modes):
        color = COLORS[ci]
        p = pts[m]
        for (e0, t0), (e1, t1) in zip(p, p[1:]):
            svg.line(px(e0), py(t0), px(e1), py(t1), color, 2)
        for e, t in p:
            svg.add(f'<circle cx="{px(e):.1f}" cy="{py(t):.1f}" r="4" fill="{color}"/>')
        # Log-log slope by least squares.
        lx = [math.log10(e) for e, _ in p]
        ly = [math.log10(t) for _, t in p]
        mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
        slope = sum((x - mx) * (y - my) for x, y in zip(lx, ly)) / sum(
            (x - mx) ** 2 for x in lx)
        print(f"shortest scaling: {m}: log-log slope {slope:.3f} over {len(p)} sizes")
        svg.add(f'<circle cx="{width - right + 20}" cy="{top + 10 + 36 * ci}" r="4" '
                f'fill="{color}"/>')
        svg.text(width - right + 30, top + 14 + 36 * ci, "lazy (default)" if m == "lazy"
                 else "full CPS (before)")
        svg.text(width - right + 30, top + 30 + 36 * ci, f"slope {slope:.2f}")
    svg.save("bench_shortest_scaling.svg")


def solve3(m, v):
    # Gaussian elimination for the 3x3 normal equations.
    a = [row[:] + [v[i]] for i, row in enumerate(m)]
    for i in range(3):
        p = max(range(i, 3), key=lambda r: abs(a[r][i]))
        a[i], a[p] = a[p], a[i]
        for r in range(3):
            if r != i:
                f = a[r][i] / a[i][i]
                a[r] = [x - f * y for x, y in zip(a[r], a[i])]
    return [a[i][3] / a[i][i] for i in range(3)]


def brute_force_chart():
    rows = read_csv("brute_force.csv")
    if not rows:
        return
    groups = [f'{r["world"]}\ngrid 1/{r["rho_grid"]}' for r in rows]
    values = [[float(r["kernel_us"]), float(r["sampler_us"])] for r in rows]
    grouped_bars("bench_brute_force.svg",
                 "Time per slice: kernel against CPS sampling at 1e-4 in rho (log scale)",
                 groups, ["Geometry Mapping kernel", "sampler (chords, rho grid + bisection)"],
                 values, "microseconds per slice", log=True, fmt="{:.3g}")


def ompl_chart():
    rows = read_csv("ompl_comparison.csv")
    if not rows:
        return
    groups, values = [], []
    for feasible, label in ((1, "feasible\n(a parabola exists)"),
                            (0, "infeasible\n(no parabola)")):
        sel = [r for r in rows if int(r["feasible"]) == feasible]
        if not sel:
            continue
        solved = [r for r in sel if int(r["ompl_solved"])]
        groups.append(label + f"\n{len(sel)} queries")
        values.append([
            statistics.median(float(r["parapath_cpu_s"]) for r in sel) * 1e6,
            statistics.median(float(r["first_found_cpu_s"]) for r in sel) * 1e6,
            statistics.median(float(r["ompl_cpu_s"]) for r in sel) * 1e6,
            statistics.median(float(r["ompl_s"]) + float(r["simplify_s"]) for r in solved) *
            1e6 if solved else None,
        ])
    grouped_bars("bench_ompl.svg",
                 "Median time per query: Parapath against OMPL RRT-Connect (log scale)",
                 groups, ["Parapath SHORTEST (CPU)", "Parapath FIRST_FOUND (CPU)",
                          "RRT-Connect first path (CPU)",
                          "RRT-Connect + simplifyMax (wall)"], values, "microseconds",
                 log=True, fmt="{:.0f}")
    groups, values = [], []
    sel = [r for r in rows if int(r["feasible"]) == 1 and int(r["ompl_solved"]) == 1]
    if sel:
        groups.append(f"feasible queries\n{len(sel)}")
        values.append([statistics.median(float(r["parapath_length"]) for r in sel),
                       statistics.median(float(r["first_found_length"]) for r in sel),
                       statistics.median(float(r["ompl_length"]) for r in sel),
                       statistics.median(float(r["simplified_length"]) for r in sel)])
        grouped_bars("bench_ompl_length.svg", "Median path length (world units)", groups,
                     ["Parapath SHORTEST", "Parapath FIRST_FOUND", "RRT-Connect first path",
                      "RRT-Connect simplified"], values, "length", fmt="{:.1f}")


def service_chart():
    rows = read_csv("service.csv")
    if not rows:
        return
    groups = [f'{r["scene"]}\nC = {r["concurrency"]}' for r in rows]
    grouped_bars("bench_service.svg", "PlanPath p50 latency, before and after (log scale)",
                 groups, ["before", "after"],
                 [[float(r["p50_before_us"]), float(r["p50_after_us"])] for r in rows],
                 "microseconds", log=True, fmt="{:.0f}")
    grouped_bars("bench_service_throughput.svg", "PlanPath throughput, before and after",
                 groups, ["before", "after"],
                 [[float(r["calls_s_before"]), float(r["calls_s_after"])] for r in rows],
                 "calls / s", log=True, fmt="{:.0f}")


def read_gbench(name):
    """Google Benchmark's CSV output (rows after the header line that starts
    with "name"): {benchmark: [(edges, cpu ms)]} for the scaling benchmarks."""
    path = os.path.join(BENCH, name)
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("name,"))
    out = {}
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
    for r in csv.DictReader(lines[start:]):
        name = r["name"].strip('"').split("::")[-1]
        if "/" not in name or r.get("error_occurred") == "true":
            continue
        bench, arg = name.split("/")[:2]
        if bench not in ("BM_Validate", "BM_Verify", "BM_Shortest", "BM_Chain"):
            continue
        if "_" in arg:  # aggregates (_mean, _median, ...): keep the median
            arg, agg = arg.split("_", 1)
            if agg != "median":
                continue
        edges = float(r["edges"]) if r.get("edges") else float(arg)
        ms = float(r["cpu_time"]) * scale[r["time_unit"]]
        out.setdefault(bench, []).append((edges, ms))
    return out


def fit_slope(pts):
    if len(pts) < 2:
        return float("nan")
    xs = [math.log10(e) for e, _ in pts]
    ys = [math.log10(t) for _, t in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def scaling_chart():
    before = read_gbench("scaling_before.csv") or {}
    after = read_gbench("scaling_after.csv")
    if not after:
        return
    names = {"BM_Validate": "validate S", "BM_Verify": "verify a curve",
             "BM_Shortest": "SHORTEST plan", "BM_Chain": "chain plan (allow_chain)"}
    series = []
    for ci, bench in enumerate(["BM_Validate", "BM_Verify", "BM_Shortest", "BM_Chain"]):
        for version, data, dash in (("before", before, "5 4"), ("after", after, "")):
            pts = sorted(data.get(bench, []))
            if pts:
                series.append((bench, version, pts, COLORS[ci], dash))
    all_pts = [p for s in series for p in s[2]]
    xs = [math.log10(e) for e, _ in all_pts]
    ys = [math.log10(t) for _, t in all_pts]
    width, height = 760, 480
    left, right, top, bottom = 80, 250, 40, 60
    svg = Svg(width, height, "A fixed local query as the scene grows (CPU time, one thread)")
    x_lo, x_hi = 10 ** math.floor(min(xs)), 10 ** math.ceil(max(xs))
    y_lo, y_hi = 10 ** math.floor(min(ys)), 10 ** math.ceil(max(ys))

    def px(v):
        return left + (math.log10(v) - math.log10(x_lo)) / (
            math.log10(x_hi) - math.log10(x_lo)) * (width - left - right)

    def py(v):
        return top + (1 - (math.log10(v) - math.log10(y_lo)) /
                      (math.log10(y_hi) - math.log10(y_lo))) * (height - top - bottom)

    for k in range(int(math.log10(x_lo)), int(math.log10(x_hi)) + 1):
        svg.line(px(10 ** k), top, px(10 ** k), height - bottom, "#e0e0e0")
        svg.text(px(10 ** k), height - bottom + 16, f"1e{k}", "middle")
    for k in range(int(math.log10(y_lo)), int(math.log10(y_hi)) + 1):
        svg.line(left, py(10 ** k), width - right, py(10 ** k), "#e0e0e0")
        svg.text(left - 6, py(10 ** k) + 4, f"1e{k} ms", "end")
    svg.text((left + width - right) / 2, height - 20, "scene edges", "middle")
    for si, (bench, version, pts, color, dash) in enumerate(series):
        for (e0, t0), (e1, t1) in zip(pts, pts[1:]):
            svg.line(px(e0), py(t0), px(e1), py(t1), color, 2, dash)
        for e, t in pts:
            svg.add(f'<circle cx="{px(e):.1f}" cy="{py(t):.1f}" r="3" fill="{color}"/>')
        slope = fit_slope(pts)
        print(f"scaling {bench} {version}: slope {slope:.3f} over {len(pts)} sizes")
        y = top + 10 + 18 * si
        svg.line(width - right + 12, y, width - right + 36, y, color, 2, dash)
        svg.text(width - right + 42, y + 4, f"{names[bench]}, {version}: slope {slope:.2f}")
    svg.text(width - right + 12, top + 24 + 18 * len(series), "(dashed: before)")
    svg.save("bench_scaling.svg")


def main():
    scaling_chart()
    kernel_chart()
    cost_model_chart()
    brute_force_chart()
    ompl_chart()
    service_chart()
    shortest_scaling_chart()
    return 0


if __name__ == "__main__":
    sys.exit(main())
