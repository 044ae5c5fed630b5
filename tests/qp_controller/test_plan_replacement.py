"""A plan replaced mid-walk (real PyBullet DIRECT, real ProxSuite, no ROS): walking flat10, a plan
that turns 0.3 rad is queued after step 3 and taken over at the next touchdown without a fall;
the footsteps after the switch are the new plan's."""

import re
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import pytest

from bench.disturbed_walk import run_disturbed
from bench.fault_injection import FaultInjectingSolver, FaultWindow
from ltl_locomotion.walk import flat_scenario
from qp_controller.exceptions import PlanError
from qp_controller.lip_plan import lip_walking_plan
from qp_controller.plan import FEET, Footstep, WalkingPlan
from qp_controller.robot_model import load_robot_model
from qp_controller.solve import ProxQpSolver
from qp_controller.walking_controller import ControllerConfig, WalkingController


# A LIP WalkingPlan that starts from where the robot stands: lip_walking_plan's layout moved
# rigidly (yaw, then a translation, mirrored for a right stance foot) onto ``stance``.
def lip_plan_from_stance(
    other: Footstep,
    stance: Footstep,
    step_lengths_m: Sequence[float],
    heading_changes_rad: Sequence[float],
    step_duration_s: float = 0.4,
    com_height_m: float = 0.70,
) -> WalkingPlan:
    """A flat-ground plan whose footsteps[0] is ``other``, footsteps[1] is ``stance`` (its
    heading is the start heading) and whose steps follow lip_walking_plan's layout from there.
    Touchdown times are those of lip_walking_plan (footsteps[1] at 0.5 s)."""
    if other.foot == stance.foot:
        raise PlanError(f"other.foot = stance.foot = '{stance.foot}'; "
                        "the two starting footsteps must be different feet")
    base = lip_walking_plan(step_lengths_m, heading_changes_rad, step_duration_s=step_duration_s,
                            com_height_m=com_height_m)
    mirror = 1.0 if stance.foot == FEET[0] else -1.0  # lip_walking_plan stands on the left foot first
    swap = {FEET[0]: FEET[1], FEET[1]: FEET[0]}
    c, s = np.cos(stance.heading_rad), np.sin(stance.heading_rad)
    rotation = np.array([[c, -s], [s, c]]) @ np.diag([1.0, mirror])
    anchor = np.asarray(base.footsteps[1].position_in_world[:2], dtype=float)
    offset = np.asarray(stance.position_in_world[:2], dtype=float) - rotation @ anchor
    dz = float(stance.position_in_world[2] - base.footsteps[1].position_in_world[2])

    def moved(step: Footstep) -> Footstep:
        xy = rotation @ np.asarray(step.position_in_world[:2], dtype=float) + offset
        foot = step.foot if mirror > 0 else swap[step.foot]
        heading = stance.heading_rad + mirror * step.heading_rad
        return Footstep(foot, np.array([xy[0], xy[1], step.position_in_world[2] + dz]), heading, step.touchdown_time_s)

    footsteps = [Footstep(other.foot, np.asarray(other.position_in_world, dtype=float), other.heading_rad, 0.0)]
    footsteps += [moved(step) for step in base.footsteps[1:]]
    samples = np.array(base.com_samples_in_world, dtype=float)
    samples[:, 1:3] = samples[:, 1:3] @ rotation.T + offset
    samples[:, 4:6] = samples[:, 4:6] @ rotation.T
    samples[:, 3] += dz
    return replace(base, footsteps=tuple(footsteps), com_samples_in_world=samples, terrain_height_m=None)


