"""Display configuration: JSON round trip and clear errors."""

from __future__ import annotations

import json

import pytest

from passo.errors import InvalidArgument
from passo.viewer.config import DisplayConfig


def test_round_trip(tmp_path):
    cfg = DisplayConfig()
    cfg.grid.cell_size = 0.25
    cfg.tf.enabled = True
    cfg.view = "top_down"
    cfg.odometry.color = (1, 2, 3)
    cfg.save(tmp_path / "view.json")
    back = DisplayConfig.load(tmp_path / "view.json")
    assert back == cfg


def test_unknown_keys_name_the_nearest(tmp_path):
    (tmp_path / "v.json").write_text(json.dumps({"gird": {}}))
    with pytest.raises(InvalidArgument, match="did you mean 'grid'"):
        DisplayConfig.load(tmp_path / "v.json")
    with pytest.raises(InvalidArgument, match="cell_size"):
        DisplayConfig.from_dict({"grid": {"cell_sise": 1}})
    with pytest.raises(InvalidArgument, match="view"):
        DisplayConfig.from_dict({"view": "sideways"})


def test_broken_json(tmp_path):
    (tmp_path / "v.json").write_text("{not json")
    with pytest.raises(InvalidArgument, match="not valid JSON"):
        DisplayConfig.load(tmp_path / "v.json")
