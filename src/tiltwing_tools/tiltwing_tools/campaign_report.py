"""``tiltwing campaign-report DIR``: the Markdown report of a finished clearance campaign.

Reads ``DIR/results.csv`` (one row per run, tiltwing_tools.campaign) and ``DIR/spec.json`` and
writes the body of a report such as docs/robustness.md:

* how many runs were flown, kept the envelope of tab:Vars (no violation of
  tiltwing_eval.envelope, every margin >= 0), reached every segment, and both (status ok);
* the inputs varied (factor ranges as drawn), and whether turbulence was among them;
* per envelope margin (tiltwing_eval.compare.envelope_margins, deg or m/s, negative: outside):
  the distribution and the run with the worst margin, with its inputs;
* which inputs each margin follows: the rank correlation (Spearman's rho, average ranks for
  ties) of every numeric input with each margin over the flown runs, the three largest |rho| per
  margin, so a sensitivity shows even when no run fails;
* mission time (s) and, where the table has the column ``energy_kwh``, mission energy (kWh) of
  the completed runs;
* the failing runs (status other than ok) and what they have in common: for each numeric input,
  its range among failing and among ok runs, and the separation A = P(x_fail > x_ok) (the
  Mann-Whitney U statistic over n_fail n_ok, ties counted half): 0.5 when the factor tells the two
  apart no better than chance, 1 (0) when every failing run has a larger (smaller) value than
  every ok run. Factors are sorted by |A - 0.5|, the best separators first.

No rclpy, no simulation: the table alone. ``python -m tiltwing_tools.campaign_report DIR``
works the same.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from .campaign import MARGINS, read_rows

MARGIN_LABELS = {
    "margin_phi_deg": ("max abs phi", "deg"),
    "margin_theta_deg": ("max abs theta", "deg"),
    "margin_v_max_mps": ("v^C_x to V_max", "m/s"),
    "margin_v_min_mps": ("v^C_x to V_min", "m/s"),
    "margin_sink_mps": ("sink rate", "m/s"),
}
TURBULENCE_PREFIX = "in.param.environment.turbulence."


def _num(v) -> float | None:
    """The number in a CSV cell, None for an empty or non-numeric one."""
    if v is None or v == "":
        return None
    try:
        x = float(v)
    except (TypeError, ValueError):
        return None
    return x


def _inputs(rows: list[dict]) -> list[str]:
    return sorted({k for r in rows for k in r if k.startswith("in.")})


def _is_numeric(rows: list[dict], col: str) -> bool:
    vals = [r.get(col, "") for r in rows if r.get(col, "") not in ("", None)]
    return bool(vals) and all(_num(v) is not None for v in vals)


def inside_envelope(row: dict) -> bool:
    """Flown, no violation of the envelope and every margin finite and >= 0."""
    if row.get("status") == "error":
        return False
    if (_num(row.get("violations")) or 0) > 0:
        return False
    for m in MARGINS:
        x = _num(row.get(m))
        if x is None or not math.isfinite(x) or x < 0.0:
            return False
    return True


def completed(row: dict) -> bool:
    """Every segment reached: no missing segment and a mission time written."""
    return (
        row.get("status") != "error" and not row.get("segments_missing") and _num(row.get("mission_time_s")) is not None
    )


def separation(fail: list[float], ok: list[float]) -> float:
    """A = P(x_fail > x_ok) + P(x_fail == x_ok) / 2 over all pairs (module docstring); nan when a
    group is empty."""
    if not fail or not ok:
        return math.nan
    f, o = np.asarray(fail, float)[:, None], np.asarray(ok, float)[None, :]
    return float(((f > o).sum() + 0.5 * (f == o).sum()) / (f.size * o.size))


def factor_separation(rows: list[dict]) -> list[dict]:
    """For each numeric input: {'factor', 'fail_min', 'fail_max', 'ok_min', 'ok_max', 'fail_mean',
    'ok_mean', 'A'} from the failing (status not ok, error runs included: their inputs are known)
    and the ok runs; sorted by |A - 0.5|, largest first (ties by name)."""
    out = []
    for col in _inputs(rows):
        if not _is_numeric(rows, col):
            continue
        fail = [_num(r[col]) for r in rows if r.get("status") != "ok" and _num(r.get(col)) is not None]
        ok = [_num(r[col]) for r in rows if r.get("status") == "ok" and _num(r.get(col)) is not None]
        out.append(
            {
                "factor": col[3:],
                "fail_min": min(fail) if fail else math.nan,
                "fail_max": max(fail) if fail else math.nan,
                "fail_mean": float(np.mean(fail)) if fail else math.nan,
                "ok_min": min(ok) if ok else math.nan,
                "ok_max": max(ok) if ok else math.nan,
                "ok_mean": float(np.mean(ok)) if ok else math.nan,
                "A": separation(fail, ok),
            }
        )
    out.sort(key=lambda d: (-(abs(d["A"] - 0.5) if math.isfinite(d["A"]) else -1.0), d["factor"]))
    return out


def _ranks(x: np.ndarray) -> np.ndarray:
    """Ranks 1..n, ties given the mean of their ranks."""
    order = np.argsort(x, kind="mergesort")
    r = np.empty(x.size)
    r[order] = np.arange(1, x.size + 1)
    for v in np.unique(x):
        tie = x == v
        if tie.sum() > 1:
            r[tie] = r[tie].mean()
    return r


def spearman(x, y) -> float:
    """Spearman's rank correlation of x and y (the Pearson correlation of their ranks); nan with
    fewer than 3 pairs or a constant series."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 3:
        return math.nan
    rx, ry = _ranks(x), _ranks(y)
    sx, sy = rx.std(), ry.std()
    if sx == 0.0 or sy == 0.0:
        return math.nan
    return float(((rx - rx.mean()) * (ry - ry.mean())).mean() / (sx * sy))


