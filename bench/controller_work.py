"""The controller node's own work per odometry message, in process, against the echo relay's.

``bench/loop_latency.py`` measures round trips across processes; this splits out the part the
controller adds: what :class:`~hrbr_fuzzy_nav.ros.controller_node.ControllerNode` does for one
odometry message before its command's ``publish`` returns (conversion, supervisor, segment
tracker, law, the stamped command), timed around the node's own methods with no DDS in
between, against the echo node's relay (a new TwistStamped stamped with the node clock,
three fields, publish) in the same process and the same run. Each time runs from the
handler's call to the return of its command's ``publish`` (the controller's diagnostics,
published after the command, are not in it).

Two regimes, because they differ by ×5-10 on this machine: *warm* (messages back to back, the
1 kHz case) and *idle-spaced* (``--idle`` s of sleep before each message, the 50 Hz case: the
caches and the core's state are cold when the message arrives, which is what a 50 Hz round
trip pays).

Usage: ``.venv/bin/python bench/controller_work.py [--law hrbr_fuzzy] [--messages 1000]
[--idle 0.02] [--json]``
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
import sys
import time
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Callable

    from nav_msgs.msg import Odometry

__all__ = ['main', 'measure_controller_work']


def _course_poses() -> Callable[..., Any]:
    """``course_poses`` of ``bench/loop_latency.py`` (the poses that bench sends)."""
    import importlib.util  # noqa: PLC0415

    path = Path(__file__).resolve().with_name('loop_latency.py')
    spec = importlib.util.spec_from_file_location('bench_loop_latency_poses', path)
    assert spec is not None and spec.loader is not None  # noqa: S101, PT018
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    poses: Callable[..., Any] = module.course_poses
    return poses


def _odometry_messages(count: int, course: str) -> list[Odometry]:
    from nav_msgs.msg import Odometry  # noqa: PLC0415

    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415

    course_poses = _course_poses()

    waypoints = load_course(course).waypoints
    start_ns = time.time_ns()
    messages = []
    for i, (x, y, yaw) in enumerate(course_poses(waypoints, count, start_m=0.0, step_m=0.02)):
        msg = Odometry()
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(
            start_ns + i * 1_000_000, 1_000_000_000
        )
        msg.pose.pose.position.x = float(x)
        msg.pose.pose.position.y = float(y)
        msg.pose.pose.orientation.z = math.sin(float(yaw) / 2.0)
        msg.pose.pose.orientation.w = math.cos(float(yaw) / 2.0)
        messages.append(msg)
    return messages


class _PublishClock:
    """Wraps a publisher's ``publish``: when the last command publish returned [ns]."""

    def __init__(self, publisher: Any) -> None:  # noqa: ANN401 - an rclpy Publisher
        self.returned_ns = 0
        self._publish = publisher.publish
        publisher.publish = self

    def __call__(self, msg: object) -> None:
        self._publish(msg)
        self.returned_ns = time.perf_counter_ns()


def _time_each(
    handle: Callable[[Odometry], None],
    published: _PublishClock,
    messages: list[Odometry],
    idle_s: float,
) -> list[float]:
    """Microseconds from calling ``handle`` to its command's publish returning, per message."""
    out = []
    for msg in messages:
        if idle_s > 0.0:
            time.sleep(idle_s)
        start = time.perf_counter_ns()
        handle(msg)
        out.append((published.returned_ns - start) * 1e-3)
    return out


def _stats(values: list[float]) -> dict[str, float]:
    array = np.asarray(values, dtype=np.float64)
    return {
        'p50_us': round(float(np.percentile(array, 50)), 2),
        'p99_us': round(float(np.percentile(array, 99)), 2),
    }


