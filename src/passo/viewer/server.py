"""Starting the viser server safely: loopback by default, a clear error when the port is taken."""

from __future__ import annotations

import errno
import socket
import sys

from passo.errors import ViewerError

LOOPBACK = {"127.0.0.1", "localhost", "::1"}


def check_port_free(host: str, port: int) -> None:
    """Raise :class:`ViewerError` (with a suggestion) when ``host:port`` cannot be bound."""
    if not 0 < port < 65536:
        raise ViewerError(f"port {port} is out of range; use 1–65535 (e.g. --port 8080)")
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        try:
            s.bind((host, port))
        except OSError as e:
            if e.errno in (errno.EADDRINUSE, errno.EACCES):
                raise ViewerError(
                    f"port {port} on {host} is already in use; pass another one with --port "
                    f"(e.g. --port {port + 1}) or stop the program using it (lsof -i :{port})"
                ) from e
            raise ViewerError(f"cannot listen on {host}:{port}: {e.strerror}; check --host") from e


def warn_if_public(host: str) -> None:
    """Warn on stderr when the viewer listens beyond this machine."""
    if host not in LOOPBACK:
        print(
            f"warning: the viewer listens on {host}, reachable from other machines; "
            "anyone who can reach it can drive the planner. Prefer 127.0.0.1 with an SSH port forward.",
            file=sys.stderr,
        )


def find_free_port(host: str = "127.0.0.1") -> int:
    """A port the OS says is free right now (for tests)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])