def sensitivity(rows: list[dict], top: int = 3) -> dict[str, list[tuple[str, float]]]:
    """{margin: [(input, rho), ...]}: the ``top`` numeric inputs with the largest |rho| with that
    margin over the flown runs (module docstring), largest first."""
    flown = [r for r in rows if r.get("status") != "error"]
    cols = [c for c in _inputs(rows) if _is_numeric(rows, c)]
    out = {}
    for m in MARGINS:
        found = []
        for c in cols:
            pairs = [(_num(r.get(c)), _num(r.get(m))) for r in flown]
            pairs = [(a, b) for a, b in pairs if a is not None and b is not None and math.isfinite(b)]
            rho = spearman([a for a, _ in pairs], [b for _, b in pairs]) if pairs else math.nan
            if math.isfinite(rho):
                found.append((c[3:], rho))
        found.sort(key=lambda t: (-abs(t[1]), t[0]))
        out[m] = found[:top]
    return out


def stats(values: list[float]) -> dict:
    """n, mean, sd (n - 1), min, 5th percentile, median, 95th percentile, max."""
    a = np.asarray(values, float)
    if a.size == 0:
        return {"n": 0}
    return {
        "n": int(a.size),
        "mean": float(a.mean()),
        "sd": float(a.std(ddof=1)) if a.size > 1 else 0.0,
        "min": float(a.min()),
        "p5": float(np.percentile(a, 5)),
        "median": float(np.median(a)),
        "p95": float(np.percentile(a, 95)),
        "max": float(a.max()),
    }


def _fmt(x, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}f}"


def _inputs_text(row: dict, cols: list[str]) -> str:
    parts = []
    for c in cols:
        v = row.get(c, "")
        x = _num(v)
        parts.append(f"{c[3:]} {x:.3f}" if x is not None else f"{c[3:]} {v}")
    return ", ".join(parts) or "no varied input"


