"""Moved: the plan -> WalkingPlan conversion lives with the controller, in qp_controller.gait.conversion
(issue 12 item 4). These names stay importable from here for ltl_planner.planner_node
(start_contact_xy) and ltl_locomotion.report_plots (ConversionSettings), whose owners switch them.
"""

from qp_controller.gait.conversion import ConversionSettings, start_contact_xy

__all__ = ["ConversionSettings", "start_contact_xy"]
