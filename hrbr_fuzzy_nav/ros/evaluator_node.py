"""``hrbr_evaluator``: record a run as a rosbag2 (MCAP) bag and score it with the one score().

Subscribes (serialized, so nothing is decoded or re-encoded) to the odometry, the command,
the controller's course and status and ``/clock``, and writes them with
:class:`~hrbr_fuzzy_nav.evaluation.recorder.BagRecorder`. Recording stops when the controller's
status says ``complete`` or at ``time_limit`` (simulated/odometry time since the first odometry
message); then the bag is closed, scored from disk by
:func:`~hrbr_fuzzy_nav.evaluation.bag_score.score_bag` (the same code that scores a bag from a real
robot) and ``score.json`` (and ``score.png`` with ``plot``) is written beside it. On SIGINT or
SIGTERM the bag is closed readable and ``score.json`` marks the run incomplete.

A status ``aborted`` (the controller's geofence) also ends the recording; ``score.json`` then
says ``aborted: true`` with the controller's reason. With ``course_frame: start_pose`` the run
is scored against the placement the controller recorded in its status (else the one that puts
the course's start on the first odometry), and ``score.json`` holds it (``placement``).
"""

from __future__ import annotations

import datetime
import json
import math
from pathlib import Path
import sys
import time
from typing import TYPE_CHECKING

from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry
from nav_msgs.msg import Path as PathMsg
import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from hrbr_fuzzy_nav.errors import HrbrFuzzyNavError, InputError
from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder
from hrbr_fuzzy_nav.evaluation.settings import EVALUATOR_SETTINGS_SCHEMA
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.geometry.placement import (
    IDENTITY,
    place_course,
    pose_to_mapping,
)
from hrbr_fuzzy_nav.params import resolve_speed
from hrbr_fuzzy_nav.plotting import plot_runs
from hrbr_fuzzy_nav.ros.conversions import twist_to_command
from hrbr_fuzzy_nav.ros.parameters import declare_settings, parameter_values
from hrbr_fuzzy_nav.ros.spin import StopRequested, spin, stop_on_signals

if TYPE_CHECKING:
    from collections.abc import Callable


__all__ = ['EvaluatorNode', 'main']


LATCHED = QoSProfile(
    depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE
)
STREAM = QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE)
STOP_WAIT_S = 5.0
"""After a complete or aborted status, how long [s] the recorder waits for the stop command."""


