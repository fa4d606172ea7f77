# SPDX-License-Identifier: GPL-3.0-or-later
"""The report's text: number formats, markdown tables and the sections of report.md."""

import json
import math
import statistics

from .stats import clopper_pearson, mann_whitney, one_factor_pairs
from .summaries import is_number, learning_curves, pointer_get

PUBLISHED_METRICS = ("success", "firstGeneration", "lastGeneration", "bestFitness", "worstSd", "finalBestMean")
DASH = "—"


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
