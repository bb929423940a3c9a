"""Benchmarks: built-in problems, planners × problems × runs, OMPL's benchmark log format."""

from passo.planning.benchmark.log import Experiment, PlannerRuns, write_log
from passo.planning.benchmark.problems import BUILTIN_PROBLEMS, BenchProblem, load_problem
from passo.planning.benchmark.runner import benchmark, run_jobs, summarize

__all__ = ["BUILTIN_PROBLEMS", "BenchProblem", "Experiment", "PlannerRuns", "benchmark",
           "load_problem", "run_jobs", "summarize", "write_log"]