class EvaluatorNode(Node):
    """The evaluator node (module docstring)."""

    def __init__(self) -> None:
        super().__init__('hrbr_evaluator')
        declare_settings(self, EVALUATOR_SETTINGS_SCHEMA)
        self.values = parameter_values(self, EVALUATOR_SETTINGS_SCHEMA)
        try:
            self.course = load_course(str(self.values['course']))  # fail fast on a bad course
        except InputError as err:
            msg = f'course: {err}'
            raise type(err)(msg) from None
        requested = float(self.values['linear_velocity'])
        self.speed_mps = resolve_speed(
            requested if requested > 0.0 else None, course=self.course, option='linear_velocity'
        )
        self.bag_path = self._bag_path()
        stamped = bool(self.values['cmd_vel_stamped'])
        cmd_type = TwistStamped if stamped else Twist
        topics = {
            self._resolve(str(self.values['odom_topic'])): (
                Odometry,
                'nav_msgs/msg/Odometry',
                STREAM,
            ),
            self._resolve(str(self.values['cmd_topic'])): (
                cmd_type,
                f'geometry_msgs/msg/{cmd_type.__name__}',
                STREAM,
            ),
            self._resolve(str(self.values['status_topic'])): (
                String,
                'std_msgs/msg/String',
                LATCHED,
            ),
            self._resolve(str(self.values['course_topic'])): (
                PathMsg,
                'nav_msgs/msg/Path',
                LATCHED,
            ),
            '/clock': (Clock, 'rosgraph_msgs/msg/Clock', STREAM),
        }
        self.recorder: BagRecorder = BagRecorder(
            self.bag_path, topics={topic: spec[1] for topic, spec in topics.items()}
        )
        self.odom_topic = self._resolve(str(self.values['odom_topic']))
        self.cmd_topic = self._resolve(str(self.values['cmd_topic']))
        self.last_command_is_stop = False
        """The last command recorded is zero (the controller's stop)."""
        self.status_topic = self._resolve(str(self.values['status_topic']))
        self.done_reason = ''
        self.abort_reason = ''
        self.placement = IDENTITY
        self._first_odom_ns: int | None = None
        self._subscriptions_by_topic = {
            topic: self.create_subscription(
                msg_type, topic, self._make_callback(topic, msg_type), qos, raw=True
            )
            for topic, (msg_type, _, qos) in topics.items()
        }
        self._unmatched = set(self._subscriptions_by_topic)
        self._match_timer = self.create_timer(0.02, self._log_matches)
        self.get_logger().info(f'recording to {self.bag_path}')

    def _log_matches(self) -> None:
        """Log once per topic when a publisher is matched (``matched <topic>``).

        ``hrbr-nav closed-loop`` waits for ``matched <cmd topic>`` before it starts the
        simulator, so no command is published before the recorder hears it.
        """
        for topic in sorted(self._unmatched):
            if self._subscriptions_by_topic[topic].get_publisher_count() > 0:
                self._unmatched.discard(topic)
                self.get_logger().info(f'matched {topic}')
        if not self._unmatched:
            self.destroy_timer(self._match_timer)

    def _resolve(self, topic: str) -> str:
        return self.resolve_topic_name(topic)

    def _bag_path(self) -> Path:
        given = str(self.values['bag_path'])
        if given:
            return Path(given)
        stamp = datetime.datetime.now(tz=datetime.timezone.utc).strftime('%Y%m%dT%H%M%S')
        law = str(self.values['law']) or 'run'
        return Path('runs') / f'{self.course.name}_{law}_{stamp}'

    def _make_callback(self, topic: str, msg_type: type) -> Callable[[bytes], None]:
        def callback(data: bytes) -> None:
            if self.recorder.closed:
                return
            now_ns = self.get_clock().now().nanoseconds
            self.recorder.write(topic, now_ns if now_ns > 0 else time.time_ns(), data)
            if topic == self.odom_topic:
                self._check_time_limit(deserialize_message(data, msg_type))
            elif topic == self.cmd_topic:
                command = twist_to_command(deserialize_message(data, msg_type))
                self.last_command_is_stop = (
                    command.linear_vel == 0.0 and command.angular_vel == 0.0
                )
            elif topic == self.status_topic:
                status = json.loads(deserialize_message(data, msg_type).data)
                state = status.get('state')
                if state == 'aborted' and not self.abort_reason:
                    self.abort_reason = str(status.get('reason', 'aborted'))
                    self.get_logger().warning(f'run aborted: {self.abort_reason}')
                if (
                    state in ('complete', 'aborted')
                    and not self.done_reason
                    and self.values['stop_on_complete']
                ):
                    self.done_reason = (
                        'course complete'
                        if state == 'complete'
                        else f'aborted: {self.abort_reason}'
                    )

        return callback

    def stop_recorded(self) -> bool:
        """Whether the run's end is in the bag: the stop after a complete or aborted status.

        The controller publishes the status, then its stop commands, on different topics, so
        the recorder can hear the status first; closing then would lose the stop (and the
        score's last command). A run ended by the time limit has no stop to wait for.
        """
        stopped_by_status = self.done_reason == 'course complete' or bool(self.abort_reason)
        return not stopped_by_status or self.last_command_is_stop

    def _check_time_limit(self, msg: Odometry) -> None:
        limit_s = float(self.values['time_limit'])
        stamp_ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        if self._first_odom_ns is None:
            self._first_odom_ns = stamp_ns
        if (
            not self.done_reason
            and limit_s > 0.0
            and (stamp_ns - self._first_odom_ns) * 1e-9 >= limit_s
        ):
            self.done_reason = f'time limit of {limit_s:g} s reached'

    def finish(self, *, interrupted: str = '') -> dict[str, object]:
        """Close the bag, score it from disk and write ``score.json``; return its content."""
        counts = dict(self.recorder.counts)
        self.recorder.close()
        result: dict[str, object] = {
            'bag': str(self.bag_path),
            'course': self.course.name,
            'law': str(self.values['law']),
            'speed_mps': self.speed_mps,
            'counts': counts,
            'stop_reason': interrupted or self.done_reason,
            'interrupted': bool(interrupted),
            'aborted': bool(self.abort_reason),
            'abort_reason': self.abort_reason,
            'course_frame': str(self.values['course_frame']),
        }
        try:
            from hrbr_fuzzy_nav.evaluation.bag_score import (  # noqa: PLC0415 - rosbags, mcap
                resolve_placement,
                score_bag,
            )

            score, bag = score_bag(
                self.bag_path,
                course=self.course,
                speed_mps=self.speed_mps,
                odom_topic=self.odom_topic,
                max_angular_velocity=float(self.values['max_angular_velocity']),
                far_point_k=float(self.values['far_point_k']),
                course_frame=str(self.values['course_frame']),
            )
            self.placement = resolve_placement(bag, self.course, str(self.values['course_frame']))
            result['placement'] = pose_to_mapping(self.placement)
            result.update(score.to_dict())
            if interrupted or self.abort_reason:
                result['completed'] = False
        except HrbrFuzzyNavError as err:
            result['error'] = str(err)
            result['completed'] = False
        (self.bag_path / 'score.json').write_text(
            json.dumps(result, indent=2, sort_keys=True, default=_json_default) + '\n',
            encoding='utf-8',
        )
        if bool(self.values['plot']) and 'error' not in result:
            self._plot()
        self.get_logger().info(_summary(result))
        return result

    def _plot(self) -> None:
        from hrbr_fuzzy_nav.evaluation.bag_plot import plot_run  # noqa: PLC0415 - only to plot
        from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag  # noqa: PLC0415 - rosbags, mcap

        run = plot_run(
            read_bag(self.bag_path, odom_topic=self.odom_topic),
            label=str(self.values['law']) or 'run',
        )
        course = place_course(self.course, self.placement)
        law = str(self.values['law']) or 'law not given'
        plot_runs(course, [run], self.bag_path / 'score.png', title=f'{self.course.name}: {law}')


