"""Run the whole hostile-input corpus (tests/fuzz/corpus.py) and count the cases that break the
contract, on whichever passo is importable (``PYTHONPATH=/some/tree/src``).

    python tests/fuzz/run_corpus.py [--quick] [--kind KIND] [--subprocess] [-v]
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from tests.fuzz.corpus import cases, problems, run_case


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="only the quick subset")
    ap.add_argument("--kind", action="append", help="only these kinds (repeatable)")
    ap.add_argument("--subprocess", action="store_true", help="every case in a subprocess")
    ap.add_argument("--skip-hazards", action="store_true",
                    help="count the cases that exhausted memory before the fixes as failed, unrun")
    ap.add_argument("-v", "--verbose", action="store_true")
    a = ap.parse_args()
    import passo

    todo = [c for c in cases() if (not a.quick or c.quick) and (not a.kind or c.kind in a.kind)]
    print(f"passo from {passo.__file__}; {len(todo)} cases", flush=True)
    failed: dict[str, list[str]] = {}
    by_kind: dict[str, list[int]] = {}
    t0 = time.perf_counter()
    root = Path(tempfile.mkdtemp(prefix="passo-corpus-"))
    for i, c in enumerate(todo):
        d = root / f"c{i}"
        if a.skip_hazards and c.hazard:
            bad = ["not run: exhausts the machine's memory on this tree"]
        else:
            out = run_case(c, d, in_process=False if a.subprocess else None)
            bad = problems(c, out, d)
        k = by_kind.setdefault(c.kind, [0, 0])
        k[0] += 1
        if bad:
            k[1] += 1
            failed[c.name] = bad
            print(f"FAIL {c.name}: {'; '.join(bad)}", flush=True)
            if a.verbose:
                print("   stderr:", out.stderr.strip()[-600:], flush=True)
        elif a.verbose:
            print(f"ok   {c.name} ({out.code})", flush=True)
        shutil.rmtree(d, ignore_errors=True)
    print(f"\n{len(todo)} cases, {len(failed)} failed, in {time.perf_counter() - t0:.0f} s")
    for kind, (n, f) in sorted(by_kind.items()):
        print(f"  {kind:8s} {n:4d} cases, {f:3d} failed")
    shutil.rmtree(root, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
