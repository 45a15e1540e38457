"""Spinning a node and stopping it on SIGINT/SIGTERM: the one loop every node's ``main`` uses.

Each node initialises rclpy with ``SignalHandlerOptions.NO`` and installs :func:`stop_on_signals`
instead: a signal makes :func:`spin` raise :class:`StopRequested` between callbacks, so
``main`` can still publish (a zero command, a final status, a closed bag) before the context
goes. rclpy's own handlers would shut the context down first.

:func:`spin` keeps one ``SingleThreadedExecutor`` for the whole run. ``rclpy.spin_once(node)``
adds the node to the global executor and removes it again on every call, and a ``timeout_sec``
creates a fresh rcl timer per call; at 1 kHz odometry that is paid per message
(``docs/performance.md``, controller loop latency). Instead a wake timer (``wake_period_s``)
bounds how long a blocking wait can hold off a signal or the ``until`` predicate (and collects
garbage, below). ``rclpy.experimental.EventsExecutor`` was tried and not used: in
ros-jazzy-rclpy 7.1.6 a node with a timer and a subscription never got a callback under it
(the process spun at 80 % CPU and ignored SIGTERM), and it installs its own SIGINT/SIGTERM
handling that shuts the context down before ``main`` can stop the robot.

Garbage collection is kept off the message path while :func:`spin` runs
(:func:`collect_when_idle`): what start-up built (modules, the course, the law's tables, about
37 000 objects in the controller) is frozen out of every later collection with
:func:`gc.freeze`, automatic collection is disabled, and the wake timer collects the young
objects instead (generation 0 every wake, 1 every 10th, 2 every 100th), between callbacks.
Automatic collection ran inside whichever callback crossed the allocation threshold: a
generation-0 pass cost that message 0.1-0.3 ms, a generation-1 pass 0.5 ms, a full pass over
the start-up objects tens of ms on a loaded machine (``docs/performance.md``, controller loop
latency).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
import contextlib
import gc
import itertools
import signal
import time
from typing import TYPE_CHECKING

from rclpy.executors import SingleThreadedExecutor

if TYPE_CHECKING:
    from rclpy.node import Node

__all__ = [
    'WAKE_PERIOD_S',
    'StopRequested',
    'collect_when_idle',
    'raise_if_stop_requested',
    'spin',
    'stop_on_signals',
]

WAKE_PERIOD_S = 0.1
"""Longest a blocking wait holds off a signal or the ``until`` predicate [s]."""


class StopRequested(Exception):  # noqa: N818 - a control-flow signal, not an error
    """Raised in the main thread by SIGINT/SIGTERM so the node can clean up before exiting."""


_requested: list[str] = []
"""The name of the first SIGINT/SIGTERM received inside :func:`stop_on_signals`, if any."""


def _record_stop(signum: int, frame: object) -> None:  # noqa: ARG001
    # Only record: an exception raised here would surface inside whatever C call the signal
    # interrupted (a message's deserialisation, say) as some other error type.
    if not _requested:
        _requested.append(signal.Signals(signum).name)


def raise_if_stop_requested() -> None:
    """Raise :class:`StopRequested` if SIGINT/SIGTERM arrived (call from a node's own loop).

    Raises:
        StopRequested: naming the signal.
    """
    if _requested:
        raise StopRequested(_requested[0])


@contextlib.contextmanager
def stop_on_signals() -> Iterator[None]:
    """Turn SIGINT/SIGTERM inside the block into :class:`StopRequested`; ignore both after it.

    The handler only records the signal; :func:`spin` (and :func:`raise_if_stop_requested` in a
    node's own loop) raises it between callbacks, within ``wake_period_s``. Ignoring both on
    the way out keeps a second signal from interrupting the clean-up (the stop commands, the
    bag's summary) that follows the block.
    """
    _requested.clear()
    signal.signal(signal.SIGINT, _record_stop)
    signal.signal(signal.SIGTERM, _record_stop)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)


def spin(
    node: Node,
    *,
    until: Callable[[], bool] | None = None,
    duration_s: float | None = None,
    wake_period_s: float = WAKE_PERIOD_S,
) -> None:
    """Run ``node``'s callbacks until the context shuts down, ``until()`` holds or time is up.

    Args:
        node: the node to spin (added to a private executor for this call).
        until: checked after every callback and at least every ``wake_period_s``; None = never.
        duration_s: spin at most this long [s]; None = no limit.
        wake_period_s: period of the wake timer that bounds each blocking wait and collects
            the young objects (:func:`collect_young`) [s].

    Raises:
        StopRequested: from the signal handlers of :func:`stop_on_signals`.
    """
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    wakes = itertools.count(1)
    wake = node.create_timer(wake_period_s, lambda: collect_young(next(wakes)))
    deadline = None if duration_s is None else time.monotonic() + duration_s
    try:
        with collect_when_idle():
            while node.context.ok() and not (until is not None and until()):
                raise_if_stop_requested()
                if deadline is None:
                    executor.spin_once()
                    continue
                remaining_s = deadline - time.monotonic()
                if remaining_s <= 0.0:
                    break
                executor.spin_once(timeout_sec=remaining_s)
    finally:
        node.destroy_timer(wake)
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0.0)


@contextlib.contextmanager
def collect_when_idle() -> Iterator[None]:
    """Freeze the objects alive now and turn automatic garbage collection off in the block.

    Everything built so far (start-up) leaves the collector's generations for good
    (:func:`gc.freeze`, after one full collection so that no garbage is frozen); inside the
    block only :func:`collect_young` (the wake timer of :func:`spin`) collects. On the way out
    the objects are unfrozen and the previous automatic setting is restored.
    """
    enabled = gc.isenabled()
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        yield
    finally:
        gc.unfreeze()
        if enabled:
            gc.enable()


def collect_young(wake: int) -> int:
    """Collect at the ``wake``-th wake: generation 0, 1 every 10th, 2 every 100th.

    The schedule of CPython's default thresholds (700, 10, 10) in wakes instead of
    allocations; the frozen start-up objects are never scanned.

    Returns:
        The number of unreachable objects found.
    """
    generation = 2 if wake % 100 == 0 else 1 if wake % 10 == 0 else 0
    return gc.collect(generation)
