#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A study directory's report: DIR/report.md and its figures in DIR/figures/ (docs/studies.md).

    /usr/bin/python3 tools/study-report.py DIR [--cli PATH_TO_recolab-cli]

Reads DIR/study.json and the finished runs' summaries DIR/runs/RUN.json; writes the set-up, a results table
per cell, the published figures beside the measured ones, tests between cells that differ in one factor,
and figures (SVG and PNG). The best robot of each cell is pictured when recolab-cli is available (--cli or
PATH). Re-running on the same summaries writes the same files, byte for byte.

Needs numpy, scipy and matplotlib (Debian: python3-matplotlib python3-scipy); nothing else.
"""

import argparse
import itertools
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

MISSING_PACKAGES = ("study report needs Debian's python3-matplotlib and python3-scipy "
                    "(apt install python3-matplotlib python3-scipy)")
SCRIPT = "tools/study-report.py"
PUBLISHED_METRICS = ("success", "firstGeneration", "lastGeneration", "bestFitness", "worstSd", "finalBestMean")
DASH = "—"


class ReportError(Exception):
    """Bad input: the message names the file (`study-report: FILE: reason`)."""

    def __init__(self, path, reason):
        super().__init__(f"study-report: {path}: {reason}")


# --------------------------------------------------------------------------------------------------------
# Reading the study and its summaries


def load_json(path):
    """The JSON document at `path`, or a ReportError naming it."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise ReportError(path, "no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ReportError(path, str(e)) from None
    except json.JSONDecodeError as e:
        raise ReportError(path, f"not valid JSON: {e}") from None


def pointer_get(document, pointer, default=None):
    """The value at a JSON pointer (RFC 6901) in `document`, or `default` when it is absent."""
    value = document
    for token in pointer.split("/")[1:]:
        token = token.replace("~1", "/").replace("~0", "~")
        if isinstance(value, dict) and token in value:
            value = value[token]
        elif isinstance(value, list) and token.isdigit() and int(token) < len(value):
            value = value[int(token)]
        else:
            return default
    return value


def load_study(directory):
    """DIR/study.json, checked for what the report uses."""
    path = os.path.join(directory, "study.json")
    study = load_json(path)
    if not isinstance(study, dict) or study.get("format") != "recolab-study":
        raise ReportError(path, 'not a study file ("format" is not "recolab-study")')
    seeds = study.get("seeds")
    if not isinstance(seeds, list) or not seeds or not all(isinstance(s, int) for s in seeds):
        raise ReportError(path, '"seeds" must be a non-empty list of integers')
    factors = study.get("factors", [])
    if not isinstance(factors, list):
        raise ReportError(path, '"factors" must be a list')
    for i, factor in enumerate(factors):
        if not isinstance(factor, dict) or not isinstance(factor.get("name"), str) \
                or not isinstance(factor.get("levels"), list) or not factor["levels"] \
                or not all(isinstance(level, dict) and isinstance(level.get("label"), str)
                           for level in factor["levels"]):
            raise ReportError(path, f"factor {i + 1} needs a name and levels with labels")
    return study


def study_cells(study):
    """The cells in order: (name, {factor name: level label}); the Cartesian product of the levels."""
    factors = study.get("factors", [])
    if not factors:
        return [("base", {})]
    cells = []
    for combination in itertools.product(*(f["levels"] for f in factors)):
        labels = [level["label"] for level in combination]
        cells.append(("-".join(labels), {f["name"]: label for f, label in zip(factors, labels)}))
    return cells