def measure_controller_work(
    *, law: str = 'hrbr_fuzzy', messages: int = 1000, idle_s: float = 0.02, rounds: int = 2
) -> dict[str, object]:
    """Time the controller's per-message work and the echo relay's, warm and idle-spaced.

    Each round times ``messages`` back to back and ``messages // 4`` with ``idle_s`` of sleep
    before each, for both handlers in turn; the round with the smaller p50 is kept.

    Returns:
        ``{'benchmark': 'controller_work', 'law', 'results': {regime: {handler: stats}},
        'ratios': {regime: controller p50 / echo p50}}``.
    """
    from geometry_msgs.msg import TwistStamped  # noqa: PLC0415
    import rclpy  # noqa: PLC0415

    from hrbr_fuzzy_nav.ros import controller_node  # noqa: PLC0415
    from hrbr_fuzzy_nav.ros_domain import reserve_domain_id  # noqa: PLC0415

    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    domain = reserve_domain_id()
    parameters = {
        'law': law,
        'course': 'course2_c',
        'control_rate': '0.0',
        'odom_timeout': '10.0',
        'cmd_vel_stamped': 'true',
    }
    args = ['--ros-args'] + [a for k, v in parameters.items() for a in ('-p', f'{k}:={v}')]
    rclpy.init(args=args, domain_id=domain.domain_id)
    try:
        node = controller_node.ControllerNode()
        echo_publisher = node.create_publisher(TwistStamped, 'echo/cmd', 10)

        def echo(msg: Odometry) -> None:  # bench/loop_latency.py's relay
            out = TwistStamped()
            out.header.stamp = node.get_clock().now().to_msg()
            out.twist.linear.x = msg.pose.pose.position.x
            out.twist.linear.y = float(msg.header.stamp.sec)
            out.twist.linear.z = float(msg.header.stamp.nanosec)
            echo_publisher.publish(out)

        handlers: dict[str, tuple[Callable[[Odometry], None], _PublishClock]] = {
            'controller': (node._handle_odometry, _PublishClock(node._cmd_pub)),
            'echo': (echo, _PublishClock(echo_publisher)),
        }
        total = rounds * (messages + messages // 4) * len(handlers) + 1
        stream = iter(_odometry_messages(total, 'course2_c'))
        node._handle_odometry(next(stream))
        best: dict[str, dict[str, dict[str, float]]] = {'warm': {}, 'idle': {}}
        for _ in range(rounds):
            for regime, count, idle in (
                ('warm', messages, 0.0),
                ('idle', messages // 4, idle_s),
            ):
                for name, (handle, published) in handlers.items():
                    batch = [next(stream) for _ in range(count)]
                    stats = _stats(_time_each(handle, published, batch, idle))
                    kept = best[regime].get(name)
                    if kept is None or stats['p50_us'] < kept['p50_us']:
                        best[regime][name] = stats
        node.destroy_node()  # type: ignore[no-untyped-call]
    finally:
        rclpy.try_shutdown()
        domain.release()
    ratios = {
        regime: round(by['controller']['p50_us'] / by['echo']['p50_us'], 2)
        for regime, by in best.items()
    }
    return {
        'benchmark': 'controller_work',
        'law': law,
        'messages': messages,
        'idle_s': idle_s,
        'results': best,
        'ratios': ratios,
    }


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--law', default='hrbr_fuzzy')
    parser.add_argument('--messages', type=int, default=1000)
    parser.add_argument('--idle', type=float, default=0.02, help='sleep before each message [s]')
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args(argv)
    result = measure_controller_work(law=args.law, messages=args.messages, idle_s=args.idle)
    if args.json:
        print(json.dumps(result))
        return 0
    results = result['results']
    assert isinstance(results, dict)  # noqa: S101
    for regime, by in results.items():
        print(
            f'{regime}: controller {by["controller"]["p50_us"]} us '
            f'(p99 {by["controller"]["p99_us"]}), echo relay {by["echo"]["p50_us"]} us '
            f'(p99 {by["echo"]["p99_us"]}), ratio x{result["ratios"][regime]}'  # type: ignore[index]
        )
    return 0


if __name__ == '__main__':
    sys.exit(main())
