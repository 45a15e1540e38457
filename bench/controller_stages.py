"""Where each round trip of ``bench/loop_latency.py --stages`` goes, per node and per leg.

``loop_latency.py --stages`` starts this script instead of the installed ``hrbr_controller``:
it runs the unchanged :func:`hrbr_fuzzy_nav.ros.controller_node.main` with thin wrappers
around the node's per-message methods, and the echo node records the same stamps. For every
handled odometry message each node writes four wall-clock stamps (``time.time_ns``, the clock
the bench stamps the odometry with):

* ``sent``: the odometry's header stamp (the bench's wall time just before publishing it),
* ``entry``: the node's handler entered (message taken and deserialised),
* ``publish``: the command's ``publish`` called (everything before it is the node's work),
* ``published``: ``publish`` returned,

plus the end of the handler (diagnostics, if due) and every garbage collection (generation,
start, end). With the bench's receive stamp of the matching command this splits each round
trip into *inbound* (bench publish → node handler: DDS, wake-up, take, deserialise),
*compute* (handler → publish), *publish* (the publish call) and *outbound* (publish returned
→ bench received) (:func:`attribute`).

Variants for the measurement (environment ``HRBR_STAGES_VARIANT``, comma-separated):
``gc_off`` (``gc.disable()`` after start-up), ``gc_freeze`` (``gc.collect(); gc.freeze()``
after start-up), ``no_diagnostics`` (skip the diagnostics publishes), ``gc_auto`` (automatic
collection as before :func:`hrbr_fuzzy_nav.ros.spin.collect_when_idle`: neither freeze nor
wake-timer collections, the collector left alone).
"""

from __future__ import annotations

import contextlib
import gc
import json
import os
from pathlib import Path
import sys
import time
from typing import Any

import numpy as np

__all__ = ['StageRecorder', 'attribute', 'main']

OUT_ENV = 'HRBR_STAGES_OUT'
VARIANT_ENV = 'HRBR_STAGES_VARIANT'


class StageRecorder:
    """Per-message wall-clock stamps and garbage collections of one node process."""

    def __init__(self) -> None:
        self.handled: list[tuple[int, int, int, int, int]] = []
        self.collections: list[tuple[int, int, int]] = []
        self.sent_ns = 0
        self.entry_ns = 0
        self.publish_ns = 0
        self.published_ns = 0
        self._gc_start_ns = 0
        gc.callbacks.append(self._on_gc)

    def _on_gc(self, phase: str, info: dict[str, int]) -> None:
        if phase == 'start':
            self._gc_start_ns = time.time_ns()
        else:
            self.collections.append((info['generation'], self._gc_start_ns, time.time_ns()))

    def entry(self, stamp: Any) -> None:  # noqa: ANN401 - builtin_interfaces/Time
        """The handler of a message stamped ``stamp`` was entered."""
        self.entry_ns = time.time_ns()
        self.sent_ns = int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)
        self.publish_ns = self.published_ns = 0

    def publish(self) -> None:
        """The command's publish is called now."""
        self.publish_ns = time.time_ns()

    def published(self) -> None:
        """The command's publish returned."""
        self.published_ns = time.time_ns()

    def end(self) -> None:
        """The handler returned: keep this message's stamps."""
        self.handled.append(
            (self.sent_ns, self.entry_ns, self.publish_ns, self.published_ns, time.time_ns())
        )

    def write(self, path: str, variants: list[str]) -> None:
        """Write the stamps as JSON to ``path``."""
        records = {'variants': variants, 'handled': self.handled, 'gc': self.collections}
        Path(path).write_text(json.dumps(records), encoding='utf-8')


def main() -> int:
    """Run the instrumented controller until SIGINT/SIGTERM; write ``$HRBR_STAGES_OUT``."""
    from hrbr_fuzzy_nav.ros import controller_node  # noqa: PLC0415

    node_class = controller_node.ControllerNode
    variants = sorted(filter(None, os.environ.get(VARIANT_ENV, '').split(',')))
    recorder = StageRecorder()
    original_handle = node_class._handle_odometry
    original_command = node_class._publish_command
    original_init = node_class.__init__

    def handle(self: Any, msg: Any) -> None:  # noqa: ANN401
        recorder.entry(msg.header.stamp)
        original_handle(self, msg)
        recorder.end()

    def publish_command(self: Any, command: Any) -> None:  # noqa: ANN401
        publisher = self._cmd_pub
        original_publish = publisher.publish

        def timed_publish(msg: Any) -> None:  # noqa: ANN401
            recorder.publish()
            original_publish(msg)
            recorder.published()

        publisher.publish = timed_publish
        try:
            original_command(self, command)
        finally:
            publisher.publish = original_publish

    def init(self: Any) -> None:  # noqa: ANN401
        original_init(self)
        if 'gc_freeze' in variants:
            gc.collect()
            gc.freeze()
        if 'gc_off' in variants:
            gc.disable()

    def no_diagnostics(self: Any, diag: Any) -> None:  # noqa: ANN401, ARG001
        return

    node_class._handle_odometry = handle  # type: ignore[method-assign]
    node_class._publish_command = publish_command  # type: ignore[method-assign]
    node_class.__init__ = init  # type: ignore[method-assign]
    if 'no_diagnostics' in variants:
        node_class._publish_diagnostics = no_diagnostics  # type: ignore[method-assign]
    if 'gc_auto' in variants:
        from hrbr_fuzzy_nav.ros import spin  # noqa: PLC0415

        spin.collect_when_idle = contextlib.nullcontext  # type: ignore[assignment]
        spin.collect_young = lambda wake: 0  # noqa: ARG005
    try:
        return controller_node.main(sys.argv)
    finally:
        out = os.environ.get(OUT_ENV)
        if out:
            recorder.write(out, variants)


