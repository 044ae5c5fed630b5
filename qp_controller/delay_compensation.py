"""The state a delayed command will act on: the measured state carried forward by the actuation delay.

With an actuation delay of d ticks (ltl_locomotion.lockstep: the command computed from tick k's
state is applied from tick k + d on), the torques of eq. (15) computed for the measured state
q_k, v_k would act on a state d ticks later. The controller therefore solves eq. (15) at the
state predicted for then: d semi-implicit Euler steps of the time step dt (the integrator PyBullet
steps with), with the joint accelerations the previous tick's QP chose for the torques now being
applied,

    v_{k+1} = v_k + dt * qdd_{k-1},    q_{k+1} = q_k (+) dt * v_{k+1}

((+) is pinocchio.integrate: the base pose moves on SE(3), the joints add). Without a previous
solution (the first tick, or after a safe command) the acceleration is taken as zero.
"""

import numpy as np
import pinocchio as pin

from qp_controller.model_terms import RobotState


def predicted_state(model: pin.Model, state: RobotState, accelerations: np.ndarray | None, time_step_s: float,
                    ticks: int) -> RobotState:
    """``state`` carried ``ticks`` time steps of ``time_step_s`` [s] forward at ``accelerations``
    (the generalised accelerations qdd [m/s^2, rad/s^2], None for zero); ``ticks`` = 0 returns it."""
    q, v = state.q, state.v
    for _ in range(ticks):
        if accelerations is not None:
            v = v + time_step_s * accelerations
        q = pin.integrate(model, q, time_step_s * v)
    return state if ticks == 0 else RobotState(q=q, v=v)