@pytest.mark.parametrize("double_support_s", [0.0, 0.05])
def test_plan_queued_at_step_3_is_walked_from_the_next_touchdown(double_support_s):
    old = flat_scenario().plan
    # Queued after 3 steps (footsteps 2-4 down, the left foot swinging to footsteps[5]): the new
    # plan starts standing on footsteps[5] and turns 0.3 rad on its second step.
    new = lip_plan_from_stance(old.footsteps[4], old.footsteps[5], [0.3, 0.3, 0.3, 0.15], [0.0, 0.3, 0.0, 0.0])
    controller = WalkingController(load_robot_model(), ControllerConfig(step_double_support_s=double_support_s))
    boundaries = []
    # Per tick after the switch touchdown: (time, phase, boundary ahead is None, switches so far).
    around_switch = []
    refusals = []  # replace_plan while the switch is under way

    def on_tick(ctrl, observation, diagnostics):
        if ctrl.pending_plan is None and not ctrl.switches and ctrl.steps_completed == 3:
            boundaries.append(ctrl.step_boundary_ahead(observation.time_s))
            ctrl.replace_plan(new)
        if ctrl.touchdown_count == 4 and len(around_switch) < 100:
            around_switch.append((observation.time_s, diagnostics.phase,
                                  ctrl.step_boundary_ahead(observation.time_s) is None, len(ctrl.switches)))
            if diagnostics.phase == "double_support" and not refusals:
                with pytest.raises(PlanError) as refused:
                    ctrl.replace_plan(new)
                refusals.append(str(refused.value))

    result = run_disturbed(controller=controller, end_time_s=4.0, on_tick=on_tick)
    assert not result.fell, result.fall_detail
    assert result.safe_ticks_walking == 0
    assert len(controller.switches) == 1
    switch = controller.switches[0]
    # Switched at touchdown 4; with a double support the old plan holds it (no boundary predicted
    # meanwhile, another replace_plan refused) and the new plan lifts off when it ends.
    holding = [tick for tick in around_switch if tick[1] == "double_support"]
    assert len(holding) == round(double_support_s / 1e-3) or len(holding) == round(double_support_s / 1e-3) - 1
    assert all(tick[2] and tick[3] == 0 for tick in holding)
    walking = [tick for tick in around_switch if tick[3] == 1]
    assert walking and walking[0][1].startswith("single_support")
    assert walking[0][0] - switch.time_s == pytest.approx(double_support_s + 1e-3, abs=1.5e-3)
    assert len(refusals) == (1 if double_support_s > 0.0 else 0)
    for refusal in refusals:
        assert re.fullmatch(r"replace_plan\(\) while the switch at the touchdown of t = \d+\.\d{3} s is under way "
                            r"\(its double support of step_double_support_s = 0\.05 s\); plan from a step "
                            r"boundary of the new plan \(step_boundary_ahead after its lift-off\)", refusal), refusal
    assert switch.old_plan_steps_completed == 4  # at the very next touchdown
    # The boundary predicted when the plan was queued is the touchdown it switched at.
    boundary = boundaries[0]
    assert boundary.touchdown_index == switch.first_new_touchdown_index == 4
    assert boundary.foot == new.footsteps[1].foot == FEET[0]
    assert abs(boundary.time_s - switch.time_s) < 0.1, (boundary.time_s, switch.time_s)
    landed_at_switch = controller.touchdown_positions_in_world[switch.first_new_touchdown_index - 1]
    # The swing target when queued vs where the foot landed (0.055 m with the double support, which
    # lands flat10's steps a little shorter).
    assert np.linalg.norm(boundary.position_in_world[:2] - landed_at_switch[:2]) < 0.05 + double_support_s / 5.0
    stance_offset_m = np.linalg.norm(landed_at_switch - new.footsteps[1].position_in_world)
    assert switch.stance_offset_m == pytest.approx(stance_offset_m)
    assert controller.steps_completed == new.step_count
    landed = controller.touchdown_positions_in_world[switch.first_new_touchdown_index:]
    planned_new = [f.position_in_world for f in new.footsteps[2:]]
    planned_old = [f.position_in_world for f in old.footsteps[6:]]
    errors_new = [float(np.linalg.norm(a - b)) for a, b in zip(landed, planned_new)]
    errors_old = [float(np.linalg.norm(a - b)) for a, b in zip(landed, planned_old)]
    assert len(errors_new) == new.step_count
    assert max(errors_new) < 0.1, errors_new
    assert errors_old[-1] > 0.2, errors_old  # the turn took the feet off the old straight line


