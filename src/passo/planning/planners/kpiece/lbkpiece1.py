"""LBKPIECE1: lazy bidirectional KPIECE (OMPL; Şucan & Kavraki, WAFR 2008).

As BKPIECE1, but a tree grows after checking only the new state; when the trees meet, the
unchecked edges of both root paths are checked from the roots outwards, 1, 2, 4, … edges per
batched call, and an invalid edge is removed with its subtree (and its cells' motions), as in
Bohlin & Kavraki's lazy PRM.
"""

from __future__ import annotations

from passo.planning.planner import register_planner
from passo.planning.planners.kpiece.bkpiece1 import BidirectionalKPIECE


@register_planner
class LBKPIECE1(BidirectionalKPIECE):
    """Lazy bidirectional KPIECE."""

    name = "LBKPIECE1"
    lazy = True
