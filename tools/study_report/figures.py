# SPDX-License-Identifier: GPL-3.0-or-later
"""The report's figures (SVG and PNG, byte-identical when re-run) and the pictures of the best robots."""

import os
import shutil
import subprocess
import tempfile

from .stats import clopper_pearson
from .summaries import ReportError, is_number, learning_curves
from .text import fmt


def cell_colours(cells):
    """One colour per cell, in cell order."""
    import matplotlib
    cmap = matplotlib.colormaps["tab10" if len(cells) <= 10 else "tab20"]
    return {cell.name: cmap(i % cmap.N) for i, cell in enumerate(cells)}


def save_figure(fig, base):
    """`base`.svg and `base`.png, without dates or software versions so that re-running is byte-identical."""
    import matplotlib.pyplot as plt
    fig.savefig(base + ".svg", metadata={"Date": None, "Creator": None})
    fig.savefig(base + ".png", dpi=120, metadata={"Software": None})
    plt.close(fig)


def figure_fitness(cells, colours, base):
    """Best and population mean fitness over generations, mean ± sd across seeds, per cell."""
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharex=True)
    for ax, key, title in ((axes[0], "best", "Best fitness"), (axes[1], "mean", "Population mean fitness")):
        for cell in cells:
            if not cell.n:
                continue
            generations, mean, sd = cell.series(key)
            colour = colours[cell.name]
            ax.plot(generations, mean, color=colour, lw=1.5,
                    label=f"{cell.name} ({cell.n} run{'s' if cell.n != 1 else ''})")
            ax.fill_between(generations, mean - sd, mean + sd, color=colour, alpha=0.2, lw=0)
        ax.set_title(title + " (mean ± sd across seeds)")
        ax.set_xlabel("generation")
        ax.set_ylabel("fitness")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize="small")
    fig.tight_layout()
    save_figure(fig, base)


def figure_learning(cells, colours, base):
    """Lifetime learning: reward per episode, mean ± sd across seeds, per cell that learned."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for cell in cells:
        curve = learning_curves(cell)
        if curve is None:
            continue
        episodes, mean, sd = curve
        colour = colours[cell.name]
        ax.plot(episodes, mean, color=colour, lw=1.2, label=f"{cell.name} ({cell.n} run{'s' if cell.n != 1 else ''})")
        ax.fill_between(episodes, mean - sd, mean + sd, color=colour, alpha=0.2, lw=0)
    ax.set_title("Reward per episode (robots' mean; mean ± sd across seeds)")
    ax.set_xlabel("episode")
    ax.set_ylabel("reward")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    save_figure(fig, base)


def figure_success(cells, colours, published, base):
    """Success rate per cell with Clopper–Pearson 95 % error bars; published success as a marker."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(max(4, 0.9 * len(cells) + 2), 4))
    shown = False
    for x, cell in enumerate(cells):
        if not cell.n:
            continue
        rate = cell.successes / cell.n
        lo, hi = clopper_pearson(cell.successes, cell.n)
        ax.bar(x, 100 * rate, color=colours[cell.name], alpha=0.8)
        ax.errorbar(x, 100 * rate, yerr=[[100 * (rate - lo)], [100 * (hi - rate)]], color="black", capsize=4)
        value = (published.get(cell.name) or {}).get("success")
        if is_number(value):
            ax.plot(x, 100 * value, marker="D", color="black", ls="none",
                    label=None if shown else "published")
            shown = True
    ax.set_xticks(range(len(cells)), [c.name for c in cells], rotation=45 if len(cells) > 6 else 0)
    ax.set_ylim(0, 105)
    ax.set_ylabel("runs reaching the goal (%)")
    ax.set_title("Success rate (95 % Clopper–Pearson CI)")
    if shown:
        ax.legend(fontsize="small")
    fig.tight_layout()
    save_figure(fig, base)


