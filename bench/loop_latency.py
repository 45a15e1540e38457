"""Odometry-in → command-out latency of the controller node across processes (issue 4 §6).

Method. The installed ``hrbr_controller`` runs as its own process in a private ROS domain with
localhost discovery (:func:`hrbr_fuzzy_nav.closed_loop.ros_environment`), in per-message mode
(``control_rate`` 0: one command per odometry message), with ``cmd_vel_stamped`` and a large
``odom_timeout``. This process is an rclpy node that publishes nav_msgs/Odometry at a fixed rate
(50 Hz, then 1 kHz, then 1 kHz for ``--duration`` s) with increasing stamps and poses that follow
the course (with a ±0.3 m lateral wiggle so the law keeps working and every command differs),
and receives the commands.

Matching. Reliable DDS delivers in order, and in per-message mode the controller publishes one
command per accepted odometry message. The bench replays the same odometry sequence through the
controller's own core in this process (:func:`~hrbr_fuzzy_nav.control.settings.build_controller`,
the same conversion function), which gives the exact ω each message must produce, and pairs
each received command with the next not-yet-answered message whose expected ω equals it
(:func:`align`): a dropped command is skipped over and counted, an extra one stays unexplained.
Runs of equal ω (saturation) leave the pairing ambiguous inside the run only; the fraction of
such repeats is reported. The echo baseline carries the odometry stamp back, so its pairing is
exact.

Timing. Latency = the RMW's receive timestamp of the command (``MessageInfo``, taken by the DDS
layer on arrival, so this process's executor cannot add to it) minus the wall time just before
the odometry was published (the same system clock). Reported: p50, p99, max per phase.

Baseline, same run: a trivial echo node (``--echo-node``, a second process started the same
way, with the same spin loop as the controller) that answers each Odometry with a TwistStamped
carrying the odometry's x; its round trip is bare rclpy + DDS transport, and the controller's
latency is reported as a ratio to it. The machine is shared and its load changes from second
to second, so the 50 Hz and 1 kHz phases alternate between the two nodes in blocks of
``--block`` s (1 s; 0 = all of a phase to the echo node first, as before): both nodes see the
same load. The sustained 1 kHz phase goes to each node in one piece.

Where the time goes: ``--stages`` runs the controller instrumented
(``bench/controller_stages.py``) and has the echo node record the same stamps, and splits
every round trip into inbound (DDS, wake-up, take), the node's work, the publish call and
outbound, with the garbage collections of each phase; ``--variant`` tries changes of the
controller without editing it (``gc_off``, ``gc_freeze``, ``no_diagnostics``, ``gc_auto``).

Targets: controller p99 < 2 ms at 50 Hz; no dropped message at 1 kHz for 60 s; the
controller's p99 at most ×1.1 of the echo node's at 50 Hz and at 1 kHz, in the same run
(issue 9).

Usage: ``.venv/bin/python bench/loop_latency.py [--phase 5] [--duration 60] [--block 1]
[--stages] [--variant gc_off] [--json]``
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
import sys
import tempfile
import time
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from types import ModuleType

    from hrbr_fuzzy_nav.closed_loop import NodeProcess
    from hrbr_fuzzy_nav.types import FloatArray

P99_TARGET_50HZ_MS = 2.0
DROP_TARGET = 0
P99_RATIO_TARGET = 1.1
"""The controller's p99 round trip over the echo node's, same run, at 50 Hz and at 1 kHz."""
WIGGLE_AMPLITUDE_M = 0.3
WIGGLE_WAVELENGTH_M = 4.0
ECHO_READY = 'echo node ready'
TARGETS = ('echo', 'controller')
BLOCK_S = 1.0
"""The 50 Hz and 1 kHz phases alternate between the nodes in blocks this long [s]."""


# ----------------------------------------------------------------------------- echo node


def run_echo_node() -> int:
    """Run the baseline echo node: Odometry on ``echo/odom`` → TwistStamped on ``echo/cmd``.

    The command carries the odometry's stamp back (``linear.y`` = sec, ``linear.z`` = nanosec),
    so the baseline's pairing is exact.

    Same shape as the controller node: the same spin loop (:func:`hrbr_fuzzy_nav.ros.spin.spin`)
    and signal handling, the same odometry subscription depth, a depth-10 publisher, the
    command stamped with the node clock.
    """
    from geometry_msgs.msg import TwistStamped  # noqa: PLC0415
    from nav_msgs.msg import Odometry  # noqa: PLC0415
    import rclpy  # noqa: PLC0415
    from rclpy.node import Node  # noqa: PLC0415
    from rclpy.signals import SignalHandlerOptions  # noqa: PLC0415

    from hrbr_fuzzy_nav.ros.controller_node import ODOM_QUEUE_DEPTH  # noqa: PLC0415
    from hrbr_fuzzy_nav.ros.spin import StopRequested, spin, stop_on_signals  # noqa: PLC0415

    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = Node('latency_echo')
    publisher = node.create_publisher(TwistStamped, 'echo/cmd', 10)

    def echo(msg: Odometry) -> None:
        out = TwistStamped()
        out.header.stamp = node.get_clock().now().to_msg()
        out.twist.linear.x = msg.pose.pose.position.x
        out.twist.linear.y = float(msg.header.stamp.sec)  # the odometry stamp, read back
        out.twist.linear.z = float(msg.header.stamp.nanosec)
        publisher.publish(out)

    stages_out = os.environ.get('HRBR_STAGES_OUT', '')
    callback = echo
    if stages_out:  # --stages: the same stamps as bench/controller_stages.py
        recorder = _stages_module().StageRecorder()
        original_publish = publisher.publish

        def timed_publish(msg: TwistStamped) -> None:
            recorder.publish()
            original_publish(msg)
            recorder.published()

        publisher.publish = timed_publish  # type: ignore[method-assign]

        def callback(msg: Odometry) -> None:
            recorder.entry(msg.header.stamp)
            echo(msg)
            recorder.end()

    node.create_subscription(Odometry, 'echo/odom', callback, ODOM_QUEUE_DEPTH)
    print(ECHO_READY, flush=True)
    try:
        with stop_on_signals():
            spin(node)
    except StopRequested:
        pass
    finally:
        node.destroy_node()  # type: ignore[no-untyped-call]
        rclpy.try_shutdown()
        if stages_out:
            recorder.write(stages_out, [])
    return 0


def _stages_module() -> ModuleType:
    """``bench/controller_stages.py``, imported from beside this file."""
    import importlib.util  # noqa: PLC0415

    path = Path(__file__).resolve().with_name('controller_stages.py')
    spec = importlib.util.spec_from_file_location('controller_stages', path)
    assert spec is not None and spec.loader is not None  # noqa: S101, PT018
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# ----------------------------------------------------------------------------- poses


def course_poses(
    waypoints: FloatArray, count: int, *, start_m: float, step_m: float
) -> FloatArray:
    """Return ``count`` poses (x, y, yaw) along ``waypoints`` from arc length ``start_m``.

    Each pose lies ``WIGGLE_AMPLITUDE_M · sin(2π s / WIGGLE_WAVELENGTH_M)`` left of the course
    point at arc length s, heading along the segment.
    """
    deltas = np.diff(waypoints, axis=0)
    lengths = np.hypot(deltas[:, 0], deltas[:, 1])
    cumulative = np.concatenate([[0.0], np.cumsum(lengths)])
    s = start_m + step_m * np.arange(count)
    segment = np.clip(np.searchsorted(cumulative, s, side='right') - 1, 0, len(lengths) - 1)
    fraction = (s - cumulative[segment]) / lengths[segment]
    points = waypoints[segment] + fraction[:, None] * deltas[segment]
    heading = np.arctan2(deltas[segment, 1], deltas[segment, 0])
    offset = WIGGLE_AMPLITUDE_M * np.sin(2.0 * math.pi * s / WIGGLE_WAVELENGTH_M)
    x = points[:, 0] - offset * np.sin(heading)
    y = points[:, 1] + offset * np.cos(heading)
    return np.column_stack([x, y, heading])


# ----------------------------------------------------------------------------- measurement


def _percentiles_ms(latencies_ns: FloatArray) -> dict[str, float]:
    if latencies_ns.size == 0:
        nan = float('nan')
        return {'p50_ms': nan, 'p99_ms': nan, 'max_ms': nan, 'mean_ms': nan}
    ms = latencies_ns * 1e-6
    return {
        'p50_ms': float(np.percentile(ms, 50)),
        'p99_ms': float(np.percentile(ms, 99)),
        'max_ms': float(np.max(ms)),
        'mean_ms': float(np.mean(ms)),
    }


class Probe:
    """The benchmark's rclpy node: publishes odometry, records commands with RMW stamps."""

    def __init__(self, domain_id: int) -> None:
        from geometry_msgs.msg import TwistStamped  # noqa: PLC0415
        from nav_msgs.msg import Odometry  # noqa: PLC0415
        import rclpy  # noqa: PLC0415
        from rclpy.context import Context  # noqa: PLC0415
        from rclpy.executors import SingleThreadedExecutor  # noqa: PLC0415
        from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy  # noqa: PLC0415

        os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        self._odometry_type = Odometry
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(f'latency_probe_{os.getpid()}', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        keep_all = QoSProfile(  # type: ignore[no-untyped-call]
            depth=1, history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE
        )
        self.publishers = {
            'controller': self.node.create_publisher(Odometry, 'odometry/filtered', keep_all),
            'echo': self.node.create_publisher(Odometry, 'echo/odom', keep_all),
        }
        self.received: dict[str, list[tuple[int, int, int, float]]] = {
            'controller': [],
            'echo': [],
        }
        self.subscriptions = {}
        self.publish_lag_ms: FloatArray = np.zeros(0)
        for target, topic in (('controller', 'cmd_vel'), ('echo', 'echo/cmd')):

            def record(msg: TwistStamped, info: object, target: str = target) -> None:
                received_ns = int(info['received_timestamp'])  # type: ignore[index]
                source_ns = int(info['source_timestamp'])  # type: ignore[index]
                echoed_ns = int(msg.twist.linear.y) * 1_000_000_000 + int(msg.twist.linear.z)
                self.received[target].append(
                    (received_ns, source_ns, echoed_ns, float(msg.twist.angular.z))
                )

            self.subscriptions[target] = self.node.create_subscription(
                TwistStamped,
                topic,
                record,  # type: ignore[arg-type]  # rclpy passes MessageInfo to 2-argument callbacks
                keep_all,
            )

    def spin_for(self, seconds: float) -> None:
        """Spin the probe node for ``seconds``."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)

    def wait_connected(self, target: str, *, timeout_s: float = 30.0) -> None:
        """Wait until ``target``'s odometry subscriber and command publisher are matched."""
        from hrbr_fuzzy_nav.errors import HrbrFuzzyNavError  # noqa: PLC0415

        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if (
                self.publishers[target].get_subscription_count() > 0
                and self.subscriptions[target].get_publisher_count() > 0
            ):
                self.spin_for(0.5)  # let discovery settle and drain start-up messages
                return
            self.executor.spin_once(timeout_sec=0.05)
        msg = f'{target}: not connected within {timeout_s:g} s'
        raise HrbrFuzzyNavError(msg)

    def run_phase(
        self,
        target: str,
        poses: FloatArray,
        rate_hz: float,
        *,
        on_sent: Callable[[int], None] | None = None,
    ) -> tuple[list[int], list[tuple[int, int, int, float]], float]:
        """Publish ``poses`` at ``rate_hz``; return send stamps, the commands, achieved rate.

        ``on_sent(k)`` runs after message k is published (e.g. to sample the node's memory).
        :attr:`publish_lag_ms` holds how late each publish was against its schedule [ms].
        """
        msg = self._odometry_type()
        msg.header.frame_id = 'odom'
        msg.child_frame_id = 'base_link'
        publisher = self.publishers[target]
        received = self.received[target]
        received.clear()
        period_s = 1.0 / rate_hz
        sent_ns: list[int] = []
        lag_s: list[float] = []
        rows = [(float(x), float(y), float(yaw)) for x, y, yaw in poses]
        start = time.perf_counter()
        next_s = start
        for x, y, yaw in rows:
            while True:
                now = time.perf_counter()
                if now >= next_s:
                    break
                self.executor.spin_once(timeout_sec=min(next_s - now, 0.01))
            lag_s.append(now - next_s)
            next_s += period_s
            msg.pose.pose.position.x = x
            msg.pose.pose.position.y = y
            msg.pose.pose.orientation.z = math.sin(yaw / 2.0)
            msg.pose.pose.orientation.w = math.cos(yaw / 2.0)
            stamp_ns = time.time_ns()
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
            publisher.publish(msg)
            sent_ns.append(stamp_ns)
            if on_sent is not None:
                on_sent(len(sent_ns) - 1)
        elapsed_s = time.perf_counter() - start
        self.publish_lag_ms = np.asarray(lag_s, dtype=np.float64) * 1e3
        deadline = time.monotonic() + 3.0
        while len(received) < len(rows) and time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)
        self.spin_for(0.2)  # anything extra arrives now, and is counted
        achieved_hz = (len(rows) - 1) / elapsed_s if len(rows) > 1 and elapsed_s > 0 else rate_hz
        return sent_ns, list(received), achieved_hz

    def close(self) -> None:
        """Shut the probe's executor, node and context down."""
        self.executor.shutdown()
        self.node.destroy_node()  # type: ignore[no-untyped-call]
        self.context.try_shutdown()


