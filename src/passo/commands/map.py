"""``passo map MESH -o OUT.bt`` (mesh or SDF → OctoMap) and ``passo map-info MAP`` (what a map holds)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from passo.commands._common import POSITIVE, Range, add_sdf_options, cli_type, sdf_options
from passo.errors import OutputError


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "map", help="mesh, Gazebo SDF or built-in world → OctoMap .bt (exact voxelization)",
        description="Voxelize a mesh (.obj .stl .ply .off .dae), a Gazebo SDF world or model (.sdf, "
        ".world, a model folder) or a built-in world by exact triangle–box overlap and write an "
        "OctoMap binary octree (.bt) that octovis and octomap_server read. COLLADA units are "
        "applied automatically.",
    )
    p.add_argument("mesh", metavar="MESH", help="mesh file, SDF file or model folder, or built-in world name")
    p.add_argument("-o", "--output", required=True, metavar="OUT.bt", help="OctoMap file to write")
    _add_mesh_options(p)
    add_sdf_options(p)
    p.add_argument("--png", metavar="DIR", help="also write floor_map.png and octree_slices.png into DIR")
    p.add_argument("--floor-resolution", type=cli_type(POSITIVE, "--floor-resolution"), default=0.02, metavar="M",
                   help="floor map cell size for --png [m] (default 0.02)")
    p.set_defaults(func=run_map)

    q = sub.add_parser(
        "map-info", help="what a map holds: bounds, resolution, counts, occupied volume",
        description="Load a map (.bt, mesh, SDF file or model folder, or built-in world name) and print "
        "its bounds, resolution, node and leaf counts, occupied and free volume, the floor height, "
        "and for SDF the models found with their poses.",
    )
    q.add_argument("map", metavar="MAP", help=".bt file, mesh file, SDF file or model folder, or built-in world name")
    q.add_argument("--resolution", type=cli_type(POSITIVE, "--resolution"), default=0.05, metavar="M",
                   help="voxel size when MAP is a mesh [m] (default 0.05)")
    q.add_argument("--json", action="store_true", help="print the summary as JSON")
    add_sdf_options(q)
    q.set_defaults(func=run_info)


def _add_mesh_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--resolution", type=cli_type(POSITIVE, "--resolution"), default=0.05, metavar="M",
                   help="voxel size [m] (default 0.05)")
    p.add_argument("--scale", type=cli_type(POSITIVE, "--scale"), metavar="S",
                   help="metres per mesh unit (default: 1, or the COLLADA <unit meter>)")
    p.add_argument("--up", choices=("z", "y"), default=None, help="the mesh's up axis (default z)")
    p.add_argument("--bbox", type=cli_type(Range(), "--bbox"), nargs=6, metavar=("XMIN", "YMIN", "ZMIN", "XMAX", "YMAX", "ZMAX"),
                   help="crop the mesh to this box [m]")
    p.add_argument("--fill", action="store_true", help="fill the interiors of closed objects")
    p.add_argument("--mark-free", action="store_true",
                   help="mark the space inside the bounds free (default: unknown)")


def world_summary(world: Any) -> dict[str, Any]:
    """Bounds, resolution, counts and volumes of a world (``map-info --json``)."""
    st = world.octree.stats()
    return {
        "name": world.name,
        "source": world.source,
        "bounds_m": [[float(v) for v in row] for row in world.bounds],
        "floor_z_m": world.floor_z,
        "floor_in_model": world.has_floor,
        **st,
        "models": list(getattr(world, "models", [])),
    }


def run_map(args: argparse.Namespace) -> int:
    from passo._io import check_output_dir, check_output_file
    from passo.commands._common import output_file
    from passo.world import load_world
    from passo.world.report import write_world_pictures

    out = output_file(args.output, "-o", (".bt",))
    assert out is not None
    png_dir = check_output_dir(args.png, "--png") if args.png else None
    if png_dir is not None and png_dir.resolve() == out.resolve():
        raise OutputError("--png names the same path as -o; give a folder for the pictures")
    if png_dir is not None:
        for name in ("floor_map.png", "octree_slices.png"):
            if (png_dir / name).is_dir():
                check_output_file(png_dir / name, "--png")
    world = load_world(args.mesh, resolution=args.resolution, scale=args.scale,
                       up=args.up,
                       bbox=args.bbox, fill=args.fill or None, mark_free=args.mark_free, **sdf_options(args))
    fm = world.floor_map(args.floor_resolution) if png_dir is not None else None
    world.save(out)  # published with the pictures, at the end of the command (passo._io.output_set)
    written = []
    if fm is not None and png_dir is not None:
        if png_dir.is_dir():
            written = write_world_pictures(world, fm, png_dir)
        else:  # a new folder: made and published with the .bt, or not at all
            from passo._io import atomic_dir

            with atomic_dir(png_dir) as tmp:
                written = [png_dir / p.name for p in write_world_pictures(world, fm, tmp)]
    for p in written:
        print(f"wrote {p}")
    st = world.octree.stats()
    print(f"wrote {out}: {st['occupied_leaves']} occupied and {st['free_leaves']} free leaves at "
          f"{world.resolution:g} m, occupied volume {st['occupied_volume_m3']:.3f} m³")
    return 0


def run_info(args: argparse.Namespace) -> int:
    from passo.world import load_world

    world = load_world(args.map, resolution=args.resolution, **sdf_options(args))
    s = world_summary(world)
    if args.json:
        json.dump(s, sys.stdout, indent=2)
        print()
        return 0
    b = s["bounds_m"]
    print(f"{s['name']}  ({s['source']})")
    print(f"  resolution      {s['resolution_m']:g} m")
    print(f"  bounds          x {b[0][0]:.3f} … {b[1][0]:.3f}   y {b[0][1]:.3f} … {b[1][1]:.3f}   "
          f"z {b[0][2]:.3f} … {b[1][2]:.3f} m")
    print(f"  size            {b[1][0] - b[0][0]:.3f} × {b[1][1] - b[0][1]:.3f} × {b[1][2] - b[0][2]:.3f} m")
    print(f"  nodes           {s['nodes']}  (leaves {s['leaves']}: {s['occupied_leaves']} occupied, "
          f"{s['free_leaves']} free)")
    print(f"  occupied volume {s['occupied_volume_m3']:.3f} m³   free volume {s['free_volume_m3']:.3f} m³")
    print(f"  floor           z = {s['floor_z_m']:.3f} m "
          + ("(in the model)" if s["floor_in_model"] else "(ground plane assumed)"))
    print(f"  memory          {s['memory_bytes'] / 2**20:.1f} MiB")
    if s["models"]:
        print(f"  models          {len(s['models'])} (x y z [m], roll pitch yaw [rad])")
        width = max(len(m["name"]) for m in s["models"])
        for m in s["models"]:
            x, y, z, r, p, w = m["pose"]
            print(f"    {m['name']:<{width}}  {x:8.3f} {y:8.3f} {z:7.3f}  {r:6.3f} {p:6.3f} {w:6.3f}  "
                  f"{'static' if m['static'] else 'non-static'}, {m['geometries']} shape(s)")
    return 0
