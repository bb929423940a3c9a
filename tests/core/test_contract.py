"""The README's contract, each guarantee a test: exit codes, one stderr line, the traceback file
of an internal error, negative option values, one validator, outputs published as a set (a
full disk, a short write, an interrupt), private cache folders."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import passo._io as pio
from passo._cache import private_dir, seal, unseal
from passo.cli import EXIT_CODES, build_parser, join_negative_values, main
from passo.errors import InvalidArgument, OutputError, ResourceLimit, ScenarioError
from passo.validate import POSITIVE, Range, check_memory, check_value, cli_type


def _with_command(monkeypatch, func):
    """``passo boom`` running ``func``."""
    import passo.cli as cli

    real = cli.build_parser

    def fake():
        p = real()
        sub = next(a for a in p._actions if a.dest == "command")
        sub.add_parser("boom").set_defaults(func=func)
        return p

    monkeypatch.setattr(cli, "build_parser", fake)


def _one_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, lines
    return lines[0]


def test_help_documents_the_exit_codes(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "0 done" in out and "2 bad input" in out and "3 internal error" in out
    assert main(["footsteps", "--help"]) == 0
    assert "3 internal error" in capsys.readouterr().out
    assert "130 interrupted" in EXIT_CODES


def test_usage_errors_are_one_line_exit_2(capsys):
    assert main(["footsteps", "--world", "room"]) == 2
    line = _one_line(capsys.readouterr().err)
    assert line.startswith("passo footsteps: error:") and "--help" in line


def test_an_internal_error_is_exit_3_with_the_traceback_written(monkeypatch, capsys, tmp_path):
    monkeypatch.setenv("PASSO_CACHE_DIR", str(tmp_path / "c"))
    monkeypatch.delenv("PASSO_DEBUG", raising=False)

    def boom(args):
        return [][1]

    _with_command(monkeypatch, boom)
    assert main(["boom"]) == 3
    line = _one_line(capsys.readouterr().err)
    assert "internal error: IndexError" in line and "please report" in line
    written = Path(line.rsplit("written to ", 1)[1])
    assert written.parent == tmp_path / "c" / "crash" and "Traceback" in written.read_text()
    assert (written.parent.stat().st_mode & 0o777) == 0o700
    assert main(["--debug", "boom"]) == 3
    assert "Traceback" in capsys.readouterr().err


@pytest.mark.parametrize("exc, words", [
    (PermissionError(errno.EACCES, "Permission denied", "/x/out.bt"), ["/x/out.bt", "Permission denied", "EACCES"]),
    (OSError(errno.ENOSPC, "No space left on device", "/x/a.png"), ["/x/a.png", "No space left", "ENOSPC",
                                                                  "free some disk space"]),
    (MemoryError("Unable to allocate 201 GiB for an array"), ["out of memory", "201 GiB"]),
    (UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte"), ["not UTF-8"]),
])
def test_system_errors_are_exit_2_naming_what_and_where(monkeypatch, capsys, exc, words):
    def boom(args):
        raise exc

    _with_command(monkeypatch, boom)
    assert main(["boom"]) == 2
    line = _one_line(capsys.readouterr().err)
    assert line.startswith("passo boom: error:") and all(w in line for w in words), line


def test_interrupt_is_130_and_writes_nothing(monkeypatch, capsys, tmp_path):
    def boom(args):
        pio.write_text(tmp_path / "a.txt", "a")
        raise KeyboardInterrupt

    _with_command(monkeypatch, boom)
    assert main(["boom"]) == 130
    assert "interrupted" in _one_line(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


def test_negative_option_values_are_ordinary():
    p = build_parser()
    argv = join_negative_values(p, ["footsteps", "--start", "-0.3,0,0", "--goal", "-1e-3,-2,-.5", "--world", "w",
                                    "--robot", "r", "-o", "x.json"])
    a = p.parse_args(argv)
    assert a.start == "-0.3,0,0" and a.goal == "-1e-3,-2,-.5"
    # a flag followed by something else is left alone
    assert join_negative_values(p, ["map", "m.obj", "--fill", "-o", "x.bt"])[-2:] == ["-o", "x.bt"]


def test_one_validator_for_cli_dataclasses_and_scenarios():
    from passo.footsteps import FootstepPlannerParams
    from passo.scenario import scenario_from_dict
    from passo.walking import WalkingParams

    assert check_value(3, "n", Range(lo=1, integer=True)) == 3
    for bad in (True, float("nan"), float("inf"), "1", None, 0):
        with pytest.raises(InvalidArgument, match="x must be a finite number > 0"):
            check_value(bad, "x", POSITIVE)
    parse = cli_type(Range(lo=4, hi=4096, integer=True, even=True), "--angle-bins")
    assert parse("64") == 64
    for bad in ("5", "1000000000", "2.5", "x"):
        with pytest.raises(Exception, match="even integer"):
            parse(bad)
    with pytest.raises(InvalidArgument, match="num_angle_bins must be an even integer ≥ 4 and ≤ 4096"):
        FootstepPlannerParams(num_angle_bins=10**9)
    with pytest.raises(InvalidArgument, match="walking.single_support must be a finite number > 0"):
        WalkingParams(single_support=True)
    doc = {"start": [0, 0, 0], "goal": [1, 0, 0], "world": {"source": "room", "bbox": "all"},
           "robot": {"source": "passo-mini"}}
    with pytest.raises(ScenarioError, match=r"\[world\] bbox must be"):
        scenario_from_dict(doc)
    with pytest.raises(ScenarioError, match="seed must be an integer ≥ 0"):
        scenario_from_dict({**doc, "world": {"source": "room"}, "seed": -1})


def test_memory_is_estimated_before_allocating():
    with pytest.raises(ResourceLimit, match=r"201 GiB.*--samples"):
        check_memory(8.0 * 10**9 * 27, "--samples 1000000000", "lower --samples")
    check_memory(1024, "a little", "nothing")


def test_robot_samples_memory_is_refused_before_any_work(capsys, tmp_path):
    assert main(["robot", "passo-mini", "--srdf", str(tmp_path / "r.srdf"), "--samples", "100000000000"]) == 2
    line = _one_line(capsys.readouterr().err)
    assert "GiB" in line and "--samples" in line and not (tmp_path / "r.srdf").exists()


def test_builtin_worlds_refuse_mesh_options(capsys, tmp_path):
    for opt in (["--scale", "0.5"], ["--up", "y"], ["--fill"]):
        assert main(["map", "room", "-o", str(tmp_path / "x.bt"), *opt]) == 2
        assert "built-in world 'room'" in _one_line(capsys.readouterr().err)
    assert not (tmp_path / "x.bt").exists()


# --- outputs as a set ------------------------------------------------------------------------


def test_an_output_set_publishes_every_file_or_none(tmp_path):
    with pio.output_set():
        pio.write_text(tmp_path / "a.txt", "a")
        with pio.atomic_dir(tmp_path / "d") as d:
            pio.write_text(d / "b.txt", "b")
        assert not (tmp_path / "a.txt").exists() and not (tmp_path / "d").exists()  # not yet
    assert (tmp_path / "a.txt").read_text() == "a" and (tmp_path / "d" / "b.txt").read_text() == "b"
    with pytest.raises(RuntimeError), pio.output_set():
        pio.write_text(tmp_path / "a.txt", "changed")
        pio.write_text(tmp_path / "c.txt", "c")
        raise RuntimeError
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "d"]
    assert (tmp_path / "a.txt").read_text() == "a"


def test_a_full_disk_at_flush_leaves_nothing(tmp_path, monkeypatch):
    real = pio._fsync_file
    calls = []

    def fsync(p):
        calls.append(p)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, "No space left on device", str(p))
        real(p)

    monkeypatch.setattr(pio, "_fsync_file", fsync)
    with pytest.raises(OSError), pio.output_set():
        pio.write_text(tmp_path / "a.txt", "a")
        pio.write_text(tmp_path / "b.txt", "b")
    assert list(tmp_path.iterdir()) == []


def test_a_short_write_is_caught_by_the_size_check(tmp_path, monkeypatch):
    real_open = open

    class Short:
        def __init__(self, f):
            self.f = f

        def write(self, data):
            return self.f.write(data[: len(data) // 2])  # a writer that loses the rest silently

        def __getattr__(self, k):
            return getattr(self.f, k)

        def __enter__(self):
            return self

        def __exit__(self, *a):
            self.f.close()

    monkeypatch.setattr(pio, "open", lambda p, m="r", *a, **k: Short(real_open(p, m, *a, **k)), raising=False)
    with pytest.raises(OutputError, match="stopped after 5 of 10 bytes"):
        pio.write_bytes(tmp_path / "x.bin", b"0123456789")
    assert list(tmp_path.iterdir()) == []


def _mount_tmpfs(path: Path, size: str) -> bool:
    path.mkdir()
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        return False
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True)
    return r.returncode == 0


def test_map_on_a_full_file_system_leaves_nothing(tmp_path):
    """``passo map`` onto a 64 KiB tmpfs: the pictures do not fit; exit 2, nothing left."""
    mnt = tmp_path / "small"
    if not _mount_tmpfs(mnt, "64k"):
        pytest.skip("needs root to mount a small tmpfs (the fault-injection tests above cover the same path)")
    try:
        env = {**os.environ, "PASSO_QUIET": "1"}
        p = subprocess.run([sys.executable, "-m", "passo", "map", "room", "-o", str(mnt / "room.bt"),
                            "--resolution", "0.02", "--png", str(mnt / "pics")], capture_output=True, text=True,
                           env=env, timeout=300)
        assert p.returncode == 2, p.stderr
        line = _one_line(p.stderr)
        assert "No space left on device" in line or "disk full" in line
        assert list(mnt.iterdir()) == []
    finally:
        subprocess.run(["umount", str(mnt)], check=False)


@pytest.mark.parametrize("argv, outputs", [
    (["map", "room", "-o", "room.bt", "--resolution", "0.02", "--png", "pics"], ["room.bt", "pics"]),
    (["footsteps", "--world", "room", "--robot", "passo-mini", "--start", "0.6,0.7,0", "--goal", "3.3,0.8,0",
      "-o", "plan.json"], ["plan.json", "plan.png"]),
    (["walk", "--world", "empty", "--robot", "passo-mini", "--start", "-0.3,0,0", "--goal", "0.3,0,0", "-o", "w"],
     ["w"]),
])
def test_an_interrupt_at_any_point_leaves_all_or_nothing(tmp_path, argv, outputs):
    """SIGINT at several points of a run: exit 130 and nothing, or a complete set (exit 0/1)."""
    env = {**os.environ, "PASSO_QUIET": "1", "PASSO_CACHE_DIR": str(tmp_path / "cache")}
    for k, delay in enumerate((0.5, 2.0, 5.0)):
        d = tmp_path / f"run{k}"
        d.mkdir()
        proc = subprocess.Popen([sys.executable, "-m", "passo", *argv], cwd=d, env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=600)
        left = sorted(p.name for p in d.iterdir())
        if left:  # finished before the signal (or while publishing): the whole set
            assert proc.returncode in (0, 1) and left == sorted(outputs), (proc.returncode, left, err)
        else:  # 130 from passo (a signal while the interpreter itself still starts stops it earlier)
            assert proc.returncode != 0, err
            if "Traceback" not in err:
                assert proc.returncode in (130, -signal.SIGINT) and "interrupted" in err, (proc.returncode, err)


# --- caches -----------------------------------------------------------------------------------


def test_private_cache_folders(tmp_path):
    d = private_dir(tmp_path / "a" / "b")
    assert d is not None and (d.stat().st_mode & 0o777) == 0o700
    os.chmod(d, 0o777)
    assert private_dir(d) is None
    f = tmp_path / "f"
    f.write_text("x")
    assert private_dir(f) is None


def test_sealed_entries_detect_any_change():
    data = seal(b"payload" * 100)
    assert unseal(data) == b"payload" * 100
    for i in (0, 20, len(data) - 1):
        b = bytearray(data)
        b[i] ^= 1
        assert unseal(bytes(b)) is None
    assert unseal(data[:-1]) is None and unseal(b"") is None


def test_check_tables_refuses_what_could_read_outside_the_arrays():
    from passo.planning.pair_grid_cache import check_tables

    t = {"iq": np.array([0, 1]), "lo": np.zeros(2), "h": np.full(2, 0.1), "n": np.array([3, 4]),
         "strides": np.array([4, 1]), "D": np.ones(12), "rho": np.ones(2), "pair": (0, 1)}
    names = [("a", "b")]
    assert check_tables([t], names, nq=2, links=["a", "b"]) is None
    for key, value in (("iq", np.array([0, 5])), ("D", np.ones(11)), ("strides", np.array([3, 1])),
                       ("h", np.array([0.1, 0.0])), ("D", np.full(12, np.nan)), ("pair", (0, 7)),
                       ("iq", np.array([0.0, 1.0])), ("n", np.array([0, 4]))):
        assert check_tables([{**t, key: value}], names, nq=2, links=["a", "b"]) is not None, key
    assert check_tables([t], [("b", "a")], nq=2, links=["a", "b"]) is not None


def test_free_space_is_checked_before_a_write_of_known_size(tmp_path, monkeypatch):
    import collections

    usage = collections.namedtuple("usage", "total used free")
    monkeypatch.setattr(pio.shutil, "disk_usage", lambda p: usage(100, 90, 10))
    with pytest.raises(OutputError, match="needs 11 bytes but only 10 are free"):
        pio.write_bytes(tmp_path / "x.bin", b"0123456789a")
    assert list(tmp_path.iterdir()) == []


def test_an_interrupt_while_publishing_completes_the_set(tmp_path, monkeypatch):
    """SIGINT held off during the renames is delivered at their end: the set is whole."""
    real = pio._replace_dir

    def replace_then_interrupt(tmp, final):
        real(tmp, final)
        os.kill(os.getpid(), signal.SIGINT)  # pending until the mask is restored

    import threading

    monkeypatch.setattr(pio, "_replace_dir", replace_then_interrupt)
    other = threading.Thread(target=time.sleep, args=(1.0,))  # a thread that could take the signal
    other.start()
    with pio.output_set() as s:
        with pio.atomic_dir(tmp_path / "d") as d:
            pio.write_text(d / "a.txt", "a")
        pio.write_text(tmp_path / "b.txt", "b")
    assert s.interrupted
    assert (tmp_path / "d" / "a.txt").exists() and (tmp_path / "b.txt").exists()