def expected_commands(
    poses: Sequence[FloatArray], sent_ns: Sequence[Sequence[int]], settings: object
) -> list[list[float]]:
    """Replay each phase's odometry through the controller's own core: the expected ω values."""
    from nav_msgs.msg import Odometry  # noqa: PLC0415

    from hrbr_fuzzy_nav.control.settings import ControllerSettings, build_controller  # noqa: PLC0415
    from hrbr_fuzzy_nav.ros.conversions import odometry_to_pose2d  # noqa: PLC0415

    assert isinstance(settings, ControllerSettings)  # noqa: S101 - internal contract
    _, supervisor = build_controller(settings)
    expected: list[list[float]] = []
    msg = Odometry()
    for phase_poses, phase_sent in zip(poses, sent_ns, strict=True):
        values = []
        for (x, y, yaw), stamp_ns in zip(phase_poses, phase_sent, strict=True):
            msg.pose.pose.position.x = float(x)
            msg.pose.pose.position.y = float(y)
            msg.pose.pose.orientation.z = math.sin(float(yaw) / 2.0)
            msg.pose.pose.orientation.w = math.cos(float(yaw) / 2.0)
            stamp_s = stamp_ns * 1e-9
            supervisor.odometry(odometry_to_pose2d(msg), stamp_s=stamp_s, received_s=stamp_s)
            values.append(supervisor.decide(stamp_s).command.angular_vel)
        expected.append(values)
    return expected


