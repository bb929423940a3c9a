"""The control planners, imported so that they register under their OMPL names."""

from passo.planning.control.planners.est import ControlEST
from passo.planning.control.planners.kpiece1 import ControlKPIECE1
from passo.planning.control.planners.pdst import PDST
from passo.planning.control.planners.rrt import ControlRRT
from passo.planning.control.planners.sst import SST

__all__ = ["PDST", "SST", "ControlEST", "ControlKPIECE1", "ControlRRT"]