def test_replacement_plan_must_start_on_two_different_feet():
    step = Footstep(FEET[0], np.zeros(3), 0.0, 0.0)
    with pytest.raises(PlanError, match="other.foot = stance.foot = 'left_foot'"):
        lip_plan_from_stance(step, step, [0.3], [0.0])


def test_lip_plan_from_right_stance_is_mirrored_onto_the_given_feet():
    other = Footstep(FEET[0], np.array([1.0, 2.2, 0.01]), 0.5, 0.0)
    stance = Footstep(FEET[1], np.array([1.2, 2.0, 0.01]), 0.5, 0.0)
    plan = lip_plan_from_stance(other, stance, [0.3, 0.3], [0.0, 0.0])
    assert [f.foot for f in plan.footsteps] == [FEET[0], FEET[1], FEET[0], FEET[1]]
    np.testing.assert_allclose(plan.footsteps[1].position_in_world, stance.position_in_world, atol=1e-12)
    step = plan.footsteps[2].position_in_world[:2] - stance.position_in_world[:2]
    # The left foot lands 0.3 m ahead along the heading and 0.2 m to the left of the right foot.
    heading = np.array([np.cos(0.5), np.sin(0.5)])
    left = np.array([-np.sin(0.5), np.cos(0.5)])
    np.testing.assert_allclose([step @ heading, step @ left], [0.3, 0.2], atol=1e-9)


class _Standing:
    """The two fields reset() reads from an observation (no simulator needed for the bookkeeping)."""

    time_s = 1.0
    com_position_in_world = np.array([0.0, 0.0, 0.66])


def _controller_on(plan):
    controller = WalkingController(load_robot_model())
    controller.reset(plan, _Standing())
    return controller


def test_step_boundaries_ahead_follow_the_plan_from_the_stop_state():
    plan = flat_scenario().plan
    controller = _controller_on(plan)
    start_s = _Standing.time_s + controller.config.stop_ticks * controller.config.time_step_s
    first = controller.step_boundary_ahead(_Standing.time_s)
    assert first.touchdown_index == 1 and first.foot == plan.footsteps[2].foot
    assert first.time_s == pytest.approx(start_s + plan.footsteps[2].touchdown_time_s)
    np.testing.assert_allclose(first.position_in_world, plan.footsteps[2].position_in_world)
    np.testing.assert_allclose(first.other_position_in_world, plan.footsteps[1].position_in_world)
    # A lead past the first touchdown gives the next one, standing beside the first one's foothold.
    first_s, second_s = plan.footsteps[2].touchdown_time_s, plan.footsteps[3].touchdown_time_s
    lead_s = first_s + 0.5 * (second_s - first_s)
    second = controller.step_boundary_ahead(start_s, lead_s)
    assert second.touchdown_index == 2 and second.foot == plan.footsteps[3].foot
    np.testing.assert_allclose(second.other_position_in_world, plan.footsteps[2].position_in_world)
    assert second.heading_rad == plan.footsteps[3].heading_rad
    assert second.com_height_m == plan.com_height_m
    assert 0.0 < second.com_speed_mps < 1.0, second.com_speed_mps
    # No boundary past the balance steps' last touchdown after which the walk goes on.
    assert controller.step_boundary_ahead(start_s, 1e3) is None


def test_step_boundary_needs_a_plan_and_a_walking_controller():
    controller = WalkingController(load_robot_model())
    assert controller.step_boundary_ahead(0.0) is None
    assert controller.touchdown_count == 0
    controller.reset(flat_scenario().plan, _Standing())
    controller.mark_fallen()
    assert controller.step_boundary_ahead(0.0) is None


