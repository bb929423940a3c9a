"""``DIR/report.html`` of a sweep: scores with their intervals, failures by cause, thumbnails.

Sections: the success rate of every configuration (robot × scene family × variant) with its
Wilson 95 % interval, then per robot; the failures counted by cause; and every failed job,
sorted by cause, with a top-view thumbnail of its scene (obstacles, start, goal and the
planned footsteps when there were any), its detail, a link to its scenario and the one-line
command that re-runs it alone.
"""

from __future__ import annotations

import html
import json
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from passo.sweep.results import scores
from passo.sweep.spec import Job, SweepSpec

MAX_THUMBNAILS = 60
CAUSE_ORDER = ("invalid stance", "footsteps infeasible", "walk infeasible", "walk check", "fell", "goal error",
               "error", "crashed")


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %"


def _score_table(rows: Sequence[dict[str, Any]], key: str) -> str:
    head = f"<tr><th>{key}</th><th>jobs</th><th>ok</th><th>success</th><th>95 % interval (Wilson)</th><th>failures</th></tr>"
    body = "".join(
        f"<tr><td>{html.escape(s[key])}</td><td>{s['jobs']}</td><td>{s['ok']}</td><td>{_pct(s['rate'])}</td>"
        f"<td>{_pct(s['lo'])} – {_pct(s['hi'])}</td>"
        f"<td>{html.escape(', '.join(f'{c}: {n}' for c, n in s['causes'].items()))}</td></tr>"
        for s in scores(rows, key))
    return f"<table>{head}{body}</table>"


def _thumbnail(out: Path, job: Job) -> str | None:
    """A top view of the job's scene into ``jobs/ID/thumb.png``; its path relative to ``out``."""
    import sys

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib
    doc = tomllib.loads(job.scenario_toml)
    d = out / "jobs" / job.job_id
    fig, ax = plt.subplots(figsize=(2.6, 2.6), dpi=70)
    if job.world_obj is not None:
        import numpy as np

        v = np.array([[float(t) for t in line.split()[1:3]] for line in job.world_obj.splitlines()
                      if line.startswith("v ")])
        for k in range(1, len(v) // 8):  # boxes_to_mesh: 8 vertices a box, the floor slab first
            p = v[8 * k:8 * k + 8]
            lo, hi = p.min(axis=0), p.max(axis=0)
            ax.add_patch(Rectangle(lo, *(hi - lo), color="0.35"))
        lo, hi = v[:8].min(axis=0), v[:8].max(axis=0)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
    fp = d / "walk" / "footsteps.json"
    if fp.exists():
        steps = json.loads(fp.read_text()).get("footsteps", [])
        for s in steps:
            ax.plot(s["x"], s["y"], ".", ms=3, color="tab:green" if s["side"] == "left" else "tab:red")
    for pose, c in ((doc["start"], "tab:blue"), (doc["goal"], "tab:orange")):
        ax.plot(pose[0], pose[1], "o", color=c, ms=5)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(job.job_id, fontsize=6)
    fig.tight_layout(pad=0.2)
    fig.savefig(d / "thumb.png")
    plt.close(fig)
    return f"jobs/{job.job_id}/thumb.png"


def write_report(out: Path, spec: SweepSpec, rows: Sequence[dict[str, Any]], jobs: Sequence[Job]) -> Path:
    """Write ``out/report.html``; returns its path."""
    from passo._io import write_text

    by_id = {j.job_id: j for j in jobs}
    failed = [r for r in rows if r["status"] != "ok"]
    rank = {c: k for k, c in enumerate(CAUSE_ORDER)}
    failed.sort(key=lambda r: (rank.get(r["cause"], len(rank)), r["index"]))
    causes = Counter(r["cause"] for r in failed)
    ok = len(rows) - len(failed)
    cards = []
    for n, r in enumerate(failed):
        job = by_id[r["job_id"]]
        thumb = _thumbnail(out, job) if n < MAX_THUMBNAILS else None
        scene = f"jobs/{job.job_id}/scene.toml"
        rerun = f"passo walk {out / scene} -o {out / 'jobs' / job.job_id / 'rerun'}"
        push = " (without its push)" if r.get("push_impulse_ns") else ""
        img = f'<img src="{thumb}" alt="">' if thumb else ""
        cards.append(f'<div class="card">{img}<div><b>{html.escape(r["cause"])}</b> — '
                     f'{html.escape(str(r.get("detail", "")))}<br><a href="{scene}">{html.escape(job.job_id)}</a>'
                     f"<br><code>{html.escape(rerun)}</code>{push}</div></div>")
    cause_rows = "".join(f"<tr><td>{html.escape(c)}</td><td>{n}</td></tr>" for c, n in
                         sorted(causes.items(), key=lambda cn: rank.get(cn[0], len(rank))))
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>passo sweep {html.escape(spec.name)}</title>
<style>body{{font-family:sans-serif;margin:2em}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;
padding:3px 8px;text-align:left}}.grid{{display:flex;flex-wrap:wrap;gap:10px}}.card{{display:flex;gap:6px;
border:1px solid #ddd;padding:4px;width:560px;font-size:12px}}code{{font-size:11px;word-break:break-all}}</style>
</head><body><h1>passo sweep: {html.escape(spec.name)}</h1>
<p>{len(rows)} jobs: {ok} walked to the goal, {len(failed)} failed. Robots × scene families × variants × seeds
= {len(spec.robots)} × {len(spec.scenes)} × {len(spec.variants)} × {len(spec.seeds)};
{'simulated in MuJoCo' if spec.simulate else 'not simulated'}{'' if spec.push is None else
f", pushed ({spec.push['impulse']} N s)"}. Table: <a href="results.csv">results.csv</a>.</p>
<h2>Success per configuration</h2>{_score_table(rows, 'config')}
<h2>Success per robot</h2>{_score_table(rows, 'robot')}
<h2>Failures by cause</h2><table><tr><th>cause</th><th>jobs</th></tr>{cause_rows}</table>
<h2>Failed jobs</h2><div class="grid">{''.join(cards)}</div></body></html>
"""
    write_text(out / "report.html", page)
    return out / "report.html"
