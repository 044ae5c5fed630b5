"""ROS domain leases: graphs on one machine that must not hear each other each hold a domain.

DDS discovery is per domain (``ROS_DOMAIN_ID``): two graphs on the same domain exchange /task,
/plan/* and /clock as if they were one. A lease is an exclusive ``flock`` on
``$TMPDIR/ltl_locomotion-ros-domains/<id>.lock``, held while the file descriptor stays open and
released by the kernel when the process exits (even on SIGKILL), so a crashed holder never leaves
a domain taken. ``ltl_launch --domain-id N`` takes the lease of N when it is free and warns when
another graph of this project holds it; the test suite leases a free domain for every graph.
"""

import fcntl
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Optional

from ltl_locomotion.exceptions import DomainLeaseError

#: Domain IDs whose DDS ports stay inside the valid range with the default port mapping
#: (participant ports 7400 + 250·id + ...; rmw's documented safe range on Linux is 0..101).
MAX_DOMAIN_ID = 101
#: ROS's default domain: what a user's own graph (or `make run`) talks on; never leased to tests.
DEFAULT_DOMAIN_ID = 0


@dataclass
class DomainLease:
    """An exclusive hold of one ROS domain on this machine; ``release()`` or process exit ends it."""

    domain_id: int
    lock_path: Path
    _descriptor: Optional[int]

    def release(self) -> None:
        """Give the domain back (closing the lock file releases the flock)."""
        if self._descriptor is not None:
            os.close(self._descriptor)
            self._descriptor = None


def lock_directory() -> Path:
    """Folder of the lease files, shared by every user of this machine's temporary directory."""
    directory = Path(tempfile.gettempdir()) / "ltl_locomotion-ros-domains"
    directory.mkdir(mode=0o777, parents=True, exist_ok=True)
    return directory


def check_domain_id(domain_id: int) -> int:
    """Return ``domain_id`` if it is a usable domain, else raise naming the range."""
    if isinstance(domain_id, bool) or not isinstance(domain_id, int) or not 0 <= domain_id <= MAX_DOMAIN_ID:
        raise DomainLeaseError(
            f"ROS domain ID {domain_id!r} is outside 0..{MAX_DOMAIN_ID} (DDS ports beyond that may be invalid); "
            f"fix: choose an integer in 0..{MAX_DOMAIN_ID}"
        )
    return domain_id


def try_lease(domain_id: int) -> Optional[DomainLease]:
    """Lease ``domain_id`` if no other process holds it; None when it is taken."""
    check_domain_id(domain_id)
    path = lock_directory() / f"{domain_id}.lock"
    descriptor = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(descriptor)
        return None
    os.ftruncate(descriptor, 0)
    os.write(descriptor, f"{os.getpid()}\n".encode())
    return DomainLease(domain_id, path, descriptor)


def holder_pid(domain_id: int) -> Optional[int]:
    """PID written by the domain's current holder (for messages), None if unknown."""
    try:
        text = (lock_directory() / f"{check_domain_id(domain_id)}.lock").read_text().strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None


def lease_free_domain(exclude: Iterable[int] = ()) -> DomainLease:
    """Lease the lowest free domain in 1..MAX_DOMAIN_ID, skipping ``exclude`` and the environment's own.

    The domain the calling environment talks on (``ROS_DOMAIN_ID``, default 0) is skipped, so a
    test graph never joins the graph of the shell it was started from.

    Raises:
        DomainLeaseError: every domain is held.
    """
    skipped = {DEFAULT_DOMAIN_ID, *exclude}
    own = os.environ.get("ROS_DOMAIN_ID", "").strip()
    if own.isdigit():
        skipped.add(int(own))
    for domain_id in range(1, MAX_DOMAIN_ID + 1):
        if domain_id in skipped:
            continue
        lease = try_lease(domain_id)
        if lease is not None:
            return lease
    raise DomainLeaseError(
        f"all ROS domains 1..{MAX_DOMAIN_ID} are leased by other graphs of this project (lock files in "
        f"{lock_directory()}); fix: stop some of them, or run with an explicit --domain-id"
    )
