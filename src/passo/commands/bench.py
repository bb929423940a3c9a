"""``passo bench``: planners × problems × runs in OMPL's benchmark log format."""

from __future__ import annotations

import argparse
import sys

from passo.commands._common import NON_NEGATIVE_INT, POSITIVE, POSITIVE_INT, cli_type, output_file


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "bench", help="planner benchmarks (planners × problems × runs) in OMPL's log format",
        description="Run planners on benchmark problems several times each, spread over the cores "
        "(or a Ray cluster), and write OMPL's benchmark log (readable by "
        "ompl_benchmark_statistics.py and Planner Arena). --ompl adds OMPL's own planners on the "
        "same problems with the same validity function.",
    )
    p.add_argument("--list", action="store_true", help="name the built-in problems and exit")
    p.add_argument("--problem", action="append", metavar="NAME|FILE",
                   help="built-in problem or JSON problem file (repeatable; default all built-in)")
    p.add_argument("--planners", default="RRTConnect,RRT,PRM,KPIECE1",
                   help="comma-separated OMPL names (default RRTConnect,RRT,PRM,KPIECE1; 'all')")
    p.add_argument("--runs", type=cli_type(POSITIVE_INT, "--runs"), default=10, metavar="N", help="runs per planner (default 10)")
    p.add_argument("--time-limit", type=cli_type(POSITIVE, "--time-limit"), default=1.0, metavar="S", help="per run [s] (default 1)")
    p.add_argument("--ompl", action="store_true", help="also run OMPL's planners (those it has)")
    p.add_argument("--default", action="store_true",
                   help="also run passo's default limb set-up (sphere checks + exact re-check)")
    p.add_argument("--workers", type=cli_type(POSITIVE_INT, "--workers"), default=None, metavar="N",
                   help="worker processes (default: one per core)")
    p.add_argument("--ray", metavar="ADDRESS|local", default=None,
                   help="run on a Ray cluster: 'local' starts one on this machine, or a cluster's "
                   "address ('auto', 'ray://HOST:10001'); the same runner as passo sweep "
                   "(optional extra: pip install 'passo[ray]')")
    p.add_argument("--seed", type=cli_type(NON_NEGATIVE_INT, "--seed"), default=0, help="random seed (default 0)")
    p.add_argument("-o", "--output", metavar="OUT.log", help="the benchmark log to write")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo.errors import InvalidArgument
    from passo.planning import planner_names
    from passo.planning.benchmark import BUILTIN_PROBLEMS, benchmark, summarize, write_log
    from passo.planning.benchmark.problems import DESCRIPTIONS
    from passo.planning.control.problems import KINODYNAMIC_DESCRIPTIONS, KINODYNAMIC_PROBLEMS

    if args.list:
        for name in BUILTIN_PROBLEMS:
            print(f"{name}: {DESCRIPTIONS.get(name, '')}")
        for name in KINODYNAMIC_PROBLEMS:  # only when named with --problem
            print(f"{name}: {KINODYNAMIC_DESCRIPTIONS[name]}; control planners RRT, KPIECE1, EST, PDST, SST")
        return 0
    if not args.output:
        raise InvalidArgument("passo bench needs -o OUT.log (or --list)")
    output_file(args.output, "-o")
    if args.ray is not None:
        try:
            import ray  # noqa: F401
        except ImportError as e:
            raise InvalidArgument(
                "--ray needs the optional Ray extra, which is not installed: "
                "pip install 'passo[ray]' (or pip install ray)"
            ) from e
    planners = planner_names() if args.planners.strip().lower() == "all" else [
        s.strip() for s in args.planners.split(",") if s.strip()]
    problems = args.problem or list(BUILTIN_PROBLEMS)
    kino = [p for p in problems if p in KINODYNAMIC_PROBLEMS]
    problems = [p for p in problems if p not in KINODYNAMIC_PROBLEMS]
    exps = benchmark(problems, planners, runs=args.runs, time_limit=args.time_limit, seed=args.seed,
                     ompl=args.ompl, default=args.default, workers=args.workers,
                     ray_address=args.ray) if problems else []
    if kino:
        from passo.planning.control.bench import benchmark_control
        from passo.planning.control.planner import control_planner_names

        names = control_planner_names() if args.planners.strip().lower() == "all" else [
            p for p in planners if p.lower() in {n.lower() for n in control_planner_names()}]
        if not names:
            raise InvalidArgument(f"--planners {args.planners} names no control planner for "
                                  f"{', '.join(kino)}; give RRT, KPIECE1, EST, PDST or SST")
        exps += benchmark_control(kino, names, runs=args.runs, time_limit=args.time_limit,
                                  seed=args.seed, ompl=args.ompl)
    write_log(args.output, exps)
    for exp in exps:
        for row in summarize(exp):
            print(f"{exp.name:16s} {row['planner']:26s} median {row['median_time_s']:.4f} s  "
                  f"success {row['success']:.0%}  checks {row['median_checks']:.0f}", file=sys.stdout)
    print(f"wrote {args.output}")
    return 0
