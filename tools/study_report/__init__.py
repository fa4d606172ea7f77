# SPDX-License-Identifier: GPL-3.0-or-later
"""The study report's modules; tools/study-report.py runs them (docs/studies.md)."""
