"""PyBulletBackend's fast observation read gives bit-for-bit the observation of a straightforward
read through the BulletClient wrapper with numpy 3-vectors (the code it replaced)."""

import numpy as np

from ltl_locomotion.walk import build_scenario
from qp_controller.robot_model import load_robot_model, standing_posture
from sim_bridge.observation import BaseState, FootContact, Observation
from sim_bridge.pybullet_backend import FOOT_LINK_NAMES, PyBulletBackend


def _reference_observe(backend: PyBulletBackend) -> Observation:
    client, robot = backend._client, backend._robot
    position, quat = client.getBasePositionAndOrientation(robot)
    linear, angular = client.getBaseVelocity(robot)
    x, y, z, w = quat
    world_T_base = np.eye(4)
    world_T_base[:3, :3] = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    world_T_base[:3, 3] = position
    joint_states = client.getJointStates(robot, backend._joint_ids)
    link_states = client.getLinkStates(robot, backend._link_ids, computeLinkVelocity=1)
    link_com = np.array([state[0] for state in link_states])
    link_com_velocity = np.array([state[6] for state in link_states])
    total = backend._total_mass
    forces = {foot: np.zeros(3) for foot in FOOT_LINK_NAMES}
    touching = {foot: False for foot in FOOT_LINK_NAMES}
    non_foot = set()
    foot_by_index = {index: foot for foot, index in backend._foot_index.items()}
    for point in client.getContactPoints(bodyA=robot):
        if point[2] == robot:
            continue
        if point[3] in foot_by_index:
            foot = foot_by_index[point[3]]
            touching[foot] = True
            forces[foot] += (point[9] * np.array(point[7]) + point[10] * np.array(point[11])
                             + point[12] * np.array(point[13]))
        else:
            non_foot.add(backend._index_to_link[point[3]])
    return Observation(
        time_s=backend._tick * backend.time_step_s,
        tick=backend._tick,
        base=BaseState(world_T_base, np.array(linear), np.array(angular), quat),
        joint_positions_rad={n: s[0] for n, s in zip(backend.joint_names, joint_states)},
        joint_velocities_rad_s={n: s[1] for n, s in zip(backend.joint_names, joint_states)},
        com_position_in_world=(backend._base_mass * np.array(position) + backend._link_masses @ link_com) / total,
        com_velocity_in_world=(backend._base_mass * np.array(linear)
                               + backend._link_masses @ link_com_velocity) / total,
        foot_contacts={
            foot: FootContact(touching[foot], forces[foot], np.array(link_states[index][4]))
            for foot, index in backend._foot_index.items()
        },
        non_foot_contact_links=tuple(sorted(non_foot)),
    )


def _assert_identical(fast, reference, path="observation"):
    if isinstance(reference, dict):
        assert fast.keys() == reference.keys(), path
        for key in reference:
            _assert_identical(fast[key], reference[key], f"{path}[{key}]")
    elif hasattr(reference, "__dataclass_fields__"):
        for name in reference.__dataclass_fields__:
            _assert_identical(getattr(fast, name), getattr(reference, name), f"{path}.{name}")
    elif isinstance(reference, np.ndarray):
        assert fast.dtype == reference.dtype and fast.shape == reference.shape, path
        assert np.array_equal(fast, reference), f"{path}: {fast} != {reference}"
    else:
        assert type(fast) is type(reference) and fast == reference, f"{path}: {fast!r} != {reference!r}"


def test_fast_observation_is_bit_identical_with_foot_and_body_contacts():
    robot = load_robot_model()
    scenario = build_scenario("stairs4")
    rng = np.random.default_rng(0)
    foot_ticks = body_ticks = 0
    with PyBulletBackend(scenario.terrain) as backend:
        observation = backend.reset(standing_posture(robot, scenario.plan))
        _assert_identical(observation, _reference_observe(backend))
        # Random torques: the robot stands on its feet, then falls onto other links.
        for _ in range(400):
            observation = backend.step({name: float(rng.normal(scale=20.0)) for name in backend.joint_names})
            _assert_identical(observation, _reference_observe(backend))
            foot_ticks += any(contact.in_contact for contact in observation.foot_contacts.values())
            body_ticks += bool(observation.non_foot_contact_links)
    # Both contact branches were exercised.
    assert foot_ticks > 0 and body_ticks > 0
