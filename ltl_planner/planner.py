"""plan(): Problem 1 of the paper solved as a deterministic shortest path with A* (Sec. V).

    from ltl_planner.environment import Environment
    from ltl_planner.planner import plan
    result = plan(Environment.from_yaml("config/environments/env1.yaml"),
                  "F blue & F red & F G yellow & G !obs", scenario="scn1")
"""

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ltl_planner.automaton import proposition_polarities, translate
from ltl_planner.config_files import resolve
from ltl_planner.environment import Environment
from ltl_planner.environment.foothold_model import FootholdModel
from ltl_planner.environment.footholds import Contact, start_admissible
from ltl_planner.environment.region_margins import with_task_region_margins
from ltl_planner.exceptions import PlannerUsageError, UnknownPropositionError
from ltl_planner.plan_outcome import LEFT, RIGHT
from ltl_planner.primitives.library import PrimitiveLibrary
from ltl_planner.primitives.primitive import to_world
from ltl_planner.rules import KeyframeRules
from ltl_planner.search.astar import astar
from ltl_planner.search.compiled import CompiledSearch, load_core
from ltl_planner.search.heuristic import GridHeuristic
from ltl_planner.search.lattice import Lattice
from ltl_planner.search.successors import AutomatonRunner, SearchNode, SuccessorGenerator
from ltl_planner.search.turn_bound import TurnBound

HEURISTICS = ("none", "nearest", "levelset_euclidean", "product", "levelset_distance", "levelset")
# "compiled": search/_astar_core.c; "python": astar.py + successors.py. Same expansions, same plans.
ENGINES = ("compiled", "python")
# Duplicate detection with the robot's footholds: their admissible set is a few centimetres wide at
# stairs (footholds.py), so which state of a cell is expanded first decides feasibility more often
# than with the paper's contact point; 0.2 m cells find env1 phi1/phi2 and env2 phi1, 0.25 m do not
# (docs/planner.md).
ROBOT_LATTICE = Lattice(position_m=0.2)
# With the robot's foothold model, regions the task only avoids grow by this and regions it only
# seeks shrink by it (region_margins.py): the walked CoM sways and cuts corners by several cm [m].
ROBOT_REGION_MARGIN_M = 0.15
# Eq. (18): R = diag(3.33, 0) on u = (delta psi, l), G = 0 on v.
R_MATRIX = np.diag([3.33, 0.0])
G_MATRIX = np.zeros((3, 3))
# Heuristics that add the turning lower bound (search/turn_bound.py) to their distance bound;
# "levelset_distance" is the same distance bound (max of product and level-set) without it.
_WITH_TURN = ("levelset",)


@dataclass(frozen=True)
class PlannedStepInfo:
    """Step k of a plan: stance foot p_k and the primitive that moves the CoM to above p_{k+1}.

    Attributes:
        index: k.
        foot: LEFT (0) or RIGHT (1) stance foot; p_0 is the LEFT foot and they alternate.
        start_time_s, switch_time_s, end_time_s: t_k, zeta_k, t_{k+1} from the plan's start [s].
        keyframe: theta_k (Keyframe).
        automaton_state: q(t_k).
        cost: the step's term of eq. (4).
    """

    index: int
    foot: int
    start_time_s: float
    switch_time_s: float
    end_time_s: float
    keyframe: object
    automaton_state: int
    cost: float


@dataclass
class PlanResult:
    """The answer of plan(); see the attribute list in docs/planner.md.

    footsteps: [(x, y, z, heading)] of p_0..p_K in world [m, rad]. com: (N, 7) rows
    (t, x, y, z, vx, vy, vz) in world, one every sample_period_s from each step's start plus each
    step's end. automaton_states: q(t_0)..q(t_K). com_automaton_states: q after each com sample.
    """

    status: str
    cost: float = math.inf
    expanded_nodes: int = 0
    generated_nodes: int = 0
    planning_time_s: float = 0.0
    heuristic_time_s: float = 0.0
    footsteps: list = field(default_factory=list)
    com: np.ndarray = field(default_factory=lambda: np.zeros((0, 7)))
    com_acceleration: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    com_step_index: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    com_automaton_states: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    automaton_states: list = field(default_factory=list)
    steps: list = field(default_factory=list)
    reason: str = ""
    formula: str = ""
    scenario: str = ""
    heuristic: str = ""
    sample_period_s: float = 0.0
    dfa: object = None

    @property
    def num_steps(self) -> int:
        return max(0, len(self.footsteps) - 1)


