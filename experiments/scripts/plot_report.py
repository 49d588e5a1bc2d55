#!/usr/bin/python3
"""Draws the plots of `mavex report` from the plots.json it writes (all numbers are computed there).

Usage: plot_report.py PLOTS_JSON OUT_DIR
Writes explored_volume, coverage, planning_time and topdown, each as .png (300 dpi) and .svg,
sized for a two-column paper (7 in wide, 8 pt text). Needs Debian's matplotlib: run it with
/usr/bin/python3 (a pyenv python3 cannot see python3-matplotlib).
"""
import json
import math
import os
import sys
import textwrap

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.colors import ListedColormap
except ImportError as error:
    sys.stderr.write("plot_report.py: matplotlib is missing for %s (%s): apt-get install python3-matplotlib\n"
                     % (sys.executable, error))
    sys.exit(4)

WIDTH_IN = 7.0
plt.rcParams.update({
    "font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8, "legend.fontsize": 7,
    "xtick.labelsize": 7, "ytick.labelsize": 7, "lines.linewidth": 1.2, "svg.fonttype": "none",
    "axes.grid": True, "grid.alpha": 0.3, "savefig.bbox": "tight", "savefig.pad_inches": 0.02,
})


def grid_of(count, max_columns=3, panel_height_in=2.4):
    columns = max(1, min(max_columns, count))
    rows = int(math.ceil(count / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(WIDTH_IN, panel_height_in * rows), squeeze=False)
    flat = [a for row in axes for a in row]
    for extra in flat[count:]:
        extra.set_visible(False)
    return fig, flat[:count]


def save(fig, out_dir, name):
    for ext, kwargs in ((".png", {"dpi": 300}), (".svg", {})):
        fig.savefig(os.path.join(out_dir, name + ext), **kwargs)
    plt.close(fig)


def legend_text(group):
    return "%s (n=%d)" % (group["legend"], group["runs"])


def band_plot(data, out_dir, name, key, ylabel, scale, reference=None):
    panels = data["panels"]
    fig, axes = grid_of(len(panels))
    for ax, panel in zip(axes, panels):
        t = panel["t_s"]
        for group in panel["groups"]:
            mean = [m * scale if m is not None else float("nan") for m in group[key + "_mean"]]
            std = [s * scale if s is not None else float("nan") for s in group[key + "_std"]]
            # Colours by planner and line styles by legend, from plots.json: the same in every report;
            # groups that coincide stay visible, and print in grey.
            line, = ax.plot(t, mean, label=legend_text(group), color=group["colour"], linestyle=group["line_style"])
            ax.fill_between(t, [m - s for m, s in zip(mean, std)], [m + s for m, s in zip(mean, std)],
                            color=line.get_color(), alpha=0.2, linewidth=0)
        if reference:
            value = reference(panel)
            ax.axhline(value, color="0.3", linestyle="--", linewidth=0.8, label="explorable (ground truth)")
        ax.set_title(panel["world"])
        ax.set_xlabel("simulated time (s)")
        ax.set_ylabel(ylabel)
        ax.set_xlim(0, t[-1] if t and t[-1] > 0 else 1)
        ax.set_ylim(bottom=0)
    shared_legend(fig, axes)
    save(fig, out_dir, name)


def shared_legend(fig, axes):
    """One legend under the panels (a legend inside each small panel hides its curves)."""
    handles, labels = [], []
    for ax in axes:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.tight_layout()
    if handles:
        fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=min(4, len(labels)), frameon=False)


def planning_plot(data, out_dir):
    panels = data["panels"]
    fig, axes = grid_of(len(panels))
    for ax, panel in zip(axes, panels):
        groups = [g for g in panel["groups"] if g["planning_ms"]]
        if not groups:
            ax.text(0.5, 0.5, "no planning iterations", ha="center", va="center", transform=ax.transAxes)
            continue
        boxes = ax.boxplot([g["planning_ms"] for g in groups], labels=[legend_text(g) for g in groups], showmeans=True,
                           patch_artist=True, meanprops={"marker": "^", "markersize": 4},
                           flierprops={"marker": ".", "markersize": 2, "alpha": 0.4})
        for box, g in zip(boxes["boxes"], groups):
            box.set_facecolor(g["colour"])
            box.set_alpha(0.5)
        values = [v for g in groups for v in g["planning_ms"] if v > 0]
        if values and max(values) / max(min(values), 1e-3) > 100:
            ax.set_yscale("log")
        ax.set_title(panel["world"])
        ax.set_ylabel("planning time per iteration (ms)")
        for label in ax.get_xticklabels():
            label.set_rotation(20)
            label.set_horizontalalignment("right")
    fig.tight_layout()
    save(fig, out_dir, "planning_time")


