"""ROS domain ids reserved with a lock file: never the same id twice while one is held."""

from __future__ import annotations

from pathlib import Path
import subprocess
import sys

import pytest

from hrbr_fuzzy_nav.errors import HrbrFuzzyNavError
from hrbr_fuzzy_nav.ros_domain import (
    FIRST_DOMAIN_ID,
    LAST_DOMAIN_ID,
    DomainReservation,
    reserve_domain_id,
)


def test_reservations_held_at_once_are_all_different_until_the_range_is_used_up(
    tmp_path: Path,
) -> None:
    held = [reserve_domain_id(first=10, last=14, lock_dir=tmp_path) for _ in range(5)]
    assert sorted(r.domain_id for r in held) == [10, 11, 12, 13, 14]
    assert all(r.held for r in held)
    with pytest.raises(HrbrFuzzyNavError, match=r'no free ROS domain id in \[10, 14\]'):
        reserve_domain_id(first=10, last=14, lock_dir=tmp_path)
    freed = held.pop(2)
    freed.release()
    assert not freed.held
    again = reserve_domain_id(first=10, last=14, lock_dir=tmp_path)
    assert again.domain_id == freed.domain_id
    for reservation in [*held, again]:
        reservation.release()


def test_an_id_held_by_another_process_is_skipped_and_freed_when_it_exits(
    tmp_path: Path,
) -> None:
    holder = subprocess.Popen(
        [
            sys.executable,
            '-c',
            'import sys; from pathlib import Path; '
            'from hrbr_fuzzy_nav.ros_domain import reserve_domain_id; '
            'r = reserve_domain_id(first=20, last=21, lock_dir=Path(sys.argv[1])); '
            'print(r.domain_id, flush=True); sys.stdin.read()',
            str(tmp_path),
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout is not None
        theirs = int(holder.stdout.readline())
        with reserve_domain_id(first=20, last=21, lock_dir=tmp_path) as mine:
            assert mine.domain_id != theirs
            with pytest.raises(HrbrFuzzyNavError):
                reserve_domain_id(first=20, last=21, lock_dir=tmp_path)
    finally:
        holder.communicate('', timeout=30)
    assert holder.returncode == 0
    # The holder exited without releasing: the kernel dropped its lock with the process.
    with reserve_domain_id(first=theirs, last=theirs, lock_dir=tmp_path) as after:
        assert after.domain_id == theirs


def test_the_default_range_avoids_domain_0_and_the_ephemeral_ports() -> None:
    assert (FIRST_DOMAIN_ID, LAST_DOMAIN_ID) == (1, 101)
    with reserve_domain_id() as reservation:
        assert FIRST_DOMAIN_ID <= reservation.domain_id <= LAST_DOMAIN_ID
        assert reservation.lock_path is not None
        assert reservation.lock_path.name == (
            f'hrbr_fuzzy_nav-ros-domain-{reservation.domain_id}.lock'
        )
    assert not reservation.held


def test_a_given_id_is_passed_through_unlocked() -> None:
    given = DomainReservation.given(42)
    assert (given.domain_id, given.lock_path, given.held) == (42, None, False)
    given.release()


def test_the_next_reservation_does_not_reuse_the_id_just_released(tmp_path: Path) -> None:
    with reserve_domain_id(first=30, last=39, lock_dir=tmp_path) as first:
        pass
    with reserve_domain_id(first=30, last=39, lock_dir=tmp_path) as second:
        assert second.domain_id != first.domain_id
