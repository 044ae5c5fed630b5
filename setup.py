"""ament_python package ltl_locomotion: the planner, controller and simulator nodes and tools.

Installed two ways, from the same file:
- ``make setup`` runs ``pip install --no-deps -e .`` into ``.venv`` (PyPI wheels, no ROS install);
- a full ROS 2 Jazzy install can ``colcon build`` the workspace; msg_defs/ is then the
  separate ament_cmake package ``ltl_locomotion_msgs``.
"""

import os

from setuptools import Extension, find_packages, setup

PACKAGE_NAME = "ltl_locomotion"


def _config_data_files():
    """Install config/ under share/ltl_locomotion/config, keeping its sub-folders."""
    entries = []
    for directory, _, files in os.walk("config"):
        if files:
            entries.append(
                (os.path.join("share", PACKAGE_NAME, directory), [os.path.join(directory, f) for f in files])
            )
    return entries


# The planner's compiled A* (ltl_planner/search/_astar_core.c; why: docs/planner.md). No FMA
# contraction, so that it computes every float exactly as the Python engine does.
ASTAR_CORE = Extension(
    "ltl_planner.search._astar_core",
    sources=["ltl_planner/search/_astar_core.c"],
    extra_compile_args=["-O2", "-ffp-contract=off", "-std=c11", "-D_GNU_SOURCE"],
)

setup(
    name=PACKAGE_NAME,
    version="0.1.0",
    # bench/ too: three benchmarks are console scripts, which must point into an installed package.
    packages=find_packages(
        include=["ltl_planner*", "qp_controller*", "sim_bridge*", "ltl_locomotion*", "ltl_share*", "bench", "bench.*"]
    ),
    data_files=[
        ("share/ament_index/resource_index/packages", [os.path.join("resource", PACKAGE_NAME)]),
        (os.path.join("share", PACKAGE_NAME), ["package.xml"]),
        *_config_data_files(),
    ],
    ext_modules=[ASTAR_CORE],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="ltl_locomotion maintainers",
    maintainer_email="maintainers@ltl-locomotion.dev",
    description="LTL-guided locomotion planning and whole-body QP control for a point-footed biped.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            # ROS 2 nodes
            "planner_node = ltl_planner.planner_node:main",
            "task_monitor = ltl_planner.task_monitor_node:main",
            "controller_node = qp_controller.controller_node:main",
            "sim_node = sim_bridge.sim_node:main",
            "ltl_record = ltl_locomotion.bag.record:main",
            "ltl_foxglove_bridge = ltl_locomotion.bag.foxglove_bridge:main",
            # tools
            "ltl_launch = ltl_locomotion.launch:main",
            "ltl_replay = ltl_locomotion.bag.replay:main",
            "ltl_report = ltl_locomotion.report:main",
            "ltl_send_task = ltl_locomotion.send_task:main",
            "ltl_walk = ltl_locomotion.walk:main",
            "ltl_walk_bench = ltl_locomotion.walk_bench:main",
            "ltl_automaton = ltl_planner.automaton.__main__:main",
            "ltl_plan_bench = ltl_planner.bench:main",
            "ltl_plan_plot = ltl_planner.plot:main",
            "ltl_push_bench = bench.push_bench:main",
            "ltl_qp_fault_bench = bench.qp_fault_bench:main",
            "ltl_qp_solve_bound_bench = bench.qp_solve_bound_bench:main",
        ],
    },
)