def figure_first_goal(cells, colours, base):
    """First generation to goal per cell: every successful run as a point, the median as a bar."""
    import matplotlib.pyplot as plt
    import numpy as np
    fig, ax = plt.subplots(figsize=(max(4, 0.9 * len(cells) + 2), 4))
    for x, cell in enumerate(cells):
        values = cell.first_goal
        if not values:
            continue
        offsets = np.linspace(-0.2, 0.2, len(values)) if len(values) > 1 else np.zeros(1)
        ax.plot(x + offsets, values, "o", color=colours[cell.name], alpha=0.8, ls="none")
        median = float(np.median(values))
        ax.plot([x - 0.3, x + 0.3], [median, median], color="black", lw=2)
    ax.plot([], [], color="black", lw=2, label="median")
    ax.set_xticks(range(len(cells)), [c.name for c in cells], rotation=45 if len(cells) > 6 else 0)
    ax.set_xlim(-0.6, len(cells) - 0.4)
    ax.set_ylabel("first generation to goal")
    ax.set_title("First generation to goal (successful runs)")
    ax.legend(fontsize="small")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save_figure(fig, base)


def read_obj(path):
    """A Wavefront OBJ's triangles: a list of (part name, [triangle as 3×3 vertex array]) in file order."""
    import numpy as np
    vertices, parts = [], []
    current = None
    with open(path, encoding="utf-8") as f:
        for line in f:
            fields = line.split()
            if not fields:
                continue
            if fields[0] == "v":
                vertices.append([float(c) for c in fields[1:4]])
            elif fields[0] in ("g", "o"):
                current = (" ".join(fields[1:]) or "part", [])
                parts.append(current)
            elif fields[0] == "f":
                if current is None:
                    current = ("part", [])
                    parts.append(current)
                index = [int(v.split("/")[0]) for v in fields[1:]]
                index = [i - 1 if i > 0 else len(vertices) + i for i in index]
                for k in range(1, len(index) - 1):  # fan-triangulate polygons
                    current[1].append(np.array([vertices[index[0]], vertices[index[k]], vertices[index[k + 1]]]))
    return [(name, tris) for name, tris in parts if tris]


def render_robot(obj_path, title, png_path):
    """A picture of an OBJ assembly: shaded faces, one colour per part, equal aspect, oblique view."""
    import matplotlib.pyplot as plt
    import numpy as np
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    parts = read_obj(obj_path)
    if not parts:
        raise ReportError(obj_path, "no faces")
    light = np.array([0.4, -0.5, 0.8])
    light /= np.linalg.norm(light)
    palette = plt.get_cmap("Set2")
    fig = plt.figure(figsize=(5, 5))
    ax = fig.add_subplot(projection="3d")
    everything = []
    for i, (_, triangles) in enumerate(parts):
        tris = np.array(triangles)
        normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        lengths = np.linalg.norm(normals, axis=1, keepdims=True)
        normals = normals / np.where(lengths > 0, lengths, 1)
        shade = 0.45 + 0.55 * np.abs(normals @ light)
        base = np.array(palette(i % palette.N)[:3])
        colours = np.clip(shade[:, None] * base[None, :], 0, 1)
        ax.add_collection3d(Poly3DCollection(tris, facecolors=colours, edgecolors=colours, linewidths=0.3))
        everything.append(tris.reshape(-1, 3))
    points = np.concatenate(everything)
    lo, hi = points.min(axis=0), points.max(axis=0)
    extent = np.maximum(hi - lo, 1e-3 * max(float((hi - lo).max()), 1e-6))
    ax.set_xlim(lo[0], lo[0] + extent[0])
    ax.set_ylim(lo[1], lo[1] + extent[1])
    ax.set_zlim(lo[2], lo[2] + extent[2])
    ax.set_box_aspect(tuple(extent), zoom=1.25)  # equal scale on every axis
    ax.view_init(elev=28, azim=-55)
    ax.set_axis_off()
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(png_path, dpi=100, metadata={"Software": None})
    plt.close(fig)


