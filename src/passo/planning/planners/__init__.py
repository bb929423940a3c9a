"""Every planner, imported so that it registers under its OMPL name."""

from passo.planning.planners.est.est import EST
from passo.planning.planners.est.sbl import SBL
from passo.planning.planners.kpiece.bkpiece1 import BKPIECE1
from passo.planning.planners.kpiece.kpiece1 import KPIECE1
from passo.planning.planners.kpiece.lbkpiece1 import LBKPIECE1
from passo.planning.planners.prm.prm import PRM, PRMstar
from passo.planning.planners.rrt.lazy_rrt import LazyRRT
from passo.planning.planners.rrt.prrt import pRRT
from passo.planning.planners.rrt.rrt import RRT
from passo.planning.planners.rrt.rrt_connect import RRTConnect
from passo.planning.planners.rrt.rrt_star import RRTstar

#: DESIGN.md's order
ORDER = ("PRM", "RRT", "RRTConnect", "pRRT", "LazyRRT", "KPIECE1", "BKPIECE1", "LBKPIECE1",
         "EST", "SBL", "RRTstar", "PRMstar")

__all__ = [
         "BKPIECE1",
         "EST",
         "KPIECE1",
         "LBKPIECE1",
         "ORDER",
         "PRM",
         "RRT",
         "SBL",
         "LazyRRT",
         "PRMstar",
         "RRTConnect",
         "RRTstar",
         "pRRT",
]
