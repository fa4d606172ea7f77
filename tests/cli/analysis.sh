#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# docs/analysis.md's Python examples, run as written on fresh runs: a tiny evolution with lifetime learning
# and two seeds of a tiny evolution without. Each example must run without error, and its output must agree
# with recolab-cli's own view of the same database (stats, best, lineage) or SQLite's.
set -euo pipefail

. "$(dirname "$0")/../support/cli.sh" analysis  # CLI, SRC, WORK (the working directory), fail

# The examples: every ```python block of the page, named by its first comment line ("# NAME.py ...").
python3 - "$SRC/docs/analysis.md" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
blocks = re.findall(r"```python\n(.*?)```", text, re.S)
assert len(blocks) >= 5, f"expected the page's examples, found {len(blocks)}"
for b in blocks:
    name = re.match(r"# (\w+\.py) ", b).group(1)
    open(name, "w").write(b)
    print("example", name)
PY

"$CLI" evolve "$SRC/tools/revision5/rev5-learning.json" -o learn.db --threads 2 > /dev/null
"$CLI" evolve "$SRC/tools/revision5/rev5-robot.json" -o s1.db --seed 1 --threads 2 > /dev/null
"$CLI" evolve "$SRC/tools/revision5/rev5-robot.json" -o s2.db --seed 2 --threads 2 > /dev/null

# fitness.py: the same numbers as stats --csv.
python3 fitness.py s1.db > fitness.csv
"$CLI" stats s1.db --csv > stats.csv
python3 - fitness.csv stats.csv <<'PY' || fail "fitness.py disagrees with stats --csv"
import csv, sys
mine, theirs = (list(csv.DictReader(open(f))) for f in sys.argv[1:3])
assert len(mine) == len(theirs) > 1, (mine, theirs)
for a, b in zip(mine, theirs):
    assert int(a["generation"]) == int(b["generation"]), (a, b)
    for k in ("best", "mean", "worst"):
        assert float(a[k]) == float(b[k]), (k, a, b)
PY

# best.py: the robot best names, written as a robot file that validates.
out=$(python3 best.py s1.db)
best_id=$("$CLI" best s1.db --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
grep -q "robot $best_id, fitness" <<<"$out" || fail "best.py: '$out' does not name robot $best_id"
"$CLI" validate -q best.json || fail "best.py wrote a robot that does not validate"
# Its genome_text decodes what recolab-cli reads, from this build's compressed genomes and from the text
# genomes of a run written before them.
for db in s1.db "$SRC/tests/data/runs/revision5-robot-full.db"; do
  python3 best.py "$db" > /dev/null
  "$CLI" best "$db" -o cli-best.json > /dev/null
  python3 -c 'import json,sys; assert json.load(open("best.json")) == json.load(open("cli-best.json"))' ||
    fail "best.py's genome of $db differs from recolab-cli best's"
done

# lineage.py: the same robots as lineage --json.
python3 lineage.py s1.db "$best_id" > lineage.txt
python3 - lineage.txt <("$CLI" lineage s1.db "$best_id" --json) <<'PY' || fail "lineage.py disagrees with lineage --json"
import json, sys
mine = sorted(int(l.split()[0]) for l in open(sys.argv[1]) if l.strip())
theirs = sorted(r["id"] for r in json.load(open(sys.argv[2])))
assert mine == theirs, (mine, theirs)
PY

# rewards.py: one mean reward per learning episode of the run.
python3 rewards.py learn.db > rewards.txt
episodes=$(sqlite3 learn.db "SELECT json_extract(value, '\$.learning.episodes') FROM meta WHERE key = 'experiment'")
[[ $(wc -l < rewards.txt) -eq $episodes ]] || fail "rewards.py: $(wc -l < rewards.txt) lines for $episodes episodes: $(head -3 rewards.txt)"

# seeds.py: two runs, every generation, and the mean of the two best values.
python3 seeds.py s1.db s2.db > seeds.csv
python3 - seeds.csv s1.db s2.db <<'PY' || fail "seeds.py: $(cat seeds.csv)"
import csv, sqlite3, sys
rows = list(csv.DictReader(open(sys.argv[1])))
best = [[b for (b,) in sqlite3.connect(p).execute("SELECT best FROM generations ORDER BY generation")] for p in sys.argv[2:]]
assert len(rows) == min(len(b) for b in best), (rows, best)
for g, r in enumerate(rows):
    assert int(r["runs"]) == 2
    assert abs(float(r["mean_best"]) - (best[0][g] + best[1][g]) / 2) <= 1e-5 * max(1, abs(float(r["mean_best"]))), (r, best)
PY
# tables.py: from the CSV tables of `recolab-cli tables`, the same means and operator counts as SQLite's.
"$CLI" tables s1.db -o s1-tables > /dev/null
python3 tables.py s1-tables > tables.txt
python3 - tables.txt s1.db <<'PY' || fail "tables.py disagrees with the database: $(cat tables.txt)"
import collections, json, sqlite3, sys
lines = open(sys.argv[1]).read().splitlines()
db = sqlite3.connect(sys.argv[2])
rows = db.execute("SELECT generation, COUNT(*), AVG(fitness) FROM robots GROUP BY generation ORDER BY generation").fetchall()
means = [l.split(",") for l in lines[1:] if not l.startswith("#")]
assert lines[0] == "born,robots,mean_fitness" and len(means) == len(rows) > 1, (lines, rows)
for (g, n, m), (g2, n2, avg) in zip(means, rows):
    assert int(g) == g2 and int(n) == n2 and abs(float(m) - avg) <= 1e-12 * max(1, abs(avg)), (g, n, m, g2, n2, avg)
fit = dict(db.execute("SELECT id, fitness FROM robots"))
tried, better = collections.Counter(), collections.Counter()
for child, parent in db.execute("SELECT child, parent FROM robot_parents WHERE position = 0"):
    (ops,) = db.execute("SELECT operators FROM robots WHERE id = ?", (child,)).fetchone()
    for op in json.loads(ops):
        tried[op] += 1
        better[op] += fit[child] > fit[parent]
want = [f"# {op}: {better[op]} of {tried[op]} children fitter than their parent" for op in sorted(tried)]
assert [l for l in lines if l.startswith("#")] == want and want, (lines, want)
PY
echo "analysis.sh: every example of docs/analysis.md ran and agreed with recolab-cli"