@dataclass
class PlanningProblem:
    """Everything plan() builds before searching; reusable across searches of one task."""

    env: object
    dfa: object
    rules: object
    runner: AutomatonRunner
    generator: SuccessorGenerator
    grid: GridHeuristic
    library: PrimitiveLibrary
    sample_period_s: float
    build_time_s: float
    turn: TurnBound = None


def _translate(formula):
    return translate(formula) if isinstance(formula, str) else formula


def build_problem(env, formula, scenario="scn1", sample_period_s: float = 0.02,
                  heuristic_cell_m: float = 0.2, footholds: FootholdModel = None) -> PlanningProblem:
    """Translate the task, load the rules and precompute the heuristic grid (timed).

    ``footholds``: the robot's FootholdModel (successors check both feet, footholds.py); None: the
    paper's contact-point check (Table I)."""
    started = time.perf_counter()
    if isinstance(env, (str,)) or hasattr(env, "__fspath__"):
        env = Environment.from_yaml(resolve(env, "environments"))
    dfa = _translate(formula)
    unknown = set(dfa.propositions) - set(env.propositions)
    if unknown:
        raise UnknownPropositionError(unknown, env.propositions, env.name)
    if footholds is not None:
        # The walking robot's CoM is not the planner's c(t): plan clear of the regions the task
        # avoids and well inside those it seeks (region_margins.py).
        env = with_task_region_margins(env, proposition_polarities(dfa.formula), ROBOT_REGION_MARGIN_M)
    rules = scenario if isinstance(scenario, KeyframeRules) else KeyframeRules.from_yaml(
        resolve(scenario, "keyframe_rules"))
    # eq. (6) names are always known; a flat world simply never makes st, ll or ul true.
    rules.check_actions(env.terrain.action_names | {"st", "ll", "gd", "ul"})
    library = PrimitiveLibrary(sample_period_s)
    runner = AutomatonRunner(dfa)
    generator = SuccessorGenerator(env, rules, library, runner, dfa.propositions, R_MATRIX, G_MATRIX, footholds)
    # Largest distance between two CoM samples: fastest apex/switch speed times dt (orbits peak at zeta).
    vmax = _max_speed(env)
    grid = GridHeuristic(env, dfa, runner.table, heuristic_cell_m, vmax * sample_period_s)
    turn = TurnBound(env, dfa, runner.table, _turn_cost_per_rad(env))
    return PlanningProblem(env, dfa, rules, runner, generator, grid, library, sample_period_s,
                           time.perf_counter() - started, turn)


def _turn_cost_per_rad(env) -> float:
    # R_00 dpsi^2 >= R_00 dpsi_min |dpsi| for every allowed non-zero dpsi (turn_bound.py).
    nonzero = [abs(d) for d in env.keyframe_values.heading_change_rad if abs(d) > 0.0]
    return float(R_MATRIX[0, 0]) * min(nonzero) if nonzero else 0.0


def _max_speed(env) -> float:
    kv = env.keyframe_values
    v = max(max(kv.apex_velocity_mps), env.start.com_velocity_mps)
    z = min(min(kv.apex_height_m), env.start.com_height_m)
    length = max(kv.step_length_m)
    # At the switch x_dot^2 = v0^2 + w1^2 x_s^2 <= v^2 + (g / z) l^2.
    return math.sqrt(v * v + 9.81 / z * length * length)


