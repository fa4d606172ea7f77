# SPDX-License-Identifier: GPL-3.0-or-later
"""Reading a study directory: the study file, the finished runs' summaries, and each cell's figures."""

import itertools
import json
import os


class ReportError(Exception):
    """Bad input: the message names the file (`study-report: FILE: reason`)."""

    def __init__(self, path, reason):
        super().__init__(f"study-report: {path}: {reason}")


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