def is_number(x):
    """True for an int or float that is not a bool."""
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def check_summary(path, summary, cell, seed):
    """Raises a ReportError naming `path` unless `summary` is a usable summary of run CELL-sSEED."""
    def need(condition, reason):
        if not condition:
            raise ReportError(path, reason)

    need(isinstance(summary, dict) and summary.get("format") == "recolab-study-run",
         'not a run summary ("format" is not "recolab-study-run")')
    need(summary.get("version") == 1, f'unsupported "version" {summary.get("version")!r}')
    need(summary.get("cell") == cell, f'"cell" is {summary.get("cell")!r}, expected {cell!r}')
    need(summary.get("seed") == seed, f'"seed" is {summary.get("seed")!r}, expected {seed}')
    need(isinstance(summary.get("experiment"), dict), 'missing "experiment"')
    generations = summary.get("generations")
    need(isinstance(generations, list) and generations, 'missing "generations" (a non-empty list)')
    for i, g in enumerate(generations):
        need(isinstance(g, dict) and all(is_number(g.get(k)) for k in ("generation", "best", "mean", "sd")),
             f'generations[{i}] needs numbers "generation", "best", "mean" and "sd"')
    need(isinstance(summary.get("success"), bool), 'missing "success" (true or false)')
    first = summary.get("firstGenerationToGoal")
    need(first is None or (isinstance(first, int) and not isinstance(first, bool)),
         '"firstGenerationToGoal" must be an integer or null')
    need(not summary["success"] or first is not None, '"success" is true but "firstGenerationToGoal" is null')
    best = summary.get("best")
    need(isinstance(best, dict) and is_number(best.get("fitness")), 'missing "best" with a number "fitness"')


def load_runs(directory, study, cells):
    """{run name: summary} of the finished runs (those with a summary in DIR/runs/), all checked."""
    runs = {}
    for cell, _ in cells:
        for seed in study["seeds"]:
            name = f"{cell}-s{seed}"
            path = os.path.join(directory, "runs", name + ".json")
            if not os.path.exists(path):
                continue
            summary = load_json(path)
            check_summary(path, summary, cell, seed)
            runs[name] = summary
    return runs


# --------------------------------------------------------------------------------------------------------
# Per-cell results


class Cell:
    """One cell of the study and the finished runs' figures the report needs."""

    def __init__(self, name, levels, seeds, runs):
        self.name = name
        self.levels = levels
        self.expected = len(seeds)
        self.runs = [(f"{name}-s{s}", runs[f"{name}-s{s}"]) for s in seeds if f"{name}-s{s}" in runs]
        self.summaries = [summary for _, summary in self.runs]
        self.final_best = [s["best"]["fitness"] for s in self.summaries]
        self.successes = sum(1 for s in self.summaries if s["success"])
        self.first_goal = [s["firstGenerationToGoal"] for s in self.summaries if s["success"]]
        self.worst_sd = max((g["sd"] for s in self.summaries for g in s["generations"]), default=None)

    @property
    def n(self):
        """The number of finished runs."""
        return len(self.runs)

    @property
    def complete(self):
        return self.n == self.expected

    def best_run(self):
        """(run name, summary) of the run with the highest final best fitness (the first such seed)."""
        return max(self.runs, key=lambda run: run[1]["best"]["fitness"]) if self.runs else None

    def series(self, key):
        """Generations and the mean and sd across runs of one per-generation statistic (`best`, `mean`)."""
        import numpy as np
        by_generation = {}
        for s in self.summaries:
            for g in s["generations"]:
                by_generation.setdefault(g["generation"], []).append(g[key])
        generations = sorted(by_generation)
        values = [np.array(by_generation[g], dtype=float) for g in generations]
        mean = np.array([v.mean() for v in values])
        sd = np.array([v.std(ddof=1) if len(v) > 1 else 0.0 for v in values])
        return np.array(generations), mean, sd


def clopper_pearson(k, n, confidence=0.95):
    """The exact (Clopper–Pearson) confidence interval of a binomial proportion k/n."""
    from scipy.stats import beta
    alpha = 1 - confidence
    lo = 0.0 if k == 0 else float(beta.ppf(alpha / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - alpha / 2, k + 1, n - k))
    return lo, hi


# --------------------------------------------------------------------------------------------------------
# Formatting


def fmt(x, digits=2):
    """A fitness-like number with fixed decimals, or a dash."""
    return DASH if x is None else f"{x:.{digits}f}"


def fmt_percent(fraction):
    """A fraction as a percentage with at most one decimal ("50", "18.7", "100")."""
    text = f"{100 * fraction:.1f}"
    return text[:-2] if text.endswith(".0") else text


def fmt_number(x):
    """An integer or a median such as 7.5, without trailing zeros."""
    return f"{x:g}"


