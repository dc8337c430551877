"""The panels of dhlcs-tui, one module each."""

from .cycle_view import CycleView
from .event_line import EventLine
from .hierarchy_panel import HierarchyPanel
from .performance_plot import PerformancePlot
from .rule_table import RuleTable
from .status_bar import StatusBar
from .world_view import WorldView

__all__ = ["CycleView", "EventLine", "HierarchyPanel", "PerformancePlot", "RuleTable",
           "StatusBar", "WorldView"]
