"""The small simulator interface the controller runs against: reset, step, close."""

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from sim_bridge.observation import Observation


@dataclass(frozen=True)
class InitialState:
    """Robot state applied at reset (only at reset: nothing is teleported during a run).

    base_position_in_world [m], base_yaw_rad [rad], joint_positions_rad by joint name; all
    velocities are zero.
    """

    base_position_in_world: np.ndarray
    base_yaw_rad: float
    joint_positions_rad: dict[str, float]


class SimBackend(ABC):
    """A simulator that advances by fixed ticks under joint-torque commands only."""

    #: Fixed simulation step [s].
    time_step_s: float = 1e-3

    @abstractmethod
    def reset(self, initial_state: InitialState) -> Observation:
        """Place the robot at rest in ``initial_state`` and return the first observation."""

    @abstractmethod
    def step(self, torques_by_joint_name_nm: dict[str, float]) -> Observation:
        """Apply joint torques [N m] for one tick of ``time_step_s`` and return the observation.

        Joints absent from the dict get zero torque. Torques are clipped to the URDF effort limits.
        """

    @abstractmethod
    def close(self) -> None:
        """Release the simulator; the backend cannot be used afterwards."""

    def __enter__(self) -> "SimBackend":
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()
