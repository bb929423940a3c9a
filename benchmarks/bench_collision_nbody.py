"""I-COLLIDE's headline case: 1,000 moving convex polytopes, all colliding pairs every frame.

Cohen, Lin, Manocha & Ponamgi (1995) ran 1,000 polytopes moving in a box that they fill to
5 %, and found every colliding pair at about 20 frames/s on an HP-9000. Here: 1,000 polytopes
of 56 faces (convex hulls of 30 random points on a sphere), scaled so their volumes fill 5 % of
a unit box, moving and tumbling with bounces off the walls. The scene's pairs are compared with
a brute-force all-pairs coal check on every frame of a verification run (bounding-sphere
culled: exact) and on a few frames without culling (all 499,500 pairs), then timed.

Figures printed: frames/s of ``MovingObjectsScene`` (method "coherent", wall and CPU time; the
poses are computed before the timed loop) against the target (1,000 frames/s), the 1995 figure
(20 frames/s) and coal's broad-phase managers measured in the same run (the anchor: coal does
broad and narrow phase in C++, objects moved from Python). Every 20th of the timed frames is
checked against brute force afterwards too. ``--n``, ``--speed``, ``--spin`` and ``--density``
change the set-up.
"""

from __future__ import annotations

import argparse
import time

import coal
import numpy as np
import pinocchio as pin

from passo.collision import METHODS, MovingObjectsScene, brute_force_pairs

TARGET_FPS = 1000.0
ICOLLIDE_1995_FPS = 20.0


def make_scene(n: int, density: float, rng: np.random.Generator) -> tuple[list, float]:
    shapes, volumes = [], []
    for _ in range(n):
        v = rng.normal(size=(30, 3))
        v /= np.linalg.norm(v, axis=1, keepdims=True)
        pts = coal.StdVec_Vec3s()
        for p in v:
            pts.append(p)
        c = coal.Convex.convexHull(pts, True, "")
        shapes.append(v)
        volumes.append(c.computeVolume())
    scale = (density / np.sum(volumes)) ** (1 / 3)  # unit box: Σ s³·V_i = density
    out = []
    for v in shapes:
        pts = coal.StdVec_Vec3s()
        for p in v * scale:
            pts.append(p)
        out.append(coal.Convex.convexHull(pts, True, ""))
    return out, scale


def motion(n: int, rng: np.random.Generator, speed: float, spin: float):
    p = rng.uniform(0, 1, (n, 3))
    v = rng.normal(size=(n, 3)) * speed
    R = np.array([pin.exp3(rng.normal(size=3)) for _ in range(n)])
    W = np.array([pin.exp3(rng.normal(size=3) * spin) for _ in range(n)])
    while True:
        p = p + v
        out = (p < 0) | (p > 1)
        v[out] *= -1
        p = np.clip(p, 0, 1)
        R = R @ W
        yield R, p