def align(expected: Sequence[float], got: Sequence[float], *, window: int = 5000) -> list[int]:
    """Pair each received value with the next equal expected value; return the indices.

    In-order delivery means command k answers the first not-yet-answered odometry whose
    expected command equals it; a dropped command is skipped over, an unexplained one gets -1.
    Runs of equal expected values (a saturated ω) make the pairing ambiguous inside the run
    only; :func:`repeat_fraction` reports how often that can happen.
    """
    indices = []
    j = 0
    for value in got:
        for candidate in range(j, min(len(expected), j + window)):
            if expected[candidate] == value:
                indices.append(candidate)
                j = candidate + 1
                break
        else:
            indices.append(-1)
    return indices


def repeat_fraction(expected: Sequence[float]) -> float:
    """Fraction of expected values equal to their predecessor (ambiguous for :func:`align`)."""
    if len(expected) < 2:
        return 0.0
    values = np.asarray(expected, dtype=np.float64)
    return float(np.mean(values[1:] == values[:-1]))


def matched_latencies(
    sent_ns: Sequence[int],
    received: Sequence[tuple[int, int, int, float]],
    expected: Sequence[float],
    *,
    echo: bool = False,
) -> tuple[np.ndarray[tuple[int], np.dtype[np.int64]], FloatArray]:
    """Return (odometry index, latency [ns]) of every command that :func:`align` pairs.

    Commands that :func:`align` cannot explain are left out; so is every dropped message.
    """
    got = [float(r[2]) if echo else r[3] for r in received]
    pairs = [(i, k) for k, i in enumerate(align(expected, got)) if i >= 0]
    index = np.array([i for i, _ in pairs], dtype=np.int64)
    latency = np.array([received[k][0] - sent_ns[i] for i, k in pairs], dtype=np.float64)
    return index, latency


