"""``passo demo [-o DIR]``: passo on the built-in world, written into DIR (default ``passo-demo/``).

For now this runs the world stages — octree, floor map, pictures — through
:func:`passo.world.report.build_world_demo`; the walking pipeline extends it.
"""

from __future__ import annotations

import argparse

from passo.commands._common import add_seed


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("demo", help="the pipeline on the built-in world; writes DIR (default passo-demo/)",
                       description="Build the built-in room's octree and floor map and draw them "
                       "(floor map with distance field, octree slices) into DIR.")
    p.add_argument("-o", "--output", default="passo-demo", metavar="DIR", help="output directory")
    p.add_argument("--world", default="room", metavar="W", help="built-in world or world file (default room)")
    p.add_argument("--resolution", type=float, default=0.02, metavar="M",
                   help="octree voxel and floor cell size [m] (default 0.02)")
    add_seed(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo._io import atomic_dir
    from passo.world.report import build_world_demo

    with atomic_dir(args.output) as tmp:
        written = build_world_demo(args.world, tmp, resolution=args.resolution, echo=print)
    print(f"wrote {args.output}/: " + ", ".join(p.name for p in written))
    return 0
