"""PyBullet implementation of SimBackend: 1 ms fixed step, pure torque control, ground truth out.

Pitfalls handled here: the URDF inertias are used as written
(URDF_USE_INERTIA_FROM_FILE); the base inertial origin is zero in the URDF so PyBullet's base pose
is the base frame; joints are mapped by name because PyBullet also numbers fixed joints; the default
velocity motors are disabled (VELOCITY_CONTROL, force 0) and TORQUE_CONTROL is re-sent every step;
link damping is zero; the step is set once with setTimeStep and advanced explicitly.
"""

from pathlib import Path

import numpy as np
import pybullet
from pybullet_utils import bullet_client

from ltl_share.paths import ROBOT_URDF_PATH
from sim_bridge.backend import InitialState, SimBackend
from sim_bridge.contact_parameters import ContactParameters
from sim_bridge.exceptions import BackendClosedError, RobotModelError
from sim_bridge.leg_clearance import LinkTerrainDistance
from sim_bridge.observation import BaseState, FootContact, Observation
from sim_bridge.terrain import TerrainDescription

#: The URDF shared by PyBullet and Pinocchio.
DEFAULT_URDF_PATH = ROBOT_URDF_PATH
FOOT_LINK_NAMES = ("left_foot", "right_foot")
GRAVITY_M_S2 = 9.81