def plan(env, formula, scenario="scn1", heuristic: str = "levelset", timeout_s: float = 30.0,
         should_stop=None, max_expansions=None, duplicate_detection: bool = True,
         lattice: Lattice = None, sample_period_s: float = 0.02, heuristic_cell_m: float = 0.2,
         problem: PlanningProblem = None, engine: str = "compiled", footholds: FootholdModel = None) -> PlanResult:
    """Plan footsteps and a CoM trajectory that satisfy the LTL ``formula`` (Problem 1, eq. 4).

    Args:
        env: Environment, or a name/path of an environment file.
        formula: LTL text (docs/automaton.md) or a translated Dfa.
        scenario: "scn1", "scn2", a rule file path or KeyframeRules (Sec. III-C).
        heuristic: one of HEURISTICS; "none" is uniform-cost search on the same graph.
        timeout_s: wall-clock limit of the search [s]; status "timeout" when hit.
        should_stop: optional callable polled during the search; True cancels (status "cancelled").
        max_expansions: node budget; status "timeout" with a budget reason when exhausted.
        duplicate_detection: prune states that share a lattice cell (search/lattice.py).
        lattice: cell sizes of the duplicate detection (default Lattice(), 0.25 m / 0.3 rad; with
            ``footholds`` ROBOT_LATTICE, 0.2 m / 0.3 rad).
        sample_period_s: Delta t of Alg. 1 line 5 [s].
        heuristic_cell_m: grid cell of the heuristics and of the feasibility pre-check [m].
        problem: a PlanningProblem from build_problem() to reuse (its build time is then not counted).
        engine: "compiled" (default; search/_astar_core.c, built by `make setup`) or "python" (the
            reference engine, astar.py). Both expand the same nodes and return the same plan.
        footholds: the robot's FootholdModel (ltl_planner.environment.footholds): every successor's
            left and right footholds, lateral separation and swing paths are checked (docs/planner.md);
            None (default) keeps the paper's contact-point check, as Table I. Ignored with ``problem``
            (the problem's own model is used).

    Raises:
        UnknownPropositionError: the formula names a proposition the environment lacks.
        LtlSyntaxError (ltl_planner.automaton): the formula does not parse.
        KeyframeRuleError: no rule or conflicting rules at a visited state.
    """
    if heuristic not in HEURISTICS:
        raise PlannerUsageError(f"unknown heuristic {heuristic!r}; expected one of {', '.join(HEURISTICS)}")
    if engine not in ENGINES:
        raise PlannerUsageError(f"unknown engine {engine!r}; expected one of {', '.join(ENGINES)}")
    if engine == "compiled":
        load_core()  # a missing build is an error before any work, with the fix in its message
    started = time.perf_counter()
    if problem is None:
        problem = build_problem(env, formula, scenario, sample_period_s, heuristic_cell_m, footholds)
    env, dfa, runner, grid = problem.env, problem.dfa, problem.runner, problem.grid
    text = formula if isinstance(formula, str) else getattr(dfa, "formula", "")
    scenario_name = problem.rules.name
    result = PlanResult(status="infeasible", formula=text, scenario=scenario_name, heuristic=heuristic,
                        sample_period_s=problem.sample_period_s, dfa=dfa,
                        heuristic_time_s=problem.build_time_s)
    start = _start_node(env, runner, problem.generator)
    model = problem.generator.footholds
    start_feet = None if model is None or start is None else start_admissible(
        env, Contact(start.x, start.y, start.z, start.heading), model)
    if start is None:
        result.reason = "the start position's labels already drive the automaton into a sink state"
    elif start_feet is not None and not start_feet.ok:
        result.reason = f"the start's feet are not admissible: {start_feet.reason}"
    elif not grid.reachable(start.q, start.x, start.y):
        result.reason = _infeasibility_reason(env, dfa)
    else:
        turn = problem.turn if heuristic in _WITH_TURN else None
        remaining = None if timeout_s is None else max(timeout_s - (time.perf_counter() - started), 0.0)
        default_lattice = Lattice() if model is None else ROBOT_LATTICE
        lattice = (lattice or default_lattice) if duplicate_detection else None
        if engine == "compiled":
            search = CompiledSearch(problem, heuristic, turn is not None, lattice)
            outcome = search.run(start, timeout_s=remaining, max_expansions=max_expansions, should_stop=should_stop)
        else:
            grid_value = grid.lookup(heuristic)

            def h(node):
                value = grid_value(node.q, node.x, node.y)
                if turn is not None and value != math.inf:
                    value += turn.chain_value(node.q, node.x, node.y, node.heading)
                return value

            outcome = astar(start, problem.generator, h, lattice=lattice, timeout_s=remaining,
                            max_expansions=max_expansions, should_stop=should_stop)
        result.expanded_nodes = outcome.expanded_nodes
        result.generated_nodes = outcome.generated_nodes
        result.reason = outcome.reason
        if outcome.status == "succeeded":
            _fill_plan(result, outcome.goal, problem)
        else:
            result.status = {"budget": "timeout"}.get(outcome.status, outcome.status)
    result.planning_time_s = time.perf_counter() - started
    return result


