"""Reserve a ROS_DOMAIN_ID no other run on this machine holds (no rclpy here; issue 9 §3).

Each cross-process run (``hrbr-nav closed-loop``, every ROS test, the latency benchmark) puts
its nodes in a domain of their own so that two runs on one machine cannot hear each other.
Picking the id from the process id made collisions rare, not impossible. Here a run takes an
exclusive ``fcntl.flock`` on ``<tempdir>/hrbr_fuzzy_nav-ros-domain-<id>.lock`` for the first id
that is free and keeps it until :meth:`DomainReservation.release` (or until the process ends:
the kernel drops the lock with the last descriptor, so a crashed run leaks nothing). The lock
file itself stays; only the lock matters.

Ids are taken from 1–101: 0 is the default domain other ROS software on the machine uses, and
above 101 the ports DDS derives from the id (7400 + 250·id + …) run into Linux's ephemeral
port range (ROS 2 docs, "The ROS_DOMAIN_ID").
"""

from __future__ import annotations

import contextlib
import fcntl
import itertools
import os
from pathlib import Path
import tempfile
from types import TracebackType

from hrbr_fuzzy_nav.errors import HrbrFuzzyNavError

__all__ = ['FIRST_DOMAIN_ID', 'LAST_DOMAIN_ID', 'DomainReservation', 'reserve_domain_id']

FIRST_DOMAIN_ID = 1
"""The lowest id handed out (0, the ROS default, is left to other software)."""
LAST_DOMAIN_ID = 101
"""The highest id whose DDS ports stay below Linux's ephemeral port range."""

_RESERVATIONS = itertools.count()


class DomainReservation:
    """A ROS domain id held with an exclusive lock; a context manager that releases it.

    Attributes:
        domain_id: the reserved ROS_DOMAIN_ID.
        lock_path: the lock file held; None for an id given by the user (:meth:`given`).
    """

    def __init__(self, domain_id: int, lock_path: Path | None, fd: int | None) -> None:
        self.domain_id = domain_id
        self.lock_path = lock_path
        self._fd: int | None = fd

    @classmethod
    def given(cls, domain_id: int) -> DomainReservation:
        """Return a reservation of an id chosen by the user: nothing is locked or checked."""
        return cls(domain_id, None, None)

    @property
    def held(self) -> bool:
        """A lock is held (not released, and not a :meth:`given` id)."""
        return self._fd is not None

    def release(self) -> None:
        """Give the id back (idempotent)."""
        if self._fd is not None:
            fd, self._fd = self._fd, None
            with contextlib.suppress(OSError):
                fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)

    def __enter__(self) -> DomainReservation:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.release()

    def __del__(self) -> None:
        self.release()


def _try_lock(path: Path) -> int | None:
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError:
        return None  # e.g. another user's lock file we may not open: treat the id as taken
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return None
    os.ftruncate(fd, 0)
    os.write(fd, f'{os.getpid()}\n'.encode())
    return fd


def reserve_domain_id(
    *,
    first: int = FIRST_DOMAIN_ID,
    last: int = LAST_DOMAIN_ID,
    lock_dir: Path | None = None,
) -> DomainReservation:
    """Reserve the first free ROS domain id in [first, last], scanning from a pid offset.

    The scan starts at an offset derived from the process id, so that concurrent runs rarely
    contend for the same lock, and moves on by one with each reservation of the process, so
    that a test does not reuse the domain the previous test has just left (where discovery may
    still remember a node it killed). Whichever id is returned, no other holder has it.

    Args:
        first: lowest id to hand out.
        last: highest id to hand out.
        lock_dir: where the lock files live; the system temp dir if None.

    Returns:
        The reservation (call ``release()`` or use it in a ``with`` block).

    Raises:
        HrbrFuzzyNavError: every id in the range is held.
    """
    folder = Path(tempfile.gettempdir()) if lock_dir is None else lock_dir
    count = last - first + 1
    offset = (os.getpid() + next(_RESERVATIONS)) % count
    for k in range(count):
        domain_id = first + (offset + k) % count
        path = folder / f'hrbr_fuzzy_nav-ros-domain-{domain_id}.lock'
        fd = _try_lock(path)
        if fd is not None:
            return DomainReservation(domain_id, path, fd)
    msg = f'no free ROS domain id in [{first}, {last}]: every lock in {folder} is held'
    raise HrbrFuzzyNavError(msg)