def _phase_result(
    *,
    target: str,
    label: str,
    rate_hz: float,
    achieved_hz: float,
    sent_ns: Sequence[int],
    received: Sequence[tuple[int, int, int, float]],
    expected: Sequence[float],
    echo: bool,
) -> dict[str, object]:
    """Pair commands with the odometry that caused them and compute latency statistics."""
    got = [float(r[2]) if echo else r[3] for r in received]
    indices = align(expected, got)
    matched = [(i, k) for k, i in enumerate(indices) if i >= 0]
    sent = np.array([sent_ns[i] for i, _ in matched], dtype=np.float64)
    recv = np.array([received[k][0] for _, k in matched], dtype=np.float64)
    source = np.array([received[k][1] for _, k in matched], dtype=np.float64)
    in_order_prefix = 0
    for k, i in enumerate(indices):
        if i != k:
            break
        in_order_prefix += 1
    result: dict[str, object] = {
        'target': target,
        'phase': label,
        'rate_hz': rate_hz,
        'achieved_rate_hz': achieved_hz,
        'sent': len(sent_ns),
        'received': len(received),
        'matched': len(matched),
        'dropped': len(sent_ns) - len(matched),
        'unexplained': len(received) - len(matched),
        'first_loss_at': in_order_prefix if in_order_prefix < len(sent_ns) else None,
        'repeat_fraction': 0.0 if echo else repeat_fraction(expected),
        **_percentiles_ms(recv - sent),
    }
    result['publish_p50_ms'] = _percentiles_ms(source - sent)['p50_ms']
    return result