def _quat_to_rows(quat_xyzw: tuple[float, ...]) -> tuple[tuple[float, float, float], ...]:
    x, y, z, w = quat_xyzw
    return (
        (1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
        (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
        (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)),
    )


class PyBulletBackend(SimBackend):
    """Real PyBullet simulation. DIRECT (headless) by default; ``gui=True`` opens a viewer."""

    def __init__(
        self,
        terrain: TerrainDescription = TerrainDescription(),
        urdf_path: Path = DEFAULT_URDF_PATH,
        contact: ContactParameters = ContactParameters(),
        gui: bool = False,
        time_step_s: float = 1e-3,
    ) -> None:
        self.time_step_s = time_step_s
        self._contact = contact
        self._client = bullet_client.BulletClient(connection_mode=pybullet.GUI if gui else pybullet.DIRECT)
        self._gui = gui
        client = self._client
        client.setGravity(0.0, 0.0, -GRAVITY_M_S2)
        client.setTimeStep(time_step_s)
        client.setPhysicsEngineParameter(
            numSolverIterations=contact.solver_iterations, erp=contact.erp, contactERP=contact.contact_erp
        )
        self._terrain_ids = self._build_terrain(terrain)
        # Bodies with a collision shape a leg can touch: the boxes (levels, stairs, obstacles), not the
        # plane 0.5 m under every surface nor the visual-only regions.
        self._solid_terrain_ids = frozenset(self._terrain_ids[1:1 + len(terrain.boxes)])
        self._robot = client.loadURDF(
            str(urdf_path), [0.0, 0.0, 1.0], flags=pybullet.URDF_USE_INERTIA_FROM_FILE
        )
        self._urdf_path = str(urdf_path)
        self._joint_index: dict[str, int] = {}
        self._link_index: dict[str, int] = {}
        self._effort_limit: dict[str, float] = {}
        for index in range(client.getNumJoints(self._robot)):
            info = client.getJointInfo(self._robot, index)
            joint_name, joint_type, link_name = info[1].decode(), info[2], info[12].decode()
            self._link_index[link_name] = index
            if joint_type == pybullet.JOINT_REVOLUTE:
                self._joint_index[joint_name] = index
                self._effort_limit[joint_name] = float(info[10])
        for foot in FOOT_LINK_NAMES:
            if foot not in self._link_index:
                raise RobotModelError(self._urdf_path, foot, list(self._link_index))
        self._foot_index = {foot: self._link_index[foot] for foot in FOOT_LINK_NAMES}
        self._index_to_link = {index: name for name, index in self._link_index.items()}
        self._index_to_link[-1] = "base"
        self._joint_names = tuple(self._joint_index)
        self._joint_ids = [self._joint_index[name] for name in self._joint_names]
        self._link_ids = list(range(client.getNumJoints(self._robot)))
        self._link_masses = np.array([client.getDynamicsInfo(self._robot, i)[0] for i in self._link_ids])
        self._base_mass = client.getDynamicsInfo(self._robot, -1)[0]
        self._total_mass = self._base_mass + float(self._link_masses.sum())
        for link in [-1] + self._link_ids:
            client.changeDynamics(self._robot, link, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0)
        for foot_id in self._foot_index.values():
            client.changeDynamics(
                self._robot,
                foot_id,
                lateralFriction=contact.lateral_friction,
                spinningFriction=contact.spinning_friction,
                rollingFriction=contact.rolling_friction,
                restitution=contact.restitution,
            )
        self._disable_default_motors()
        self._tick = 0
        self._closed = False

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Actuated joint names in the URDF order."""
        return self._joint_names

    @property
    def effort_limits_nm(self) -> dict[str, float]:
        """Torque limit of each actuated joint, read from the URDF [N m]."""
        return dict(self._effort_limit)

    def _build_terrain(self, terrain: TerrainDescription) -> list[int]:
        client = self._client
        plane_shape = client.createCollisionShape(pybullet.GEOM_PLANE)
        ids = [client.createMultiBody(0.0, plane_shape, -1, [0.0, 0.0, terrain.ground_height_m])]
        for box in terrain.boxes:
            shape = client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=list(box.half_extents_m))
            visual = client.createVisualShape(
                pybullet.GEOM_BOX, halfExtents=list(box.half_extents_m), rgbaColor=[0.6, 0.6, 0.6, 1.0]
            )
            orientation = client.getQuaternionFromEuler([0.0, box.pitch_rad, box.yaw_rad])
            ids.append(client.createMultiBody(0.0, shape, visual, list(box.centre_in_world), orientation))
        for region in terrain.regions:
            # Visual only: no collision shape, so regions never touch the robot.
            visual = client.createVisualShape(
                pybullet.GEOM_BOX,
                halfExtents=[region.half_extents_m[0], region.half_extents_m[1], 0.001],
                rgbaColor=list(region.rgba),
            )
            ids.append(client.createMultiBody(0.0, -1, visual, list(region.centre_in_world)))
        for body in ids:
            client.changeDynamics(
                body,
                -1,
                lateralFriction=self._contact.lateral_friction,
                spinningFriction=self._contact.spinning_friction,
                rollingFriction=self._contact.rolling_friction,
                restitution=self._contact.restitution,
            )
        return ids

    def _disable_default_motors(self) -> None:
        self._client.setJointMotorControlArray(
            self._robot, self._joint_ids, pybullet.VELOCITY_CONTROL, forces=[0.0] * len(self._joint_ids)
        )

    def reset(self, initial_state: InitialState) -> Observation:
        """Place the robot at rest in ``initial_state``; see SimBackend.reset."""
        if self._closed:
            raise BackendClosedError()
        client = self._client
        orientation = client.getQuaternionFromEuler([0.0, 0.0, initial_state.base_yaw_rad])
        client.resetBasePositionAndOrientation(
            self._robot, list(initial_state.base_position_in_world), orientation
        )
        client.resetBaseVelocity(self._robot, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        for name, index in self._joint_index.items():
            client.resetJointState(self._robot, index, initial_state.joint_positions_rad.get(name, 0.0), 0.0)
        self._disable_default_motors()
        self._tick = 0
        return self._observe()

    def step(self, torques_by_joint_name_nm: dict[str, float]) -> Observation:
        """Apply clipped joint torques for one tick; see SimBackend.step."""
        if self._closed:
            raise BackendClosedError()
        torques = []
        for name in self._joint_names:
            limit = self._effort_limit[name]
            torques.append(min(max(float(torques_by_joint_name_nm.get(name, 0.0)), -limit), limit))
        self._client.setJointMotorControlArray(self._robot, self._joint_ids, pybullet.TORQUE_CONTROL, forces=torques)
        self._client.stepSimulation()
        self._tick += 1
        return self._observe()

    def apply_base_force_in_world(self, force_in_world_n: np.ndarray) -> None:
        """Test disturbance only (sim_bridge.disturbance, never used for stabilisation): an
        external force [N], world frame, on the base origin (= the base's centre of mass) during
        the next step() only; PyBullet clears external forces after every stepSimulation."""
        if self._closed:
            raise BackendClosedError()
        position, _ = self._client.getBasePositionAndOrientation(self._robot)
        self._client.applyExternalForce(
            self._robot, -1, [float(f) for f in force_in_world_n], list(position), pybullet.WORLD_FRAME
        )

    def closest_terrain_distances(self, link_names, max_distance_m: float) -> list[LinkTerrainDistance]:
        """For each robot link in ``link_names``, its closest point pair with the terrain boxes when
        within ``max_distance_m`` [m] (pybullet.getClosestPoints; links farther away are left out).
        Only boxes whose bounding box, grown by ``max_distance_m``, overlaps the link's are queried
        (a broadphase: one query per nearby box and link instead of one per box).

        Raises:
            RobotModelError: a name is not a link of the URDF.
            BackendClosedError: after close().
        """
        if self._closed:
            raise BackendClosedError()
        client_id = self._client._client
        robot = self._robot
        grow = float(max_distance_m)
        found = []
        for name in link_names:
            link = self._link_index.get(name)
            if link is None:
                raise RobotModelError(self._urdf_path, name, list(self._link_index))
            low, high = pybullet.getAABB(robot, link, physicsClientId=client_id)
            nearby = pybullet.getOverlappingObjects(
                [low[0] - grow, low[1] - grow, low[2] - grow], [high[0] + grow, high[1] + grow, high[2] + grow],
                physicsClientId=client_id,
            ) or ()
            best = None
            for body in {entry[0] for entry in nearby if entry[0] in self._solid_terrain_ids}:
                for point in pybullet.getClosestPoints(robot, body, grow, linkIndexA=link, physicsClientId=client_id):
                    if best is None or point[8] < best[8]:
                        best = point
            if best is not None:
                found.append(LinkTerrainDistance(float(best[8]), name, tuple(best[5]), tuple(best[6])))
        return found

    def close(self) -> None:
        """Disconnect from PyBullet."""
        if not self._closed:
            self._client.disconnect()
            self._closed = True

    def _observe(self) -> Observation:
        # Hot path (once per 1 ms tick): pybullet is called directly with the client id (the
        # BulletClient wrapper builds a functools.partial per call), and the 3-vectors of the
        # quaternion matrix and the contact forces are summed in plain floats; every value is
        # computed with the same IEEE operations in the same order as before, so observations are
        # bit-for-bit unchanged (tests/qp_controller/test_tick_observation.py).
        client_id = self._client._client
        robot = self._robot
        position, quat = pybullet.getBasePositionAndOrientation(robot, physicsClientId=client_id)
        linear, angular = pybullet.getBaseVelocity(robot, physicsClientId=client_id)
        (r0, r1, r2) = _quat_to_rows(quat)
        world_T_base = np.array(
            [[*r0, position[0]], [*r1, position[1]], [*r2, position[2]], [0.0, 0.0, 0.0, 1.0]]
        )
        joint_states = pybullet.getJointStates(robot, self._joint_ids, physicsClientId=client_id)
        names = self._joint_names
        positions = {name: state[0] for name, state in zip(names, joint_states)}
        velocities = {name: state[1] for name, state in zip(names, joint_states)}
        link_states = pybullet.getLinkStates(robot, self._link_ids, computeLinkVelocity=1, physicsClientId=client_id)
        link_com = np.array([state[0] for state in link_states])
        link_com_velocity = np.array([state[6] for state in link_states])
        com = (self._base_mass * np.array(position) + self._link_masses @ link_com) / self._total_mass
        com_velocity = (self._base_mass * np.array(linear) + self._link_masses @ link_com_velocity) / self._total_mass
        foot_index = self._foot_index
        forces = {foot: [0.0, 0.0, 0.0] for foot in foot_index}
        touching = {foot: False for foot in foot_index}
        non_foot: set[str] = set()
        foot_by_index = {index: foot for foot, index in foot_index.items()}
        for point in pybullet.getContactPoints(bodyA=robot, physicsClientId=client_id):
            if point[2] == robot:
                continue
            link = point[3]
            foot = foot_by_index.get(link)
            if foot is not None:
                touching[foot] = True
                # Force on the robot: normal along normalOnB (B -> A) plus the two friction terms.
                normal, normal_force = point[7], point[9]
                friction_1, friction_1_dir = point[10], point[11]
                friction_2, friction_2_dir = point[12], point[13]
                total = forces[foot]
                for axis in range(3):
                    total[axis] += (
                        normal_force * normal[axis] + friction_1 * friction_1_dir[axis]
                    ) + friction_2 * friction_2_dir[axis]
            else:
                non_foot.add(self._index_to_link[link])
        feet = {
            foot: FootContact(
                in_contact=touching[foot],
                force_in_world=np.array(forces[foot]),
                position_in_world=np.array(link_states[index][4]),
            )
            for foot, index in foot_index.items()
        }
        return Observation(
            time_s=self._tick * self.time_step_s,
            tick=self._tick,
            base=BaseState(world_T_base, np.array(linear), np.array(angular), quat),
            joint_positions_rad=positions,
            joint_velocities_rad_s=velocities,
            com_position_in_world=com,
            com_velocity_in_world=com_velocity,
            foot_contacts=feet,
            non_foot_contact_links=tuple(sorted(non_foot)),
        )