def title_of(label, columns):
    """A label wrapped to its panel's width, so that neighbouring titles do not overlap."""
    return "\n".join(textwrap.wrap(label, width=max(20, 120 // columns)))


def topdown_plot(data, out_dir):
    entries = data["topdown"]
    columns = max(1, min(3, len(entries)))
    rows = int(math.ceil(len(entries) / columns))
    # Row heights from the maps' aspects, so that equal-aspect maps do not leave gaps.
    panel_width = WIDTH_IN / columns
    heights = []
    for r in range(rows):
        row = [e for e in entries[r * columns:(r + 1) * columns] if "width" in e]
        aspect = max([(e["world_extent"][3] - e["world_extent"][2]) / (e["world_extent"][1] - e["world_extent"][0])
                      for e in row] or [1.0])
        lines = max([title_of(e["label"], columns).count("\n") for e in entries[r * columns:(r + 1) * columns]] or [0])
        heights.append(0.75 * panel_width * aspect + 0.7 + 0.12 * lines)
    fig, axes = plt.subplots(rows, columns, figsize=(WIDTH_IN, sum(heights)), squeeze=False,
                             gridspec_kw={"height_ratios": heights})
    flat = [a for row in axes for a in row]
    for extra in flat[len(entries):]:
        extra.set_visible(False)
    colours = ListedColormap(["white", "#d0d0d0", "black"])
    for ax, entry in zip(flat, entries):
        ax.grid(False)
        if "error" in entry:
            ax.set_title(title_of(entry["label"], columns), fontsize=7)
            ax.text(0.5, 0.5, entry["error"], ha="center", va="center", wrap=True, fontsize=6, transform=ax.transAxes)
            ax.set_axis_off()
            continue
        z0, z1 = entry["z_band_m"]
        ax.set_title(title_of(entry["label"], columns), fontsize=7)
        w, h, r = entry["width"], entry["height"], entry["resolution_m"]
        cells = entry["cells"]
        image = [[int(cells[j * w + i]) for i in range(w)] for j in range(h)]
        extent = (entry["x0"], entry["x0"] + w * r, entry["y0"], entry["y0"] + h * r)
        ax.imshow(image, cmap=colours, vmin=0, vmax=2, origin="lower", extent=extent, interpolation="nearest")
        track = entry["trajectory"]
        if len(track) > 1:
            points = [(p[1], p[2]) for p in track]
            segments = [[points[k], points[k + 1]] for k in range(len(points) - 1)]
            line = LineCollection(segments, cmap="viridis", linewidth=1.0)
            line.set_array([p[0] for p in track[:-1]])
            line.set_clim(0.0, max(entry["world_t_max_s"], 1e-9))  # one time scale per world
            ax.add_collection(line)
            ax.plot(*points[0], marker="o", color="tab:green", markersize=4, markeredgecolor="white", markeredgewidth=0.5)
            ax.plot(*points[-1], marker="s", color="tab:red", markersize=4, markeredgecolor="white", markeredgewidth=0.5)
            bar = fig.colorbar(line, ax=ax, fraction=0.04, pad=0.02)
            bar.set_label("time (s)", fontsize=6)
            bar.ax.tick_params(labelsize=6)
        ax.set_xlabel("x (m); map slice z %.1f-%.1f m" % (z0, z1))
        ax.set_ylabel("y (m)")
        ax.set_xlim(entry["world_extent"][0], entry["world_extent"][1])  # one extent per world
        ax.set_ylim(entry["world_extent"][2], entry["world_extent"][3])
        ax.set_aspect("equal")
    fig.tight_layout()
    save(fig, out_dir, "topdown")


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(sys.argv[1]) as f:
        data = json.load(f)
    out_dir = sys.argv[2]
    band_plot(data, out_dir, "explored_volume", "explored", "explored volume (m$^3$)", 1.0,
              reference=lambda panel: panel["explorable_volume_m3"])
    band_plot(data, out_dir, "coverage", "coverage", "surface faces observed (%)", 100.0)
    planning_plot(data, out_dir)
    topdown_plot(data, out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