def measure_loop_latency(  # noqa: PLR0912, PLR0915 - one sequential procedure
    *,
    phase_s: float = 5.0,
    duration_s: float = 10.0,
    course: str = 'course2_c',
    law: str = 'hrbr_fuzzy',
    log_dir: Path | None = None,
    verbose: bool = False,
    stages: bool = False,
    variant: str = '',
    block_s: float = BLOCK_S,
) -> dict[str, object]:
    """Measure the controller's and the echo baseline's latency; return the result dict.

    Args:
        phase_s: length of the 50 Hz and the short 1 kHz phase [s].
        duration_s: length of the sustained 1 kHz phase (drop count) [s].
        course: course the odometry follows and the controller tracks.
        law: the controller's law.
        log_dir: where the node logs go (a temporary folder if None).
        verbose: print progress to stderr.
        stages: run the controller instrumented (``bench/controller_stages.py``) and add,
            per phase, where its time went beside the round trips (``stages``).
        variant: ``controller_stages.py`` variants (``gc_off``, ``gc_freeze``,
            ``no_diagnostics``), comma-separated; implies ``stages``.
        block_s: the 50 Hz and 1 kHz phases alternate between the two nodes in blocks of
            this length [s] (0 = all of a phase to the echo node, then to the controller).

    Returns:
        ``{'benchmark': 'loop_latency', 'phases': [...], 'ratios': {...}, 'targets': {...}}``.

    Raises:
        HrbrFuzzyNavError: a node failed to start or connect.
    """
    from hrbr_fuzzy_nav.closed_loop import NodeProcess, ros_environment, stop_process  # noqa: PLC0415
    from hrbr_fuzzy_nav.control.settings import ControllerSettings  # noqa: PLC0415
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415
    from hrbr_fuzzy_nav.ros_domain import reserve_domain_id  # noqa: PLC0415

    phases = (
        ('50hz', 50.0, phase_s),
        ('1khz', 1000.0, phase_s),
        ('1khz_sustained', 1000.0, duration_s),
    )
    counts = [max(2, round(rate * seconds)) for _, rate, seconds in phases]
    waypoints = load_course(course).waypoints
    length_m = float(np.sum(np.hypot(*np.diff(waypoints, axis=0).T)))
    step_m = min(0.04, 0.9 * length_m / sum(counts))  # never reach the end of the course
    pose_sets: list[FloatArray] = []
    start_m = 0.0
    for count in counts:
        pose_sets.append(course_poses(waypoints, count, start_m=start_m, step_m=step_m))
        start_m += count * step_m

    settings = ControllerSettings(
        law=law, course=course, control_rate=0.0, odom_timeout=10.0, cmd_vel_stamped=True
    )
    domain = reserve_domain_id()
    domain_id = domain.domain_id
    env = ros_environment(domain_id)
    temp = None
    if log_dir is None:
        temp = tempfile.TemporaryDirectory(prefix='loop_latency_')
        log_dir = Path(temp.name)
    nodes: list[NodeProcess] = []
    probe: Probe | None = None
    results: list[dict[str, object]] = []
    stages = stages or bool(variant)
    stage_paths = {
        'controller': log_dir / 'controller_stages.json',
        'echo': log_dir / 'echo_stages.json',
    }
    controller_parameters: dict[str, object] = {
        'law': law,
        'course': course,
        'control_rate': 0.0,
        'odom_timeout': settings.odom_timeout,
        'cmd_vel_stamped': True,
    }
    matched: dict[str, list[tuple[list[int], dict[int, int]]]] = {'controller': [], 'echo': []}
    try:
        if stages:
            controller = _start_instrumented(
                controller_parameters, env, log_dir, stage_paths['controller'], variant
            )
        else:
            controller = NodeProcess.start(
                'hrbr_controller', controller_parameters, env=env, log_dir=log_dir
            )
        nodes.append(controller)
        echo = _start_echo(
            {**env, 'HRBR_STAGES_OUT': str(stage_paths['echo'])} if stages else env, log_dir
        )
        nodes.append(echo)
        controller.wait_for('law ', timeout_s=60.0)
        echo.wait_for(ECHO_READY, timeout_s=60.0)
        probe = Probe(domain_id)
        for target in TARGETS:
            probe.wait_connected(target)
        by_target = _run_phases(
            probe, phases, pose_sets, block_s=block_s, sustained='1khz_sustained', verbose=verbose
        )
        for target in TARGETS:
            runs = by_target[target]
            sent_sets = [sent for _, _, _, sent, _ in runs]
            if target == 'controller':
                expected = expected_commands(pose_sets, sent_sets, settings)
            else:
                expected = [[float(v) for v in sent] for sent in sent_sets]
            for (label, rate, achieved, sent, received), want in zip(runs, expected, strict=True):
                if stages:
                    index, latency = matched_latencies(sent, received, want, echo=target == 'echo')
                    received_ns = {
                        sent[i]: sent[i] + int(d) for i, d in zip(index, latency, strict=True)
                    }
                    matched[target].append((sent, received_ns))
                results.append(
                    _phase_result(
                        target=target,
                        label=label,
                        rate_hz=rate,
                        achieved_hz=achieved,
                        sent_ns=sent,
                        received=received,
                        expected=want,
                        echo=target == 'echo',
                    )
                )
    finally:
        if probe is not None:
            probe.close()
        for node in nodes:
            stop_process(node.process, timeout_s=5.0)
        stage_records = {target: _read_stages(path) for target, path in stage_paths.items()}
        domain.release()
        if temp is not None:
            temp.cleanup()
    summary = _summarise(results, course=course, law=law, phase_s=phase_s, duration_s=duration_s)
    if stages:
        summary['variant'] = variant
        summary['stages'] = {
            target: _attribute_phases(records, phases, matched[target])
            for target, records in stage_records.items()
            if records is not None
        }
    return summary


