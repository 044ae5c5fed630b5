"""A walking scenario of ``ltl_walk``: a terrain and the plan to walk on it (walk.py builds the
fixed ones, walk_env1.py the planner's)."""

from dataclasses import dataclass

from qp_controller.controller_config import ControllerConfig
from qp_controller.plan import WalkingPlan
from sim_bridge.terrain import TerrainDescription


@dataclass(frozen=True)
class Scenario:
    """A terrain and the plan to walk on it."""

    name: str
    terrain: TerrainDescription
    plan: WalkingPlan
    # Controller settings this scenario needs (None: ControllerConfig() defaults).
    config: ControllerConfig | None = None
