"""Gazebo SDFormat worlds and models (1.4–1.11) as passo worlds.

``load_world("model_folder/")``, ``load_world("my.world", model_path=[...])`` come here; so does
every command that takes a world ``W`` (``--model-path DIR``, ``--geometry collision|visual``).

The parser: a small reader on the standard library's ``xml.etree`` restricted to what passo
needs (:mod:`passo.world.sdf.reader` lists it), after weighing what PyPI offers:

* ``sdformat14-py-bindings`` (1.0.0, 2024) — an unofficial build of Gazebo's libsdformat14
  bindings: one 145 MB binary for CPython 3.11 on x86-64 only (passo supports 3.10+), one
  release, no maintainer activity; the official ``sdformat`` bindings ship with Gazebo's Debian
  packages, not on PyPI (the PyPI ``sdformat`` 0.23 is an unrelated "Standard Data Format").
* ``python-sdformat`` (0.4.0, 2022) — xsdata-generated classes; pins ``numpy<2`` and
  ``lxml<5`` (passo runs on numpy 2), resolves neither ``<include>`` nor ``model://`` nor
  ``relative_to`` poses, which is most of the work here.
* ``sdformat-mjcf``, ``sdfutils`` — converters built on the ones above.

So the reader is passo's own, on ``xml.etree`` (malformed XML is reported with its line and
column); ``lxml`` is not needed. Robots given as SDF models (links, joints, inertials) are not
read: a humanoid still comes as a URDF.
"""

from passo.world.sdf.paths import MODEL_PATH_VARIABLES, ModelPaths, is_sdf_source, resolve_uri
from passo.world.sdf.reader import (
    GEOMETRY_KINDS,
    SUPPORTED_VERSIONS,
    SdfGeometry,
    SdfModel,
    SdfScene,
    read_sdf,
)
from passo.world.sdf.sdf_world import load_sdf_world
from passo.world.sdf.writer import write_boxes_sdf

__all__ = [
    "GEOMETRY_KINDS",
    "MODEL_PATH_VARIABLES",
    "SUPPORTED_VERSIONS",
    "ModelPaths",
    "SdfGeometry",
    "SdfModel",
    "SdfScene",
    "is_sdf_source",
    "load_sdf_world",
    "read_sdf",
    "resolve_uri",
    "write_boxes_sdf",
]