def report(rows: list[dict], meta: dict | None = None, command: str | None = None) -> str:
    """The Markdown body (module docstring) of a campaign's rows."""
    meta = meta or {}
    cols = _inputs(rows)
    n = len(rows)
    flown = [r for r in rows if r.get("status") != "error"]
    inside = [r for r in rows if inside_envelope(r)]
    done = [r for r in rows if completed(r)]
    ok = [r for r in rows if r.get("status") == "ok"]
    by_status: dict[str, int] = {}
    for r in rows:
        by_status[r.get("status", "")] = by_status.get(r.get("status", ""), 0) + 1
    L: list[str] = []
    name = meta.get("name", "campaign")
    L.append(
        f"Campaign `{name}`" + (f" (spec `{meta['source']}`, digest {meta['digest']})" if meta.get("source") else "")
    )
    if command:
        L += ["", "Flown and reported with:", "", "```", command, "```"]
    turb = [c for c in cols if c.startswith(TURBULENCE_PREFIX)]
    L += [
        "",
        "## Outcome",
        "",
        "| runs | flown | inside the envelope | every segment reached | both (ok) |",
        "|---|---|---|---|---|",
        f"| {n} | {len(flown)} | {len(inside)} ({_pct(len(inside), n)}) | {len(done)} ({_pct(len(done), n)}) "
        f"| {len(ok)} ({_pct(len(ok), n)}) |",
        "",
        "By status: " + ", ".join(f"{k} {v}" for k, v in sorted(by_status.items())) + ".",
        "",
        "## Inputs",
        "",
    ]
    if turb:
        L.append("Turbulence was varied: " + ", ".join(f"`{c[3:]}`" for c in turb) + ".")
    else:
        L.append("No turbulence input (`param.environment.turbulence.*`) in these runs: calm air.")
    L += ["", "| input | min | max |", "|---|---|---|"]
    for c in cols:
        if _is_numeric(rows, c):
            xs = [_num(r[c]) for r in rows if _num(r.get(c)) is not None]
            L.append(f"| `{c[3:]}` | {min(xs):.4g} | {max(xs):.4g} |")
        else:
            vals = sorted({str(r.get(c, "")) for r in rows})
            L.append(f"| `{c[3:]}` | {', '.join(vals)} | |")
    L += [
        "",
        "## Envelope margins",
        "",
        "Bound minus extreme over the run (negative: outside), flown runs.",
        "",
        "| margin | unit | min | 5 % | median | max | worst run |",
        "|---|---|---|---|---|---|---|",
    ]
    worst_rows = []
    for m in MARGINS:
        vals = [(_num(r.get(m)), r) for r in flown if _num(r.get(m)) is not None]
        if not vals:
            continue
        s = stats([v for v, _ in vals])
        v, r = min(vals, key=lambda x: x[0])
        worst_rows.append((m, v, r))
        label, unit = MARGIN_LABELS.get(m, (m, ""))
        L.append(
            f"| {label} | {unit} | {_fmt(s['min'])} | {_fmt(s['p5'])} | {_fmt(s['median'])} | {_fmt(s['max'])} "
            f"| {r['run_id']} |"
        )
    if worst_rows:
        L += ["", "Inputs of the worst runs:", ""]
        for m, v, r in worst_rows:
            label, unit = MARGIN_LABELS.get(m, (m, ""))
            L.append(f"- {label} {v:.3f} {unit}, {r['run_id']} ({r.get('status')}): {_inputs_text(r, cols)}")
    sens = sensitivity(rows)
    if any(sens.values()):
        L += [
            "",
            "Which inputs each margin follows (Spearman's rank correlation over the flown runs; rho > 0:",
            "a larger factor, a larger margin):",
            "",
            "| margin | inputs, largest abs(rho) first |",
            "|---|---|",
        ]
        for m, found in sens.items():
            if found:
                label, _ = MARGIN_LABELS.get(m, (m, ""))
                L.append(f"| {label} | " + ", ".join(f"`{k}` {rho:+.2f}" for k, rho in found) + " |")
    L += ["", "## Mission time and energy", ""]
    times = [_num(r["mission_time_s"]) for r in done]
    rows_e = [_num(r.get("energy_kwh")) for r in done if _num(r.get("energy_kwh")) is not None]
    L += ["| quantity | runs | mean | sd | min | median | max |", "|---|---|---|---|---|---|---|"]
    for label, vals, d in (("mission time (s)", times, 1), ("mission energy (kWh)", rows_e, 3)):
        s = stats(vals)
        if s["n"]:
            L.append(
                f"| {label} | {s['n']} | {_fmt(s['mean'], d)} | {_fmt(s['sd'], d)} | {_fmt(s['min'], d)} "
                f"| {_fmt(s['median'], d)} | {_fmt(s['max'], d)} |"
            )
    if not rows_e:
        L += ["", "No energy in the table (no `energy_kwh` column, or no completed run has one)."]
    L += ["", "## Failing runs", ""]
    failing = [r for r in rows if r.get("status") != "ok"]
    if not failing:
        L.append("None: every run reached every segment inside the envelope.")
    else:
        L += [
            f"{len(failing)} of {n} runs failed.",
            "",
            "| run | status | first violation or error | segments missing |",
            "|---|---|---|---|",
        ]
        for r in failing:
            why = r.get("error") or r.get("first_violation") or ""
            L.append(f"| {r['run_id']} | {r.get('status')} | {_cell(why)} | {_cell(r.get('segments_missing', ''))} |")
        sep = factor_separation(rows)
        if sep and ok:
            L += [
                "",
                "What they have in common: each input's range among the failing and the ok runs, and",
                "A = P(x_fail > x_ok) (0.5: no better than chance; 1 or 0: the factor alone tells them",
                "apart), best separators first.",
                "",
                "| input | failing: min / mean / max | ok: min / mean / max | A |",
                "|---|---|---|---|",
            ]
            for d in sep:
                L.append(
                    f"| `{d['factor']}` | {d['fail_min']:.4g} / {d['fail_mean']:.4g} / {d['fail_max']:.4g} "
                    f"| {d['ok_min']:.4g} / {d['ok_mean']:.4g} / {d['ok_max']:.4g} | {_fmt(d['A'], 2)} |"
                )
        elif not ok:
            L += ["", "No run was ok, so no input separates failing from ok runs."]
    return "\n".join(L) + "\n"


def _pct(k: int, n: int) -> str:
    return f"{100.0 * k / n:.0f} %" if n else "-"


def _cell(text: str) -> str:
    return str(text).replace("|", "/").replace("\n", " ")[:160]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="tiltwing campaign-report", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("dir", type=Path, help="the campaign's output folder (results.csv, spec.json)")
    p.add_argument("-o", "--out", type=Path, default=None, help="write the Markdown here (default: stdout)")
    p.add_argument("--command", default=None, help="the command the campaign was flown with, shown in the report")
    opts = p.parse_args(argv)
    table = opts.dir / "results.csv"
    if not table.is_file():
        print(f"error: {table}: no such file (is {opts.dir} a campaign's output folder?)", file=sys.stderr)
        return 2
    meta_path = opts.dir / "spec.json"
    meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
    text = report(read_rows(table), meta, opts.command)
    if opts.out:
        opts.out.write_text(text)
        print(f"[campaign-report] wrote {opts.out}")
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
