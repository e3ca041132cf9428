"""Run benchmarks of two revisions of the workspace side by side in one run, interleaved.

The machine is shared and its absolute times wander, so a figure of this checkout means little
next to one measured yesterday. This script checks the base revision out into a git worktree
(default: the merge base with main, or --base REF), builds it with this checkout's venv
(scripts/setup.sh with TILTWING_VENV), then runs every given bench command alternately in base and
head, --rounds times each (base, head, base, head, ...), so that both see the same machine.

It prints each bench's output of the last round of both revisions and then a table: for every
output line whose text (numbers removed) appears in both, the median over rounds of the line's
figure (its first number that varies between runs; numbers that never change, such as the 100
of '100Hz', are label) in base and in head, and head / base. Lines of a bench that differ in wording
between revisions (a renamed row) are listed as unmatched rather than guessed at.

    source scripts/env.sh
    python bench/compare_refs.py [--base REF] [--rounds 3] -- bench/bench_fdm.py --steps 2000 \
        -- bench/bench_controller.py

Run by hand, not in a loop and not by a test (a timing threshold in a test would fail on a
loaded machine).
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def _git(*args: str, cwd: Path = ROOT) -> str:
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True, text=True).stdout.strip()


def split_commands(argv: list[str]) -> list[list[str]]:
    """Bench commands separated by '--': ['a.py', '-x', '--', 'b.py'] -> [['a.py', '-x'], ['b.py']]."""
    cmds, cur = [], []
    for a in argv:
        if a == "--":
            if cur:
                cmds.append(cur)
            cur = []
        else:
            cur.append(a)
    if cur:
        cmds.append(cur)
    return cmds


def line_key(line: str) -> str | None:
    """The wording of a bench output line with its numbers removed, or None if it has no number."""
    if not _NUMBER.search(line):
        return None
    return re.sub(r"\s+", " ", _NUMBER.sub("#", line)).strip()


def numbers_by_line(output: str) -> dict[str, list[float]]:
    """{line key: the numbers of the line, in order} for one bench output (first line of a key wins)."""
    rows: dict[str, list[float]] = {}
    for line in output.splitlines():
        key = line_key(line)
        if key is not None and key not in rows:
            rows[key] = [float(x) for x in _NUMBER.findall(line)]
    return rows


def figure_index(samples: list[list[float]]) -> int:
    """Index of a line's figure: the first number that is not the same in every sample (numbers that
    never change, such as the 100 of '100Hz' or a step count, are part of the label); 0 if all are."""
    n = min(len(s) for s in samples)
    for i in range(n):
        if len({s[i] for s in samples}) > 1:
            return i
    return 0


def prepare_base(ref: str, where: Path) -> Path:
    """A built worktree of revision ref at where (reused when it already holds ref)."""
    sha = _git("rev-parse", ref)
    if (where / ".git").exists() and _git("rev-parse", "HEAD", cwd=where) == sha:
        print(f"[compare] base worktree {where} already at {sha[:10]}")
    else:
        if where.exists():
            subprocess.run(["git", "worktree", "remove", "--force", str(where)], cwd=ROOT, check=False)
        print(f"[compare] checking out base {ref} ({sha[:10]}) into {where}")
        _git("worktree", "add", "--detach", str(where), sha)
    env = dict(os.environ, TILTWING_VENV=str(ROOT / ".venv"))
    print("[compare] building the base (scripts/setup.sh with this checkout's venv)")
    subprocess.run(["bash", "scripts/setup.sh"], cwd=where, env=env, check=True)
    return where


def run_bench(tree: Path, cmd: list[str]) -> str:
    """Output of one bench command run in tree's environment (its env.sh), from tree's folder."""
    script = f"source scripts/env.sh && exec python {' '.join(map(_quote, cmd))}"
    env = dict(os.environ, TILTWING_VENV=str(ROOT / ".venv"))
    for var in ("PYTHONPATH", "AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH", "TILTWING_ROOT", "TILTWING_PARAMS_DIR"):
        env.pop(var, None)
    r = subprocess.run(["bash", "-c", script], cwd=tree, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"[compare] {' '.join(cmd)} failed in {tree} (exit {r.returncode}):\n{r.stderr[-2000:]}")
    return r.stdout


def _quote(s: str) -> str:
    return "'" + s.replace("'", "'\\''") + "'"


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    own, rest = (argv[: argv.index("--")], argv[argv.index("--") :]) if "--" in argv else (argv, [])
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog="example: python bench/compare_refs.py --rounds 3 -- bench/bench_fdm.py -- bench/bench_controller.py",
    )
    ap.add_argument("--base", default=None, help="base revision (default: merge base of HEAD with main)")
    ap.add_argument("--rounds", type=int, default=3, help="runs of each bench per revision, interleaved (default 3)")
    ap.add_argument("--worktree", type=Path, default=ROOT / ".bench-base", help="where the base is checked out")
    a = ap.parse_args(own)
    cmds = split_commands(rest)
    if not cmds:
        ap.error("give at least one bench command after '--'")
    if a.rounds < 1:
        ap.error("--rounds must be >= 1")
    base_ref = a.base or _git("merge-base", "HEAD", "main")
    base = prepare_base(base_ref, a.worktree.resolve())
    head = ROOT
    print(
        f"[compare] base {_git('rev-parse', '--short', base_ref)}, head {_git('rev-parse', '--short', 'HEAD')}"
        f"{' (+ uncommitted changes)' if _git('status', '--porcelain', '--untracked-files=no') else ''}; "
        f"{a.rounds} interleaved rounds; load {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores"
    )
    for cmd in cmds:
        outs: dict[str, list[str]] = {"base": [], "head": []}
        for k in range(a.rounds):
            for name, tree in (("base", base), ("head", head)):
                print(f"[compare] {' '.join(cmd)}: {name}, round {k + 1}/{a.rounds}", flush=True)
                outs[name].append(run_bench(tree, cmd))
        print(f"\n==== {' '.join(cmd)}: base, last round\n{outs['base'][-1]}")
        print(f"==== {' '.join(cmd)}: head, last round\n{outs['head'][-1]}")
        table(outs)
    return 0


def table(outs: dict[str, list[str]]) -> None:
    """Median over rounds of each matched line's figure (figure_index) in base and head, and the ratio."""
    per = {name: [numbers_by_line(o) for o in runs] for name, runs in outs.items()}
    keys_b, keys_h = list(per["base"][0]), list(per["head"][0])
    print("| line (numbers as #) | base median | head median | head/base |\n|---|---|---|---|")
    for key in keys_b:
        samples_b = [r[key] for r in per["base"] if key in r]
        samples_h = [r[key] for r in per["head"] if key in r]
        if not samples_h:
            continue
        i = figure_index(samples_b + samples_h)
        b = statistics.median(s[i] for s in samples_b)
        h = statistics.median(s[i] for s in samples_h)
        ratio = f"{h / b:.2f}" if b else "-"
        print(f"| {key[:70]} | {b:g} | {h:g} | {ratio} |")
    unmatched = [k for k in keys_b if k not in set(keys_h)] + [k for k in keys_h if k not in set(keys_b)]
    if unmatched:
        print(f"\nunmatched lines (worded differently in base and head): {len(unmatched)}")
        for k in unmatched[:20]:
            print(f"  {k[:100]}")
    print()


if __name__ == "__main__":
    sys.exit(main())
