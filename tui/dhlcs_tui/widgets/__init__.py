"""The panels of dhlcs-tui, one module each."""

from .hierarchy_panel import HierarchyPanel
from .performance_plot import PerformancePlot
from .rule_table import RuleTable
from .status_bar import StatusBar
from .world_view import WorldView

__all__ = ["HierarchyPanel", "PerformancePlot", "RuleTable", "StatusBar", "WorldView"]