def _json_default(value: object) -> object:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return str(value)


def _summary(result: dict[str, object]) -> str:
    if 'error' in result:
        return f'bag {result["bag"]}: not scored: {result["error"]}'
    return (
        f'bag {result["bag"]}: {result["course"]} completed={result["completed"]} '
        f'RMSE {result["rmse_m"]:.4f} m, max {result["max_error_m"]:.4f} m, '
        f'CCT {result["cct_s"]:.3f} s ({result["stop_reason"]})'
    )


def main(args: list[str] | None = None) -> int:
    """Record until the course is complete, the time limit, or SIGINT/SIGTERM; then score."""
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node: EvaluatorNode | None = None
    code = 0
    interrupted = ''
    try:
        with stop_on_signals():
            try:
                node = EvaluatorNode()
                evaluator = node
                spin(node, until=lambda: bool(evaluator.done_reason))
                # The controller's stop follows its final status on another topic: wait for it
                # (with a deadline), then take what is already queued before closing.
                spin(node, until=evaluator.stop_recorded, duration_s=STOP_WAIT_S)
                spin(node, duration_s=0.2)
            except StopRequested as stop:
                interrupted = f'interrupted by {stop}'
            except HrbrFuzzyNavError as err:
                print(f'error: {err}', file=sys.stderr)
                code = 2
    finally:  # signals are ignored from here on: the bag is always closed
        if node is not None:
            node.finish(interrupted=interrupted)
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def entry_point() -> None:
    """Console-script entry point."""
    sys.exit(main())
