"""The numpy-built .bt stream is exactly what OctoMap itself writes for the same voxels."""

from __future__ import annotations

import numpy as np
import octomap
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from passo.world.octree_stream import TreeLevels, bt_header, demorton, morton, tree_from_levels


def _reference(keys: np.ndarray, r: float, free_box: tuple[np.ndarray, np.ndarray] | None = None) -> bytes:
    tree = octomap.OcTree(r)
    if free_box is not None:
        lo, hi = free_box
        g = np.stack(np.meshgrid(*[np.arange(a, b + 1) for a, b in zip(lo, hi, strict=True)],
                                 indexing="ij"), -1).reshape(-1, 3)
        tree.updateNodes((g + 0.5) * r, -1000.0, lazy_eval=True)
    if len(keys):
        tree.updateNodes((keys + 0.5) * r, 1000.0, lazy_eval=True)
    tree.updateInnerOccupancy()
    return bytes(tree.writeBinary())


@settings(max_examples=40, deadline=None)
@given(arrays(np.int64, st.tuples(st.integers(1, 300), st.just(3)), elements=st.integers(-40, 40)))
def test_stream_is_byte_identical_to_octomap(keys: np.ndarray) -> None:
    r = 0.1
    levels = TreeLevels(keys)
    assert bt_header(levels.size, r) + levels.stream() == _reference(keys, r)


def test_pruned_blocks_and_far_keys() -> None:
    block = np.stack(np.meshgrid(*[np.arange(16)] * 3, indexing="ij"), -1).reshape(-1, 3)
    keys = np.concatenate([block - 8, block + 1008, [[-32768, 32767, 0]]])
    levels = TreeLevels(keys)
    assert bt_header(levels.size, 0.05) + levels.stream() == _reference(keys, 0.05)
    tree = tree_from_levels(levels, 0.05)
    # -8..7 straddles the origin: eight 8³ cubes; 1008..1023 is one aligned 16³ cube.
    assert tree.getNumLeafNodes() == 8 + 1 + 1


def test_free_box_matches_octomap_marking_every_voxel() -> None:
    rng = np.random.default_rng(4)
    keys = rng.integers(-20, 25, (500, 3))
    lo, hi = np.array([-23, -17, -5]), np.array([30, 26, 11])
    levels = TreeLevels(keys, (lo, hi))
    tree = tree_from_levels(levels, 0.1)
    assert bytes(tree.writeBinary()) == _reference(keys, 0.1, (lo, hi))


def test_empty_tree() -> None:
    levels = TreeLevels(np.zeros((0, 3), dtype=np.int64))
    assert levels.size == 0
    assert tree_from_levels(levels, 0.1).size() == 0


@given(arrays(np.int64, (50, 3), elements=st.integers(0, 65535)))
def test_morton_round_trip(keys: np.ndarray) -> None:
    np.testing.assert_array_equal(demorton(morton(keys)), keys)