Run = tuple[str, float, float, list[int], list[tuple[int, int, int, float]]]
"""One phase of one node: label, rate, achieved rate, send stamps, received commands."""


def _run_phases(
    probe: Probe,
    phases: Sequence[tuple[str, float, float]],
    pose_sets: Sequence[FloatArray],
    *,
    block_s: float,
    sustained: str,
    verbose: bool,
) -> dict[str, list[Run]]:
    """Send each phase's poses to both nodes; return each node's phases in order.

    The nodes share a machine whose load changes from second to second, so each phase except
    ``sustained`` alternates between them in blocks of ``block_s`` (the first node of each
    block alternates too): both see the same load, and their ratio compares like with like.
    ``sustained`` (the drop count over a long stretch) goes to each node in one piece.
    """
    runs: dict[str, list[Run]] = {target: [] for target in TARGETS}
    for (label, rate, _), poses in zip(phases, pose_sets, strict=True):
        whole = label == sustained or block_s <= 0.0
        block = len(poses) if whole else max(1, round(rate * block_s))
        sent: dict[str, list[int]] = {target: [] for target in TARGETS}
        received: dict[str, list[tuple[int, int, int, float]]] = {t: [] for t in TARGETS}
        rates: dict[str, list[float]] = {target: [] for target in TARGETS}
        for number, start in enumerate(range(0, len(poses), block)):
            for target in TARGETS if whole or number % 2 == 0 else TARGETS[::-1]:
                if verbose and start == 0:
                    print(f'{target}: {label} ({len(poses)} messages)', file=sys.stderr)
                got = probe.run_phase(target, poses[start : start + block], rate)
                sent[target] += got[0]
                received[target] += got[1]
                rates[target].append(got[2])
        for target in TARGETS:
            achieved = float(np.mean(rates[target]))
            runs[target].append((label, rate, achieved, sent[target], received[target]))
    return runs


