#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A study directory's report: DIR/report.md and its figures in DIR/figures/ (docs/studies.md).

    /usr/bin/python3 tools/study-report.py DIR [--cli PATH_TO_recolab-cli]

Reads DIR/study.json and the finished runs' summaries DIR/runs/RUN.json; writes the set-up, a results table
per cell, the published figures beside the measured ones, tests between cells that differ in one factor,
and figures (SVG and PNG). The best robot of each cell is pictured when recolab-cli is available (--cli or
PATH). Re-running on the same summaries writes the same files, byte for byte.

Needs numpy, scipy and matplotlib (Debian: python3-matplotlib python3-scipy); nothing else. The work is done
by the modules in study_report/ beside this script: summaries (reading), stats, text (report.md) and
figures.
"""

import argparse
import os
import sys

sys.dont_write_bytecode = True  # nothing written beside an installed script

from study_report.figures import find_cli, section_figures  # noqa: E402
from study_report.summaries import Cell, ReportError, load_runs, load_study, pointer_get, study_cells  # noqa: E402
from study_report.text import (section_header, section_learning, section_published, section_results,  # noqa: E402
                               section_setup, section_statistics)

MISSING_PACKAGES = ("study report needs Debian's python3-matplotlib and python3-scipy "
                    "(apt install python3-matplotlib python3-scipy)")
SCRIPT = "tools/study-report.py"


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
