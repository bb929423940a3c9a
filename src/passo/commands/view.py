"""``passo view [DIR|SCENARIO]``: the web viewer."""

from __future__ import annotations

import argparse
import sys

from passo.commands._common import Range, add_package_path, add_robot, add_seed, add_world, cli_type


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "view", help="web viewer (viser): map, octree, robot, TF, footsteps, walk playback",
        description="Start the web viewer on 127.0.0.1 (unless --host says otherwise) and print its URL. "
        "Give a walk directory (from passo walk / passo demo), a scenario .toml, or --world/--robot.",
    )
    p.add_argument("source", nargs="?", help="walk directory or scenario .toml")
    add_world(p, required=False)
    add_robot(p, required=False)
    add_package_path(p)
    add_seed(p)
    p.add_argument("--port", type=cli_type(Range(lo=1, hi=65535, integer=True), "--port"), default=8080,
                   help="port to listen on, 1 … 65535 (default 8080)")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1: this machine only)")
    p.add_argument("--config", help="display configuration JSON saved from the viewer")
    p.add_argument("--start", help="start pose x,y,yaw")
    p.add_argument("--goal", help="goal pose x,y,yaw")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo.errors import InvalidArgument
    from passo.viewer.launch import viewer_from_args

    if not str(args.host).strip():
        raise InvalidArgument("--host must name an address (127.0.0.1 for this machine only, "
                              "0.0.0.0 for every interface), got an empty one")
    viewer = viewer_from_args(args)
    url = viewer.start()
    print(f"passo viewer: {url}  (Ctrl-C to stop)", flush=True)
    try:
        viewer.server.sleep_forever()
    except KeyboardInterrupt:
        print("passo viewer: stopped", file=sys.stderr)
    finally:
        viewer.stop()
    return 0