def _start_instrumented(
    parameters: dict[str, object],
    env: dict[str, str],
    log_dir: Path,
    stages_path: Path,
    variant: str,
) -> NodeProcess:
    """Start ``bench/controller_stages.py`` (the instrumented controller) like the node."""
    import subprocess  # noqa: PLC0415

    from hrbr_fuzzy_nav.closed_loop import NodeProcess, node_command  # noqa: PLC0415

    script = Path(__file__).resolve().with_name('controller_stages.py')
    command = [sys.executable, str(script), *node_command('hrbr_controller', parameters)[1:]]
    env = {**env, 'HRBR_STAGES_OUT': str(stages_path), 'HRBR_STAGES_VARIANT': variant}
    log_path = log_dir / 'hrbr_controller.log'
    with log_path.open('wb') as log:
        process = subprocess.Popen(
            command, env=env, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL
        )
    return NodeProcess('hrbr_controller', process, log_path)


def _read_stages(path: Path) -> dict[str, object] | None:
    if not path.exists():
        return None
    records: dict[str, object] = json.loads(path.read_text(encoding='utf-8'))
    return records


def _attribute_phases(
    records: dict[str, object],
    phases: Sequence[tuple[str, float, float]],
    matched: Sequence[tuple[list[int], dict[int, int]]],
) -> dict[str, object]:
    """Per phase, :func:`controller_stages.attribute` of one node's stamps."""
    attribute = _stages_module().attribute
    return {
        label: attribute(records, received_ns, sent)
        for (label, _, _), (sent, received_ns) in zip(phases, matched, strict=True)
    }


def _start_echo(env: dict[str, str], log_dir: Path) -> NodeProcess:
    """Start this script as the echo node (``--echo-node``) with its output in ``log_dir``."""
    import subprocess  # noqa: PLC0415

    from hrbr_fuzzy_nav.closed_loop import NodeProcess  # noqa: PLC0415

    log_path = log_dir / 'latency_echo.log'
    with log_path.open('wb') as log:
        process = subprocess.Popen(
            [sys.executable, str(Path(__file__).resolve()), '--echo-node'],
            env=env,
            stdout=log,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
        )
    return NodeProcess('latency_echo', process, log_path)