def fmt_p(p):
    """A p-value to 3 significant figures."""
    return DASH if p is None or math.isnan(p) else f"{p:.3g}"


def fmt_value(value):
    """A setting's value as written in the report."""
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, (dict, list)):
        return "`" + json.dumps(value, sort_keys=True) + "`"
    if isinstance(value, str):
        return f"`{value}`" if value else "(none)"
    return str(value)


def table(header, rows):
    """A markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def success_text(cell):
    """`n/N (p %, 95 % CI lo–hi %)`."""
    if not cell.n:
        return DASH
    lo, hi = clopper_pearson(cell.successes, cell.n)
    return (f"{cell.successes}/{cell.n} ({fmt_percent(cell.successes / cell.n)} %, "
            f"95 % CI {fmt_percent(lo)}–{fmt_percent(hi)} %)")


def first_goal_text(cell):
    """`median (min–max)` of the first generation to goal over successful runs, or `never`."""
    import numpy as np
    if not cell.n:
        return DASH
    if not cell.first_goal:
        return "never"
    return (f"{fmt_number(float(np.median(cell.first_goal)))} "
            f"({min(cell.first_goal)}–{max(cell.first_goal)})")


def final_best_text(cell):
    """`mean ± sd` of the runs' final best fitness (sample sd; a dash for one run)."""
    import numpy as np
    if not cell.n:
        return DASH
    values = np.array(cell.final_best, dtype=float)
    sd = fmt(float(values.std(ddof=1))) if cell.n > 1 else DASH
    return f"{fmt(float(values.mean()))} ± {sd}"


def fmt_seconds(seconds):
    """Seconds as `S s (H:MM:SS)`."""
    whole = int(round(seconds))
    return f"{seconds:.0f} s ({whole // 3600}:{whole // 60 % 60:02d}:{whole % 60:02d})"


# --------------------------------------------------------------------------------------------------------
# Report sections


def distinct(cells, value_of):
    """The distinct values of value_of(summary) over the finished runs: [(value, [cell names]), ...]."""
    found = []
    for cell in cells:
        for summary in cell.summaries:
            value = value_of(summary)
            for entry in found:
                if entry[0] == value:
                    if cell.name not in entry[1]:
                        entry[1].append(cell.name)
                    break
            else:
                found.append((value, [cell.name]))
    return found


def setting_text(cells, value_of, fallback=None, render=fmt_value):
    """One setting across the runs: its value, or each value with the cells that have it (a dash: absent)."""
    def shown(value):
        return DASH if value is None else render(value)

    found = distinct(cells, value_of)
    if not found:
        return DASH if fallback is None else render(fallback) + " (from the study file)"
    if len(found) == 1:
        return shown(found[0][0])
    return "; ".join(f"{shown(value)} ({', '.join(names)})" for value, names in found)


def learning_of(summary):
    """A run's learning setting: off, or on with episodes × episodeSeconds."""
    learning = pointer_get(summary["experiment"], "/learning", {}) or {}
    if not learning.get("enabled"):
        return "off"
    return f"on, {learning.get('episodes', '?')} episodes × {learning.get('episodeSeconds', '?')} s"


def machine_of(summary):
    """The machine that finished a run: `host (C cores, T threads)`, or None when the summary does not say."""
    machine = summary.get("machine")
    if not isinstance(machine, dict) or not machine:
        return None
    return f"{machine.get('host', '?')} ({machine.get('cores', '?')} cores, {machine.get('threads', '?')} threads)"


def arena_of(summary):
    """A run's arena name: the remembered file name, or the name of an inline arena."""
    experiment = summary["experiment"]
    arena = experiment.get("arenaFile", experiment.get("arena", "open"))
    return arena.get("name", "inline") if isinstance(arena, dict) else arena


def factor_rows(study):
    """The factor matrix: one row per factor with what each level sets."""
    rows = []
    for factor in study.get("factors", []):
        levels = []
        for level in factor["levels"]:
            if "set" in level and isinstance(level["set"], dict):
                fields = ", ".join(f"`{p}` = {fmt_value(v)}" for p, v in level["set"].items())
            else:
                fields = f"`{factor.get('pointer', '?')}` = {fmt_value(level.get('value'))}"
            levels.append(f"**{level['label']}**: {fields}")
        rows.append([factor["name"], len(factor["levels"]), "; ".join(levels)])
    return rows