def test_replace_plan_before_reset_is_refused():
    with pytest.raises(PlanError, match=r"replace_plan\(\) before reset\(\); give the first plan to reset\(\)"):
        WalkingController(load_robot_model()).replace_plan(flat_scenario().plan)


def test_replace_plan_at_a_touchdown_checks_the_touchdown():
    plan = flat_scenario().plan
    controller = _controller_on(plan)
    new = lip_plan_from_stance(plan.footsteps[2], plan.footsteps[3], [0.3, 0.3], [0.0, 0.0])
    with pytest.raises(PlanError, match="touchdown_index = 0 has passed"):
        controller.replace_plan(new, touchdown_index=0)
    with pytest.raises(PlanError, match=rf"touchdown 1 is of {plan.footsteps[2].foot} but the new plan stands on "
                                        rf"footsteps\[1\].foot = '{plan.footsteps[3].foot}'"):
        controller.replace_plan(new, touchdown_index=1)
    with pytest.raises(PlanError, match="touchdown_index = 1000 is past the last step"):
        controller.replace_plan(new, touchdown_index=1000)
    assert controller.pending_plan is None
    controller.replace_plan(new, touchdown_index=2)
    assert controller.pending_plan is new


def test_a_solver_passed_to_the_controller_is_the_one_it_solves_with():
    config = ControllerConfig()
    solver = FaultInjectingSolver(ProxQpSolver(config.solver), FaultWindow("nan", first_call=5, call_count=3))
    controller = WalkingController(load_robot_model(), config, solver=solver)
    result = run_disturbed(controller=controller, end_time_s=0.1)
    # One solve per tick after the stop state (about 0.1 s of ticks).
    assert 80 <= solver.calls <= 100, solver.calls
    assert solver.statuses[5:8] == ["not_finite_problem"] * 3, solver.statuses[:10]
    assert solver.statuses[:5] == ["solved"] * 5 and solver.statuses[8] == "solved", solver.statuses[:10]
    assert result.status_counts.get("not_finite_problem") == 3, result.status_counts


def test_the_touchdown_after_the_next_is_predicted_by_the_step_to_step_law():
    # flat10, real PyBullet: 0.10-0.15 s before each touchdown, the boundary one touchdown later.
    scenario = flat_scenario()
    controller = WalkingController(load_robot_model())
    predicted = {}

    def on_tick(ctrl, observation, diagnostics):
        next_one = ctrl.step_boundary_ahead(observation.time_s)
        if next_one is None or not diagnostics.phase.startswith("single_support"):
            return
        if 0.1 < next_one.time_s - observation.time_s < 0.15 and next_one.touchdown_index + 1 not in predicted:
            after = ctrl.step_boundary_ahead(observation.time_s, next_one.time_s - observation.time_s + 1e-3)
            if after is not None:
                assert after.touchdown_index == next_one.touchdown_index + 1
                np.testing.assert_allclose(after.other_position_in_world, next_one.position_in_world)
                predicted[after.touchdown_index] = after.position_in_world.copy()

    result = run_disturbed(scenario, controller=controller, on_tick=on_tick)
    assert not result.fell, result.fall_detail
    landed = controller.touchdown_positions_in_world
    plan_steps = scenario.plan.footsteps
    indices = [i for i in predicted if i + 1 < len(plan_steps) and i <= len(landed)]
    assert len(indices) >= 7, sorted(predicted)
    errors = [float(np.linalg.norm(predicted[i][:2] - landed[i - 1][:2])) for i in indices]
    nominal = [float(np.linalg.norm(plan_steps[i + 1].position_in_world[:2] - landed[i - 1][:2])) for i in indices]
    # Measured: 0.020-0.039 m against 0.023-0.056 m for the plan's own footholds.
    assert max(errors) < 0.05, errors
    assert np.mean(errors) < np.mean(nominal), (errors, nominal)