def _summarise(
    results: list[dict[str, object]], *, course: str, law: str, phase_s: float, duration_s: float
) -> dict[str, object]:
    by_key = {(str(r['target']), str(r['phase'])): r for r in results}
    ratios: dict[str, float] = {}
    for phase in ('50hz', '1khz', '1khz_sustained'):
        controller, echo = by_key[('controller', phase)], by_key[('echo', phase)]
        for stat in ('p50_ms', 'p99_ms'):
            c, e = float(controller[stat]), float(echo[stat])  # type: ignore[arg-type]
            ratios[f'{phase}_{stat}'] = c / e if e > 0 else float('nan')
    p99_50 = float(by_key[('controller', '50hz')]['p99_ms'])  # type: ignore[arg-type]
    sustained = by_key[('controller', '1khz_sustained')]
    lost = int(sustained['dropped'])  # type: ignore[call-overload]
    targets = {
        'p99_50hz_below_2ms': {
            'value': p99_50,
            'target': f'< {P99_TARGET_50HZ_MS} ms',
            'met': p99_50 < P99_TARGET_50HZ_MS,
        },
        **{
            f'p99_ratio_{phase}': {
                'value': ratios[f'{phase}_p99_ms'],
                'target': f'≤ ×{P99_RATIO_TARGET} of the echo node',
                'met': ratios[f'{phase}_p99_ms'] <= P99_RATIO_TARGET,
            }
            for phase in ('50hz', '1khz')
        },
        'no_drop_1khz_sustained': {
            'value': lost,
            'target': f'{DROP_TARGET} dropped over {duration_s:g} s',
            'met': lost == DROP_TARGET and int(sustained['unexplained']) == 0,  # type: ignore[call-overload]
        },
    }
    return {
        'benchmark': 'loop_latency',
        'course': course,
        'law': law,
        'phase_s': phase_s,
        'duration_s': duration_s,
        'baseline': 'echo node (rclpy relay, same spin loop) round trip',
        'phases': results,
        'ratios': ratios,
        'targets': targets,
    }


def _print_text(result: dict[str, object]) -> None:
    print(f'course {result["course"]}, law {result["law"]}')
    phases = result['phases']
    assert isinstance(phases, list)  # noqa: S101
    for r in phases:
        print(
            f'{r["target"]:10s} {r["phase"]:15s} sent {r["sent"]:6d} recv {r["received"]:6d} '
            f'dropped {r["dropped"]} unexplained {r["unexplained"]} '
            f'rate {r["achieved_rate_hz"]:7.1f} Hz  p50 {r["p50_ms"]:.3f} ms  '
            f'p99 {r["p99_ms"]:.3f} ms  max {r["max_ms"]:.3f} ms'
        )
    ratios = result['ratios']
    assert isinstance(ratios, dict)  # noqa: S101
    for key, value in ratios.items():
        print(f'controller / echo {key}: x{value:.2f}')
    targets = result['targets']
    assert isinstance(targets, dict)  # noqa: S101
    for name, t in targets.items():
        print(f'{name}: {t["value"]} (target {t["target"]}) {"met" if t["met"] else "MISSED"}')
    stages = result.get('stages')
    if isinstance(stages, dict):
        print(f'stages [us] (controller variant: {result.get("variant") or "none"}):')
        for target, by_phase in stages.items():
            for phase, attribution in by_phase.items():
                print(f'  {target} {phase}: {json.dumps(attribution)}')


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and print (``--json``: one JSON line); return 0 if the targets are met, else 1."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--phase', type=float, default=5.0, help='50 Hz / 1 kHz phase [s]')
    parser.add_argument('--duration', type=float, default=10.0, help='sustained 1 kHz [s]')
    parser.add_argument('--course', default='course2_c')
    parser.add_argument('--law', default='hrbr_fuzzy')
    parser.add_argument('--json', action='store_true', help='print one JSON line only')
    parser.add_argument(
        '--stages', action='store_true', help='instrumented controller: where its time goes'
    )
    parser.add_argument(
        '--block',
        type=float,
        default=BLOCK_S,
        help='alternate the nodes in blocks of this many seconds (0: one node, then the other)',
    )
    parser.add_argument(
        '--variant',
        default='',
        help='instrumented variants: gc_off, gc_freeze, no_diagnostics, gc_auto',
    )
    parser.add_argument('--echo-node', action='store_true', help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.echo_node:
        return run_echo_node()
    result = measure_loop_latency(
        phase_s=args.phase,
        duration_s=args.duration,
        course=args.course,
        law=args.law,
        verbose=not args.json,
        stages=args.stages,
        variant=args.variant,
        block_s=args.block,
    )
    if args.json:
        print(json.dumps(result))
    else:
        _print_text(result)
    targets = result['targets']
    assert isinstance(targets, dict)  # noqa: S101
    return 0 if all(t['met'] for t in targets.values()) else 1


if __name__ == '__main__':
    raise SystemExit(main())
