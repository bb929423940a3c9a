"""``passo sweep``: robots × scenes × parameter variants × seeds, each the whole pipeline, scored.

``passo sweep SPEC.toml -o DIR [--workers N] [--ray ADDRESS|local]`` runs every job of the spec
not yet in ``DIR`` (a killed sweep resumes where it stopped) and writes ``DIR/results.csv``
and ``DIR/report.html``; ``passo sweep --example`` prints a small runnable spec. Exit 0 when
every job walked to its goal, 1 when some failed (the table says why), 2 on bad input.
"""

from __future__ import annotations

import argparse
import sys


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = subparsers.add_parser(
        "sweep", help="robots × scenes × variants × seeds, each the whole pipeline; success rates",
        description="Expand a sweep spec (TOML) into jobs — every robot on every generated scene "
        "(box clutter, corridors, rooms, or random routes in a given world) with every parameter "
        "variant and seed — run each through the whole pipeline (and the MuJoCo simulation), "
        "and write DIR/results.csv (one row per job, with the cause of each failure) and "
        "DIR/report.html (success rate per configuration with its 95 %% interval). Jobs already "
        "in DIR are kept: a killed sweep resumes. Exit 0 when every job succeeded, 1 when some "
        "failed, 2 on bad input.",
    )
    p.add_argument("spec", nargs="?", metavar="SPEC.toml", help="the sweep spec")
    p.add_argument("-o", "--output", metavar="DIR", help="the results folder (resumed when it exists)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes (default: one per core; 1 runs in this process)")
    p.add_argument("--ray", metavar="ADDRESS|local", default=None,
                   help="run the jobs on a Ray cluster ('local' starts one here; optional extra: "
                   "pip install 'passo[ray]')")
    p.add_argument("--example", action="store_true", help="print a small runnable spec and exit")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo.errors import InvalidArgument
    from passo.sweep import EXAMPLE, load_spec, run_sweep

    if args.example:
        print(EXAMPLE, end="")
        return 0
    if not args.spec or not args.output:
        raise InvalidArgument("passo sweep needs SPEC.toml and -o DIR (passo sweep --example prints a spec)")
    if args.workers is not None and args.workers < 1:
        raise InvalidArgument(f"--workers must be >= 1, got {args.workers}")
    if args.ray is not None:
        try:
            import ray  # noqa: F401
        except ImportError as e:
            raise InvalidArgument("--ray needs the optional Ray extra, which is not installed: "
                                  "pip install 'passo[ray]' (or pip install ray)") from e
    from passo._io import outside_output_set

    spec = load_spec(args.spec)
    with outside_output_set():  # a sweep is resumable: each job's files are kept as it ends
        res = run_sweep(spec, args.output, workers=args.workers, ray_address=args.ray)
    for s in res.scores:
        print(f"{s['config']:48s} {s['ok']:4d}/{s['jobs']:<4d} {100 * s['rate']:5.1f} % "
              f"[{100 * s['lo']:.1f}, {100 * s['hi']:.1f}]  " + ", ".join(f"{c}: {n}" for c, n in s["causes"].items()))
    failed = sum(r["status"] != "ok" for r in res.rows)
    print(f"{len(res.rows)} jobs ({res.ran} run now, {res.skipped} kept) in {res.wall_s:.0f} s; "
          f"{failed} failed; wrote {res.out_dir}/results.csv and report.html")
    if failed:
        print("passo sweep: some jobs failed; see report.html", file=sys.stderr)
    return 1 if failed else 0