def _start_node(env, runner, generator):
    x, y = env.start.position_xy
    z = float(env.height_at(x, y))
    q = runner.run(runner.initial, generator.label_masks(np.array([x]), np.array([y])))
    if q < 0:
        return None
    return SearchNode(q, x, y, z, env.start.heading_rad, env.start.com_velocity_mps, env.start.com_height_m, 0.0)


def _infeasibility_reason(env, dfa) -> str:
    missing = [p for p in dfa.propositions if not env.regions_of(p)]
    text = ("no accepting automaton state is reachable even in the grid relaxation of the environment "
            "(labels, obstacles, sinks)")
    if missing:
        text += f"; proposition(s) never true here (no region): {', '.join(missing)}"
    return text


def _fill_plan(result: PlanResult, goal, problem: PlanningProblem) -> None:
    chain = []
    node = goal
    while node is not None:
        chain.append(node)
        node = node.parent
    chain.reverse()
    env, runner = problem.env, problem.runner
    result.status = "succeeded"
    result.cost = goal.g
    result.footsteps = [(n.x, n.y, n.z, n.heading) for n in chain]
    result.automaton_states = [n.q for n in chain]
    start = chain[0]
    rows = [[0.0, start.x, start.y, start.z + start.z0, env.start.com_velocity_mps * math.cos(start.heading),
             env.start.com_velocity_mps * math.sin(start.heading), 0.0]]
    accelerations = [[0.0, 0.0, 0.0]]
    step_index = [0]
    t0 = 0.0
    steps = []
    for k, child in enumerate(chain[1:]):
        parent = chain[k]
        primitive = child.primitive
        x, xd, xdd, z, zd, zdd = primitive.state_at(primitive.sample_times_s, child.rise)
        x[-1] = primitive.keyframe.step_length_m
        px, py, pz = to_world(x, z, (parent.x, parent.y, parent.z), parent.heading)
        c, s = math.cos(parent.heading), math.sin(parent.heading)
        times = t0 + primitive.sample_times_s
        if k == 0:
            # c(t_0): the CoM state at the start of step 0 on its first plane.
            _, xd0, xdd0, z0, zd0, zdd0 = primitive.state_at(np.array([0.0]), child.rise)
            rows[0] = [0.0, start.x, start.y, start.z + z0[0], c * xd0[0], s * xd0[0], zd0[0]]
            accelerations[0] = [c * xdd0[0], s * xdd0[0], zdd0[0]]
        rows.extend(np.column_stack([times, px, py, pz, c * xd, s * xd, zd]).tolist())
        accelerations.extend(np.column_stack([c * xdd, s * xdd, zdd]).tolist())
        step_index.extend([k] * len(times))
        steps.append(PlannedStepInfo(k, LEFT if k % 2 == 0 else RIGHT, t0, t0 + primitive.switch.phase1_duration_s,
                                     t0 + primitive.duration_s, primitive.keyframe, parent.q, child.step_cost))
        t0 += primitive.duration_s
    result.com = np.array(rows)
    result.com_acceleration = np.array(accelerations)
    result.com_step_index = np.array(step_index, dtype=np.int64)
    masks = env.label_masks(result.com[:, 1], result.com[:, 2], problem.dfa.propositions)
    result.com_automaton_states = np.array(runner.trace(problem.dfa.initial, masks), dtype=np.int64)
    result.steps = steps