def _pct(values: np.ndarray[Any, Any]) -> dict[str, float]:
    if values.size == 0:
        return {'p50': float('nan'), 'p99': float('nan'), 'max': float('nan')}
    return {
        'p50': round(float(np.percentile(values, 50)), 1),
        'p99': round(float(np.percentile(values, 99)), 1),
        'max': round(float(np.max(values)), 1),
    }


def attribute(
    stages: dict[str, Any], received: dict[int, int], sent: list[int]
) -> dict[str, object]:
    """Split the round trips of one phase into legs [µs]; look at the slowest 1 %.

    Args:
        stages: what :class:`StageRecorder` wrote.
        received: the bench's receive stamp [ns] of each matched command, by the send stamp
            of the odometry it answers.
        sent: the send stamps [ns] of this phase's odometry.

    Returns:
        p50/p99/max of each leg (``inbound``, ``compute``, ``publish``, ``outbound``,
        ``after_publish``: the rest of the handler) and of ``total``; the GC count and
        p50/max duration per generation during the phase, and of those that ran inside a
        handler of this node (``gc_inside_handler``); for the slowest 1 % of round
        trips the p50 of each leg and how many had a collection between send and publish.
    """
    handled = np.asarray(stages['handled'], dtype=np.int64).reshape(-1, 5)
    collections = np.asarray(stages['gc'], dtype=np.int64).reshape(-1, 3)
    wanted = set(sent)
    rows = np.array(
        [
            (*row, received[row[0]])
            for row in handled.tolist()
            if row[0] in wanted and row[0] in received and row[2] > 0
        ],
        dtype=np.int64,
    ).reshape(-1, 6)
    legs = {
        'inbound': rows[:, 1] - rows[:, 0],
        'compute': rows[:, 2] - rows[:, 1],
        'publish': rows[:, 3] - rows[:, 2],
        'outbound': rows[:, 5] - rows[:, 3],
        'after_publish': rows[:, 4] - rows[:, 3],
        'total': rows[:, 5] - rows[:, 0],
    }
    result: dict[str, object] = {'messages': len(rows)}
    result.update({name: _pct(values * 1e-3) for name, values in legs.items()})
    if sent:
        in_phase = (collections[:, 1] >= min(sent)) & (collections[:, 1] <= max(sent) + 10**8)
    else:
        in_phase = np.zeros(len(collections), dtype=bool)
    result['gc'] = {
        str(generation): {
            'count': int(np.count_nonzero(in_phase & (collections[:, 0] == generation))),
            **_pct(
                (collections[:, 2] - collections[:, 1])[
                    in_phase & (collections[:, 0] == generation)
                ]
                * 1e-3
            ),
        }
        for generation in range(3)
    }
    phase_collections = collections[in_phase]
    inside = np.zeros(len(phase_collections), dtype=bool)
    for entry_ns, end_ns in rows[:, [1, 4]]:
        inside |= (phase_collections[:, 1] < end_ns) & (phase_collections[:, 2] > entry_ns)
    result['gc_inside_handler'] = {
        'count': int(np.count_nonzero(inside)),
        **_pct((phase_collections[inside, 2] - phase_collections[inside, 1]) * 1e-3),
    }
    if len(rows):
        slow = legs['total'] >= np.percentile(legs['total'], 99)
        with_gc = sum(
            bool(np.any((collections[:, 1] < published) & (collections[:, 2] > sent_ns)))
            for sent_ns, published in rows[slow][:, [0, 3]]
        )
        result['slowest_1pct'] = {
            'count': int(np.count_nonzero(slow)),
            'with_gc': with_gc,
            **{name: _pct(values[slow] * 1e-3)['p50'] for name, values in legs.items()},
        }
    return result


if __name__ == '__main__':
    raise SystemExit(main())
