"""Pictures and the HTML report of a walk (matplotlib PNGs, one self-contained ``report.html``)."""

from passo.report.html import write_report
from passo.report.plots import (
    plot_com_zmp_plane,
    plot_com_zmp_time,
    plot_joints,
    plot_stages,
    write_pictures,
)

__all__ = [
    "plot_com_zmp_plane",
    "plot_com_zmp_time",
    "plot_joints",
    "plot_stages",
    "write_pictures",
    "write_report",
]
