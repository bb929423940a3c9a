"""Sweeps: robots × scenes × parameter variants × seeds, each the whole pipeline, scored.

- :mod:`passo.sweep.scenes` — seeded scene generators (box clutter, corridors with doorways,
  rooms, any world with random start/goal pairs), each scene with a route guaranteed on the
  floor map (:mod:`passo.sweep.floor_route`) and written as a scenario one can re-run
  (:mod:`passo.sweep.scene_files`).
- :mod:`passo.sweep.spec` — the sweep spec (TOML) and the jobs it expands to.
- :mod:`passo.sweep.job` — one job: the pipeline (and the simulation, optionally pushed:
  :mod:`passo.sweep.push`), its outcome as a row with the cause of a failure by stage.
- :mod:`passo.sweep.executor` — jobs in this process, a process pool or on Ray, the same
  results either way; a crashed worker's job is retried once.
- :mod:`passo.sweep.runner` — :func:`run_sweep`: resumable, with a progress bar;
  :mod:`passo.sweep.results` (CSV/Parquet, Wilson intervals) and :mod:`passo.sweep.report`.
"""

from passo.sweep.executor import Crashed, map_jobs
from passo.sweep.results import scores, wilson
from passo.sweep.runner import SweepResult, run_sweep
from passo.sweep.scenes import GENERATORS, Scene, generate
from passo.sweep.spec import EXAMPLE, Job, SweepSpec, jobs, load_spec, spec_from_text

__all__ = [
    "EXAMPLE",
    "GENERATORS",
    "Crashed",
    "Job",
    "Scene",
    "SweepResult",
    "SweepSpec",
    "generate",
    "jobs",
    "load_spec",
    "map_jobs",
    "run_sweep",
    "scores",
    "spec_from_text",
    "wilson",
]