def figure_robots(directory, cells, cli, robots_dir):
    """robots/CELL.png for each cell with finished runs: its best run's best robot, via `recolab-cli export`."""
    pictures = []
    for cell in cells:
        best = cell.best_run()
        if best is None:
            continue
        run, summary = best
        robot_file = os.path.join(directory, "runs", summary["best"].get("robotFile") or run + ".robot.json")
        if not os.path.exists(robot_file):
            raise ReportError(robot_file, f"no such file (the best robot of {run})")
        with tempfile.TemporaryDirectory(prefix="study-report-") as tmp:
            done = subprocess.run([cli, "export", robot_file, "--stl", tmp, "--name", "robot"],
                                  capture_output=True, text=True)
            obj = os.path.join(tmp, "robot-assembly.obj")
            if done.returncode != 0 or not os.path.exists(obj):
                reason = (done.stderr.strip().splitlines() or [f"exit status {done.returncode}"])[-1]
                raise ReportError(robot_file, f"recolab-cli export failed: {reason}")
            png = os.path.join(robots_dir, cell.name + ".png")
            render_robot(obj, f"{cell.name}: best of {run}, fitness {fmt(summary['best']['fitness'])}", png)
        pictures.append((cell.name, run))
    return pictures


def find_cli(option):
    """The recolab-cli to picture robots with, and why there is none: (path or None, reason)."""
    if option:
        if shutil.which(option) is None:
            raise ReportError(option, "not an executable (--cli)")
        return shutil.which(option), None
    found = shutil.which("recolab-cli")
    return (found, None) if found else (None, "recolab-cli was not given (--cli) and is not on PATH")


def clear_figures(figures):
    """Removes figures this script writes, so that none is left from an earlier report."""
    for name in ("fitness", "learning", "success", "first-goal"):
        for ext in (".svg", ".png"):
            path = os.path.join(figures, name + ext)
            if os.path.exists(path):
                os.remove(path)
    robots = os.path.join(figures, "robots")
    if os.path.isdir(robots):
        for name in os.listdir(robots):
            if name.endswith(".png"):
                os.remove(os.path.join(robots, name))


def section_figures(directory, study, cells, goals, cli, cli_missing):
    """Writes the figures and returns the markdown that embeds them."""
    figures = os.path.join(directory, "figures")
    os.makedirs(figures, exist_ok=True)
    clear_figures(figures)
    lines = ["## Figures", ""]
    if not any(c.n for c in cells):
        return lines + ["No run has finished: no figures.", ""]
    colours = cell_colours(cells)
    figure_fitness(cells, colours, os.path.join(figures, "fitness"))
    lines += ["Best and population mean fitness per generation, mean ± sd across the seeds of each cell:", "",
              "![fitness](figures/fitness.svg)", ""]
    if any(learning_curves(c) is not None for c in cells):
        figure_learning(cells, colours, os.path.join(figures, "learning"))
        lines += ["Lifetime learning: reward per episode, the mean over each run's robots, then mean ± sd across "
                  "the seeds:", "", "![learning](figures/learning.svg)", ""]
    if goals:
        published = (study.get("published") or {}).get("cells", {}) or {}
        figure_success(cells, colours, published, os.path.join(figures, "success"))
        lines += ["Success rate per cell with its 95 % Clopper–Pearson interval"
                  + (" (diamonds: published):" if published else ":"), "", "![success](figures/success.svg)", ""]
        if any(c.first_goal for c in cells):
            figure_first_goal(cells, colours, os.path.join(figures, "first-goal"))
            lines += ["First generation to goal of each successful run, with the median per cell:", "",
                      "![first generation to goal](figures/first-goal.svg)", ""]
    if cli is None:
        lines += [f"Robot pictures skipped: {cli_missing}.", ""]
        return lines
    robots_dir = os.path.join(figures, "robots")
    os.makedirs(robots_dir, exist_ok=True)
    pictures = figure_robots(directory, cells, cli, robots_dir)
    lines += ["The best robot of each cell's best run (the run with the highest final best fitness):", ""]
    lines += [f"![{cell}: {run}](figures/robots/{cell}.png)" for cell, run in pictures]
    return lines + [""]