def section_header(study, cells):
    """Title, description and the incomplete-study notice."""
    lines = [f"# Study: {study.get('name', 'study')}", ""]
    if study.get("description"):
        lines += [study["description"], ""]
    finished = sum(c.n for c in cells)
    expected = sum(c.expected for c in cells)
    incomplete = [c.name for c in cells if not c.complete]
    if incomplete:
        which = (f"cell {incomplete[0]} is" if len(incomplete) == 1
                 else f"cells {', '.join(incomplete)} are")
        lines += [f"**Incomplete study: {finished} of {expected} runs finished; {which} incomplete.** "
                  "The tables and figures below are of the finished runs only.", ""]
    else:
        lines += [f"All {expected} runs finished ({len(cells)} cells × {len(study['seeds'])} seeds).", ""]
    return lines


def section_setup(study, cells):
    """Budget and set-up: the experiment settings, seeds, factors, versions, machines and times."""
    budget = study.get("budget", {})

    def exp(pointer):
        return lambda summary: pointer_get(summary["experiment"], pointer)

    rows = [
        ["generations", setting_text(cells, exp("/ea/generations"), budget.get("generations"))],
        ["μ (`/ea/mu`)", setting_text(cells, exp("/ea/mu"))],
        ["λ (`/ea/lambda`)", setting_text(cells, exp("/ea/lambda"))],
        ["evaluation (`/sim/seconds`)", setting_text(cells, exp("/sim/seconds"), budget.get("evaluationSeconds"),
                                                     render=lambda v: f"{v} s")],
        ["fitness (`/fitness/name`)", setting_text(cells, exp("/fitness/name"))],
        ["arena", setting_text(cells, arena_of)],
        ["goal (`/goal`)", setting_text(cells, exp("/goal"))],
        ["learning", setting_text(cells, learning_of, render=str)],
        ["seeds", f"{len(study['seeds'])}: " + ", ".join(str(s) for s in study["seeds"])],
        ["base", fmt_value(study["base"]) if "base" in study else DASH],
        ["physics revision", setting_text(cells, lambda s: s.get("physicsRevision"), render=str)],
        ["ReCoLab", setting_text(cells, lambda s: s.get("recolab"), render=str)],
        ["machines", setting_text(cells, machine_of, render=str)],
    ]
    summaries = [s for c in cells for s in c.summaries]
    if summaries:
        rows.append(["total wall time", fmt_seconds(sum(s.get("wallSeconds") or 0 for s in summaries))])
        dates = sorted(s["finished"] for s in summaries if isinstance(s.get("finished"), str))
        if dates:
            rows.append(["finished", dates[0] if dates[0] == dates[-1] else f"{dates[0]} to {dates[-1]}"])
    lines = ["## Budget and set-up", "", table(["setting", "value"], rows), ""]
    factors = factor_rows(study)
    if factors:
        lines += [f"The cells are every combination of one level of each factor ({len(cells)} cells):", "",
                  table(["factor", "levels", "what each level sets"], factors), ""]
    return lines


def section_results(study, cells, goals):
    """One row per cell: levels, runs, success and first generation to goal (with goals), fitness."""
    factors = [f["name"] for f in study.get("factors", [])] or ["cell"]
    header = factors + ["runs"]
    if goals:
        header += ["success", "first generation to goal"]
    header += ["best fitness", "final best (mean ± sd)", "worst population sd"]
    rows = []
    for cell in cells:
        row = [cell.levels[f] for f in factors] if cell.levels else [cell.name]
        row.append(str(cell.n) if cell.complete else f"{cell.n} of {cell.expected}")
        if goals:
            row += [success_text(cell), first_goal_text(cell)]
        row += [fmt(max(cell.final_best, default=None)), final_best_text(cell), fmt(cell.worst_sd)]
        rows.append(row)
    notes = ("Best fitness is the highest final best fitness of the cell's runs; final best is the last "
             "generation's best fitness, mean ± sample sd over the runs; worst population sd is the largest "
             "fitness sd of any generation of any run.")
    if goals:
        notes = ("Success is the number of runs in which a robot reached the goal, with the exact "
                 "(Clopper–Pearson) 95 % confidence interval; the first generation to goal is over the "
                 "successful runs, median (min–max). " + notes)
    return ["## Results", "", table(header, rows), "", notes, ""]


