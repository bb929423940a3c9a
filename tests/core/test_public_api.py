"""Every name in ``passo.__all__`` resolves (the lazy re-exports point at real objects)."""

from __future__ import annotations

import pytest

import passo


@pytest.mark.parametrize("name", passo.__all__)
def test_public_name_resolves(name):
    assert getattr(passo, name) is not None


def test_unknown_name_is_attribute_error():
    with pytest.raises(AttributeError):
        passo.no_such_thing  # noqa: B018
