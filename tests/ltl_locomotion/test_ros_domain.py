"""Graphs on one machine that cannot hear each other: ROS domain leases and ltl_launch --domain-id."""

import subprocess
import sys
from pathlib import Path

import pytest

from ltl_locomotion.exceptions import DomainLeaseError
from ltl_locomotion.ros_domain import MAX_DOMAIN_ID, check_domain_id, holder_pid, lease_free_domain, try_lease

sys.path.insert(0, str(Path(__file__).resolve().parent))
from graph_test_processes import REPOSITORY, TEST_WORLD, TaskClient, launcher, private_domain_id  # noqa: E402

FINAL = ("succeeded", "infeasible", "rejected", "failed", "preempted")


def test_a_leased_domain_is_not_leased_twice_and_is_free_again_once_released():
    lease = lease_free_domain()
    try:
        assert 1 <= lease.domain_id <= MAX_DOMAIN_ID
        assert try_lease(lease.domain_id) is None
        assert holder_pid(lease.domain_id) is not None
        other = lease_free_domain()
        assert other.domain_id != lease.domain_id
        other.release()
    finally:
        lease.release()
    again = try_lease(lease.domain_id)
    assert again is not None
    again.release()


@pytest.mark.parametrize("bad", [-1, MAX_DOMAIN_ID + 1, 1.5, True])
def test_a_domain_id_outside_the_usable_range_is_refused_naming_the_range(bad):
    with pytest.raises(DomainLeaseError) as error:
        check_domain_id(bad)
    assert f"ROS domain ID {bad!r} is outside 0..{MAX_DOMAIN_ID}" in str(error.value)
    assert "fix: choose an integer" in str(error.value)


def test_ltl_launch_refuses_a_domain_another_graph_holds_and_names_a_free_one():
    lease = lease_free_domain()
    try:
        result = subprocess.run(
            [sys.executable, "-m", "ltl_locomotion.launch", "--env", TEST_WORLD, "--nodes", "planner_node",
             "--domain-id", str(lease.domain_id)],
            cwd=REPOSITORY, capture_output=True, text=True, timeout=60,
        )
    finally:
        lease.release()
    assert result.returncode == 2, result.stderr
    in_use = f"ltl_launch: ROS domain {lease.domain_id} is in use by another ltl_launch graph on this machine"
    assert in_use in result.stderr
    assert "fix: --domain-id " in result.stderr and "--allow-shared-domain" in result.stderr
    assert "Traceback" not in result.stderr


def test_two_graphs_side_by_side_do_not_hear_each_other():
    domains = (private_domain_id(200), private_domain_id(201))
    assert domains[0] != domains[1]
    tasks = ("F red & F G yellow", "F obs")
    processes = [launcher(["--env", TEST_WORLD, "--nodes", "planner_node"], domain) for domain in domains]
    clients = []
    try:
        clients = [TaskClient(domain) for domain in domains]
        for client in clients:
            client.wait_for_planner(timeout_s=60)
        for client, task in zip(clients, tasks):
            client.send(task)
        for client, task in zip(clients, tasks):
            client.wait_for_state(task, FINAL, timeout_s=60)
        # Each graph's planner answered its own task only, and no client heard the other's topics.
        for client, task in zip(clients, tasks):
            with client._lock:
                heard = {message.task for _, message in client.statuses}
            assert heard == {task}, (task, heard)
            publishers = client.node.get_publishers_info_by_topic("/task")
            assert [info.node_name for info in publishers] == ["graph_test_client"], publishers
    finally:
        for client in clients:
            client.close()
        for process in processes:
            process.kill_tree()
    for process, domain in zip(processes, domains):
        assert f"ROS domain {domain}" in process.text(), process.text()[-2000:]