def measured_metric(cell, metric):
    """The measured counterpart of a published metric, as text."""
    import numpy as np
    if not cell.n:
        return DASH
    if metric == "success":
        return f"{fmt_percent(cell.successes / cell.n)} %"
    if metric in ("firstGeneration", "lastGeneration"):
        if not cell.first_goal:
            return "never"
        return str(min(cell.first_goal) if metric == "firstGeneration" else max(cell.first_goal))
    if metric == "bestFitness":
        return fmt(max(cell.final_best))
    if metric == "worstSd":
        return fmt(cell.worst_sd)
    return fmt(float(np.mean(cell.final_best)))  # finalBestMean


def published_metric(value, metric):
    """A published metric's value, as text."""
    if metric == "success" and is_number(value):
        return f"{fmt_percent(value)} %"
    return fmt_value(value) if not is_number(value) else f"{value:g}"


def section_published(study, cells):
    """Measured beside published, per cell and metric; nothing when the study has no `published`."""
    published = study.get("published")
    if not isinstance(published, dict):
        return []
    by_cell = published.get("cells", {}) or {}
    rows = []
    for cell in cells:
        entry = by_cell.get(cell.name) or {}
        for metric in PUBLISHED_METRICS:
            if metric in entry:
                rows.append([cell.name, metric, measured_metric(cell, metric),
                             published_metric(entry[metric], metric)])
    lines = ["## Measured and published", ""]
    if published.get("source"):
        lines += [f"Published: {published['source']}.", ""]
    if published.get("note"):
        lines += [published["note"], ""]
    lines += [table(["cell", "metric", "measured", "published"], rows) if rows
              else "The study's `published` names none of its cells.", ""]
    lines += ["Measured: success in % of finished runs; firstGeneration and lastGeneration are the earliest "
              "and latest first generation to goal over the successful runs; bestFitness the highest final "
              "best; worstSd the largest population sd; finalBestMean the mean final best.", ""]
    return lines


def one_factor_pairs(study, cells):
    """Pairs of cells whose levels differ in exactly one factor: (factor name, cell, cell)."""
    pairs = []
    for i, a in enumerate(cells):
        for b in cells[i + 1:]:
            differing = [f["name"] for f in study.get("factors", []) if a.levels[f["name"]] != b.levels[f["name"]]]
            if len(differing) == 1:
                pairs.append((differing[0], a, b))
    return pairs


def mann_whitney(x, y):
    """Two-sided Mann–Whitney U p-value: exact without ties, the normal approximation with them."""
    from scipy.stats import mannwhitneyu
    ties = len(set(x) | set(y)) < len(x) + len(y)
    return float(mannwhitneyu(x, y, alternative="two-sided", method="asymptotic" if ties else "exact").pvalue)


def section_statistics(study, cells, goals):
    """Fisher's exact test (success) and the Mann–Whitney U test (final best) between one-factor pairs."""
    from scipy.stats import fisher_exact
    lines = ["## Statistics", ""]
    pairs = [(f, a, b) for f, a, b in one_factor_pairs(study, cells) if a.n and b.n]
    if not pairs:
        return lines + ["No two cells with finished runs differ in exactly one factor: nothing to compare.", ""]
    if goals:
        lines += ["Fisher's exact test (two-sided) asks whether the two cells' success counts could come from "
                  "the same success probability.", ""]
    lines += ["The Mann–Whitney U test (two-sided) asks whether the final best fitness of one cell's runs tends "
              "to be higher than the other's, from their ranks (exact p without ties, normal approximation "
              "with them).", ""]
    header = ["factor", "cells"] + (["success", "Fisher p"] if goals else []) + ["final best", "Mann–Whitney p"]
    rows = []
    for factor, a, b in pairs:
        row = [factor, f"{a.name} vs {b.name}"]
        if goals:
            p = fisher_exact([[a.successes, a.n - a.successes], [b.successes, b.n - b.successes]],
                             alternative="two-sided")[1]
            row += [f"{a.successes}/{a.n} vs {b.successes}/{b.n}", fmt_p(float(p))]
        row += [f"{final_best_text(a)} vs {final_best_text(b)}", fmt_p(mann_whitney(a.final_best, b.final_best))]
        rows.append(row)
    return lines + [table(header, rows), ""]