class _ManagerScene:
    """A coal manager driven like ``MovingObjectsScene(method=…)``, for managers it leaves out."""

    def __init__(self, shapes: list, mgr) -> None:
        self.mgr, self.shapes = mgr, shapes
        self.objs = [coal.CollisionObject(s, coal.Transform3s()) for s in shapes]
        for o in self.objs:
            mgr.registerObject(o)
        mgr.setup()
        self.index = {s.id(): k for k, s in enumerate(shapes)}
        self.pairs = np.zeros((0, 2), dtype=np.int64)

    def update(self, R: np.ndarray, p: np.ndarray) -> None:
        for o, Ri, pi in zip(self.objs, R, p, strict=True):
            o.setTransform(coal.Transform3s(Ri, pi))
            o.computeAABB()
        self.mgr.update()
        cb = coal.CollisionCallBackDefault()
        cb.data.request.num_max_contacts = 1 << 20
        self.mgr.collide(cb)
        got = {tuple(sorted((self.index[c.o1.id()], self.index[c.o2.id()])))
               for c in cb.data.result.getContacts()}
        self.pairs = np.array(sorted(got), dtype=np.int64).reshape(-1, 2)

    def colliding_pairs(self) -> np.ndarray:
        return self.pairs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--frames", type=int, default=1000)
    ap.add_argument("--verify-frames", type=int, default=40)
    ap.add_argument("--full-frames", type=int, default=2,
                    help="verification frames checked on all n(n-1)/2 pairs (the rest culled)")
    ap.add_argument("--speed", type=float, default=0.08,
                    help="velocity per frame, in bounding radii (per axis, standard deviation)")
    ap.add_argument("--spin", type=float, default=0.03, help="rotation per frame [rad] (per axis)")
    ap.add_argument("--density", type=float, default=0.05, help="fraction of the box filled")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    shapes, scale = make_scene(args.n, args.density, rng)
    faces = int(np.mean([s.num_normals_and_offsets for s in shapes]))
    fill = sum(s.computeVolume() for s in shapes)
    speed, spin = args.speed * scale, args.spin
    print(f"{args.n} polytopes, {faces} faces each on average, filling {100 * fill:.2f} % of the box "
          f"(bounding radius {scale:.4f} m); per frame each moves ~{speed * np.sqrt(3):.4f} m and "
          f"turns ~{spin * np.sqrt(3):.3f} rad")

    # verification: every frame against the brute-force all-pairs answer
    t0 = time.perf_counter()
    scene = MovingObjectsScene(shapes)  # compiles (or loads numba's cache): not timed below
    print(f"scene built in {time.perf_counter() - t0:.1f} s (kernel compilation or cache load)")
    frames = motion(args.n, np.random.default_rng(args.seed + 1), speed, spin)
    total = 0
    for f in range(args.verify_frames):
        R, p = next(frames)
        scene.update(R, p)
        want = brute_force_pairs(shapes, R, p, cull=f >= args.full_frames)
        assert np.array_equal(scene.colliding_pairs(), want), f"frame {f}: pairs differ"
        total += len(want)
    print(f"verified {args.verify_frames} frames against brute force ({args.full_frames} of them on all "
          f"{args.n * (args.n - 1) // 2} pairs): equal; {total / max(args.verify_frames, 1):.0f} "
          "colliding pairs per frame")

    # timing: the coherent scene on precomputed poses (the motion itself is not the scene's work)
    seq = [next(frames) for _ in range(args.frames)]
    got = []
    calls = candidates = supports = 0
    t0, c0 = time.perf_counter(), time.process_time()
    for R, p in seq:
        scene.update(R, p)
        got.append(scene.colliding_pairs())
        calls += scene.stats["coal_calls"]
        candidates += scene.stats["candidates"]
        supports += scene.stats["support_calls"]
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    fps, cpu_fps = args.frames / wall, args.frames / cpu
    checked = list(range(0, args.frames, max(1, args.frames // 20)))
    for f in checked:
        assert np.array_equal(got[f], brute_force_pairs(shapes, *seq[f])), f"timed frame {f}: pairs differ"
    print(f"coherent: {fps:.0f} frames/s wall, {cpu_fps:.0f} frames/s CPU ({1e6 / cpu_fps:.0f} us CPU "
          f"a frame); {candidates / args.frames:.0f} candidate pairs, {calls / args.frames:.2f} left to "
          f"coal, {supports / max(candidates, 1):.2f} support calls a pair; {len(checked)} of the "
          "timed frames checked against brute force afterwards: equal")

    # anchor: coal's managers, same motion, a shorter run each, checked against brute force
    best = 0.0
    # coal's SaP manager is left out: with every object moving its frame time grows steeply
    # (measured: 100 objects 16 ms, 200: 0.22 s, 400: 5.4 s a frame); 1,000 did not finish a frame
    # in minutes.
    for method in ("DynamicAABBTree", "DynamicAABBTreeArray"):
        if method in METHODS:
            mgr = MovingObjectsScene(shapes, method=method)
        else:  # not offered by the scene (it misses pairs): measured here for the record
            mgr = _ManagerScene(shapes, getattr(coal, method + "CollisionManager")())
        nf = 20
        mseq = [next(frames) for _ in range(nf)]
        t0, c0 = time.perf_counter(), time.process_time()
        for R, p in mseq:
            mgr.update(R, p)
        mfps, mcpu = nf / (time.perf_counter() - t0), nf / (time.process_time() - c0)
        want = brute_force_pairs(shapes, *mseq[-1])
        mine = {tuple(x) for x in mgr.colliding_pairs().tolist()}
        truth = {tuple(x) for x in want.tolist()}
        note = "pairs equal brute force" if mine == truth else (
            f"WRONG: {len(truth - mine)} pairs missed, {len(mine - truth)} extra vs brute force")
        if mine == truth:
            best = max(best, mfps)
        print(f"coal {method}: {mfps:.0f} frames/s wall, {mcpu:.0f} CPU ({note} on its last frame)")
    print(f"RESULT frames/s {fps:.0f} (CPU {cpu_fps:.0f}); target {TARGET_FPS:.0f} "
          f"(ratio {fps / TARGET_FPS:.2f}); I-COLLIDE 1995 {ICOLLIDE_1995_FPS:.0f} "
          f"(x{fps / ICOLLIDE_1995_FPS:.0f}); best coal manager {best:.0f} (x{fps / best:.1f})")


if __name__ == "__main__":
    main()
