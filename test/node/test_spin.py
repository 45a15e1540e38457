"""The spin loop's garbage collection: frozen start-up, no automatic passes, the wake collects.

In process, with a private rclpy context (``hrbr_fuzzy_nav.ros.spin``).
"""

from __future__ import annotations

from collections.abc import Iterator
import gc
import os
import weakref

import pytest
import rclpy
from rclpy.context import Context
from rclpy.node import Node

from hrbr_fuzzy_nav.ros.spin import collect_when_idle, collect_young, spin


@pytest.fixture
def node() -> Iterator[Node]:
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    context = Context()
    rclpy.init(context=context, domain_id=1 + os.getpid() % 200)
    node = rclpy.create_node(f'spin_test_{os.getpid()}', context=context)
    try:
        yield node
    finally:
        node.destroy_node()
        context.try_shutdown()
        gc.unfreeze()
        gc.enable()


@pytest.fixture
def generations() -> Iterator[list[int]]:
    """The generation of every collection while the test runs."""
    seen: list[int] = []

    def record(phase: str, info: dict[str, int]) -> None:
        if phase == 'start':
            seen.append(info['generation'])

    gc.callbacks.append(record)
    try:
        yield seen
    finally:
        gc.callbacks.remove(record)


class _Cycle:
    """An object that refers to itself: only the cycle collector frees it."""

    def __init__(self) -> None:
        self.me = self


def test_collect_when_idle_freezes_start_up_and_restores_automatic_collection() -> None:
    kept = _Cycle()
    try:
        assert gc.isenabled()
        with collect_when_idle():
            assert not gc.isenabled()
            assert gc.get_freeze_count() > 0
            assert all(kept is not o for o in gc.get_objects())  # frozen: out of every pass
        assert gc.isenabled()
        assert gc.get_freeze_count() == 0
        assert any(kept is o for o in gc.get_objects())
        gc.disable()
        with collect_when_idle():
            pass
        assert not gc.isenabled(), 'a collector that was off stays off'
    finally:
        gc.unfreeze()
        gc.enable()


def test_collect_young_follows_the_default_thresholds_in_wakes(generations: list[int]) -> None:
    for wake in (1, 9, 10, 99, 100, 200, 210):
        collect_young(wake)
    assert generations == [0, 0, 1, 0, 2, 2, 1]


def test_collect_young_frees_a_cycle_made_while_automatic_collection_is_off() -> None:
    with collect_when_idle():
        cycle = _Cycle()
        freed = weakref.ref(cycle)
        del cycle
        for _ in range(10_000):  # far past the automatic threshold (700 allocations)
            _Cycle()
        assert freed() is not None, 'automatic collection is off'
        assert collect_young(1) >= 1
        assert freed() is None


def test_spin_collects_in_the_wake_timer_only(node: Node, generations: list[int]) -> None:
    made: list[weakref.ref[_Cycle]] = []

    def allocate() -> None:
        for _ in range(2000):  # three automatic passes' worth per call, were it on
            made.append(weakref.ref(_Cycle()))

    node.create_timer(0.01, allocate)
    spin(node, duration_s=0.6, wake_period_s=0.05)
    assert len(made) >= 2000 * 5
    wakes = [g for g in generations[1:] if g == 0]  # [0] is the full pass before freezing
    assert generations[0] == 2
    assert 3 <= len(wakes) <= 12, f'one generation-0 pass per wake (0.05 s), got {generations}'
    assert generations[1:].count(1) <= 1
    assert sum(ref() is not None for ref in made) < len(made), 'the wakes freed the cycles'
    assert gc.isenabled()