# --------------------------------------------------------------------------------------------------------
# Figures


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


def learning_curves(cell):
    """Episode numbers and the mean and sd across the cell's runs of each run's mean reward per episode
    (the runs' `learning.meanEpisodeReward`), over the episodes every run has."""
    import numpy as np
    curves = [s["learning"]["meanEpisodeReward"] for s in cell.summaries
              if s.get("learning") and s["learning"].get("meanEpisodeReward")]
    if not curves:
        return None
    length = min(len(c) for c in curves)
    values = np.array([c[:length] for c in curves], dtype=float)
    sd = values.std(axis=0, ddof=1) if len(curves) > 1 else np.zeros(length)
    return np.arange(1, length + 1), values.mean(axis=0), sd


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


def section_learning(cells):
    """A table of what lifetime learning did, for studies whose runs learned."""
    rows = []
    for cell in cells:
        learned = [s["learning"] for s in cell.summaries if s.get("learning")]
        if not learned:
            continue
        gains = [l["meanGain"] for l in learned if l.get("meanGain") is not None]
        curve = learning_curves(cell)
        first_last = "—" if curve is None else f"{fmt(curve[1][0])} → {fmt(curve[1][-1])}"
        gain = "—" if not gains else (f"{fmt(statistics.mean(gains), 4)}" + (
            f" ± {fmt(statistics.stdev(gains), 4)}" if len(gains) > 1 else ""))
        rows.append([cell.name, str(sum(l["robots"] for l in learned)), gain, first_last])
    if not rows:
        return []
    return ["## Lifetime learning", "",
            "Every robot that learned, over the cell's runs: the mean fitness gain of a run's robots (fitness "
            "after learning minus before), mean ± sd over the runs, and the robots' mean reward in the first "
            "and the last episode (mean over the runs).", "",
            table(["cell", "robots that learned", "fitness gain", "reward, first → last episode"], rows), ""]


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
    for name in ("fitness", "success", "first-goal"):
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


# --------------------------------------------------------------------------------------------------------


def write_report(directory, cli_option):
    """Reads the study directory and writes report.md and figures/."""
    study = load_study(directory)
    cell_list = study_cells(study)
    runs = load_runs(directory, study, cell_list)
    cells = [Cell(name, levels, study["seeds"], runs) for name, levels in cell_list]
    goals = any(pointer_get(s["experiment"], "/goal") for s in runs.values())
    cli, cli_missing = find_cli(cli_option)
    lines = section_header(study, cells)
    lines += section_setup(study, cells)
    lines += section_results(study, cells, goals)
    lines += section_published(study, cells)
    lines += section_statistics(study, cells, goals)
    lines += section_learning(cells)
    lines += section_figures(directory, study, cells, goals, cli, cli_missing)
    lines += ["---", "", f"Report made by `{SCRIPT}` from `study.json` and the run summaries in `runs/`.", ""]
    with open(os.path.join(directory, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


def main(argv):
    parser = argparse.ArgumentParser(prog="study-report", description=__doc__.split("\n")[0])
    parser.add_argument("directory", metavar="DIR", help="the study directory (recolab-cli study -o DIR)")
    parser.add_argument("--cli", metavar="PATH", help="recolab-cli, to picture the best robots")
    args = parser.parse_args(argv)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401
        import mpl_toolkits.mplot3d  # noqa: F401
        import numpy  # noqa: F401
        import scipy.stats  # noqa: F401
    except ImportError:
        print(MISSING_PACKAGES, file=sys.stderr)
        return 1
    matplotlib.rcParams["svg.hashsalt"] = "recolab"
    try:
        write_report(args.directory, args.cli)
    except ReportError as e:
        print(e, file=sys.stderr)
        return 1
    print(os.path.join(args.directory, "report.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
