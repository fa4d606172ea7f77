# SPDX-License-Identifier: GPL-3.0-or-later
"""The report's statistics: exact binomial intervals and the tests between cells that differ in one factor."""


def clopper_pearson(k, n, confidence=0.95):
    """The exact (Clopper–Pearson) confidence interval of a binomial proportion k/n."""
    from scipy.stats import beta
    alpha = 1 - confidence
    lo = 0.0 if k == 0 else float(beta.ppf(alpha / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - alpha / 2, k + 1, n - k))
    return lo, hi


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
