"""hrbr_controller as a real process over DDS: commands, stops, parameters, shutdown."""

from __future__ import annotations

import json
import math
import signal
import time
from typing import TYPE_CHECKING, Any

from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry, Path
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from std_srvs.srv import Trigger

from hrbr_fuzzy_nav.resources import config_dir

if TYPE_CHECKING:
    from test.integration.conftest import RosGraph

pytestmark = pytest.mark.ros

LATCHED = QoSProfile(
    depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE
)
READY = 'law '


def _odometry(t_s: float, x: float, y: float, yaw: float) -> Odometry:
    msg = Odometry()
    msg.header.stamp.sec = int(t_s)
    msg.header.stamp.nanosec = round((t_s - int(t_s)) * 1e9)
    msg.header.frame_id = 'odom'
    msg.pose.pose.position.x = x
    msg.pose.pose.position.y = y
    msg.pose.pose.orientation.z = math.sin(yaw / 2)
    msg.pose.pose.orientation.w = math.cos(yaw / 2)
    return msg


class Probe:
    """Publishes odometry to the controller and collects what it sends back."""

    def __init__(self, graph: RosGraph) -> None:
        self.graph = graph
        node = graph.node
        self.commands: list[tuple[float, Twist]] = []
        self.statuses: list[dict[str, Any]] = []
        self.paths: list[Path] = []
        self.odom = node.create_publisher(Odometry, 'odometry/filtered', 100)
        node.create_subscription(
            Twist, 'cmd_vel', lambda m: self.commands.append((time.monotonic(), m)), 1000
        )
        node.create_subscription(
            String,
            '/hrbr_controller/status',
            lambda m: self.statuses.append(json.loads(m.data)),  # type: ignore[attr-defined]
            LATCHED,
        )
        node.create_subscription(Path, '/hrbr_controller/course', self.paths.append, LATCHED)

    def connected(self) -> bool:
        return self.odom.get_subscription_count() > 0 and bool(self.statuses)

    def drive(self, n: int, *, t0_s: float = 0.0, y: float = 0.0, rate_hz: float = 50.0) -> int:
        """Publish poses moving along +x at 2 m/s, ``y`` off the line, at ``rate_hz``.

        At least ``n``, and more until the controller has answered one: messages sent before
        its subscription has matched this publisher are lost, a loaded machine matches late.

        Returns:
            How many poses were published.
        """
        waiting = len(self.statuses)
        deadline = time.monotonic() + 30.0
        k = 0
        while k < n or not any(s['state'] != 'waiting' for s in self.statuses[waiting:]):
            assert time.monotonic() < deadline, f'no answer to {k} poses: {self.statuses[-1:]}'
            t_s = t0_s + k / rate_hz
            self.odom.publish(_odometry(t_s, 2.0 * t_s, y, 0.0))
            self.graph.spin_for(1.0 / rate_hz)
            k += 1
        return k

    def moving(self) -> list[Twist]:
        return [m for _, m in self.commands if m.linear.x != 0.0]

    def state(self) -> str:
        return str(self.statuses[-1]['state']) if self.statuses else ''


def _set(graph: RosGraph, **values: object) -> Any:  # noqa: ANN401 - rcl_interfaces result
    params = []
    for name, value in values.items():
        if isinstance(value, bool):
            pv = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
        elif isinstance(value, float):
            pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
        else:
            pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=str(value))
        params.append(Parameter(name=name, value=pv))
    request = SetParameters.Request(parameters=params)
    return graph.call_idempotent(
        SetParameters, '/hrbr_controller/set_parameters', request
    ).results[0]


@pytest.fixture
def controller(ros_graph: RosGraph) -> Probe:
    ros_graph.start(
        'hrbr_controller', {'law': 'hrbr_fuzzy', 'course': 'line_offset_1m'}, ready=READY
    )
    probe = Probe(ros_graph)
    assert ros_graph.spin_until(probe.connected, timeout_s=20.0), 'controller not discovered'
    return probe


def test_tracks_odometry_and_publishes_the_course(ros_graph: RosGraph, controller: Probe) -> None:
    assert controller.state() == 'waiting'
    assert ros_graph.spin_until(lambda: bool(controller.paths), timeout_s=5.0)
    assert [(p.pose.position.x, p.pose.position.y) for p in controller.paths[-1].poses] == [
        (0.0, 0.0),
        (5.0, 0.0),
    ]
    controller.drive(10, y=0.5)  # 0.5 m left of the line: dist_err_line = -0.5 m
    assert ros_graph.spin_until(lambda: len(controller.moving()) >= 9, timeout_s=10.0)
    moving = controller.moving()
    assert all(m.linear.x == 2.0 for m in moving)
    assert all(m.angular.z < 0.0 for m in moving), 'left of the line: turn clockwise'
    assert controller.state() == 'running'


def test_stale_odometry_stops_the_robot_in_time(ros_graph: RosGraph, controller: Probe) -> None:
    controller.drive(10)
    last_odom = time.monotonic()
    assert ros_graph.spin_until(lambda: controller.state() == 'stopped', timeout_s=3.0)

    def zeros() -> list[float]:
        return [t for t, m in controller.commands if t > last_odom and m.linear.x == 0.0]

    assert ros_graph.spin_until(lambda: len(zeros()) >= 3, timeout_s=5.0), (
        f'{len(zeros())} zero commands after the odometry stopped: the stop is sent 3 times'
    )
    delay_s = zeros()[0] - last_odom
    # odom_timeout 0.5 s + one watchdog period 0.05 s, plus scheduling slack for a loaded CI.
    assert delay_s < 0.5 + 0.05 + 0.1, f'stopped {delay_s:.3f} s after the last odometry'
    assert 'odometry timeout' in controller.statuses[-1]['reason']


def test_bad_odometry_never_produces_a_nan_and_is_logged_once(
    ros_graph: RosGraph, controller: Probe
) -> None:
    controller.drive(5)
    for k in range(10):
        bad = _odometry(1.0 + k * 0.02, math.nan, 0.0, 0.0)
        controller.odom.publish(bad)
        zero_q = _odometry(1.01 + k * 0.02, 1.0, 0.0, 0.0)
        zero_q.pose.pose.orientation.w = 0.0
        controller.odom.publish(zero_q)
        ros_graph.spin_for(0.02)
    # The last message is bad: the controller ends stopped, its stop the last command.
    assert ros_graph.spin_until(
        lambda: controller.state() == 'stopped' and controller.commands[-1][1].linear.x == 0.0,
        timeout_s=10.0,
    ), f'not stopped: {controller.statuses[-1:]}'
    assert ros_graph.wait_for_log('hrbr_controller', 'bad odometry ignored', timeout_s=10.0)
    assert all(
        math.isfinite(m.linear.x) and math.isfinite(m.angular.z) for _, m in controller.commands
    )
    log = ros_graph.nodes['hrbr_controller'].log_tail(200)
    assert log.count('bad odometry ignored') == 1, log


def test_live_parameters_are_validated_and_applied(ros_graph: RosGraph, controller: Probe) -> None:
    refused = _set(ros_graph, law='pid')
    assert not refused.successful
    assert 'law must be one of hrbr_fuzzy, pure_pursuit' in refused.reason
    out_of_range = _set(ros_graph, linear_velocity=5.0)
    assert not out_of_range.successful
    bad_course = _set(ros_graph, course='no_such_course')
    assert not bad_course.successful
    assert 'no_such_course' in bad_course.reason
    accepted = _set(ros_graph, law='pure_pursuit', course='step_3m')
    assert accepted.successful
    assert ros_graph.spin_until(
        lambda: (
            controller.statuses[-1].get('course') == 'step_3m'
            and controller.statuses[-1].get('law') == 'pure_pursuit'
        ),
        timeout_s=5.0,
    )
    assert ros_graph.spin_until(lambda: len(controller.paths) >= 2, timeout_s=5.0)
    assert len(controller.paths[-1].poses) == 4


def test_completion_and_sigint_stop_the_robot(ros_graph: RosGraph, controller: Probe) -> None:
    controller.drive(10, t0_s=2.4)  # x from 4.8 m to past the end of the 5 m line
    assert ros_graph.spin_until(lambda: controller.state() == 'complete', timeout_s=5.0)
    assert controller.commands[-1][1].linear.x == 0.0
    n = len(controller.commands)
    process = ros_graph.nodes['hrbr_controller'].process
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=20) == 0
    assert ros_graph.spin_until(lambda: len(controller.commands) > n, timeout_s=5.0), (
        'a stop is sent on shutdown'
    )
    assert all(m.linear.x == 0.0 for _, m in controller.commands[n:])
    assert ros_graph.spin_until(lambda: controller.state() == 'stopped', timeout_s=5.0)
    assert 'SIGINT' in controller.statuses[-1]['reason']


def test_an_invalid_start_up_parameter_exits_2(ros_graph: RosGraph) -> None:
    node = ros_graph.start('hrbr_controller', {'course': 'no_such_course'})
    assert node.process.wait(timeout=60) == 2
    assert 'error: course: ' in node.log_tail()
    assert 'Traceback' not in node.log_tail()


def test_the_jackal_jazzy_parameter_file_drives_a_namespaced_robot(ros_graph: RosGraph) -> None:
    ros_graph.start(
        'hrbr_controller',
        {},
        ready=READY,
        ros_args=(
            '-r',
            '__ns:=/j100_0000',
            '--params-file',
            str(config_dir() / 'jackal_jazzy.yaml'),
        ),
    )
    node = ros_graph.node
    odom = node.create_publisher(Odometry, '/j100_0000/platform/odom/filtered', 10)
    got: list[TwistStamped] = []
    node.create_subscription(TwistStamped, '/j100_0000/cmd_vel', got.append, 100)
    assert ros_graph.spin_until(lambda: odom.get_subscription_count() > 0, timeout_s=20.0)
    start = node.create_client(Trigger, '/j100_0000/hrbr_controller/start')  # autostart: false
    assert start.wait_for_service(timeout_sec=10.0)
    started = start.call_async(Trigger.Request())
    assert ros_graph.spin_until(started.done, timeout_s=10.0)
    assert started.result().success
    k = 0

    def answered() -> bool:  # one pose per 20 ms until five are answered
        nonlocal k
        odom.publish(_odometry(k * 0.02, 0.04 * k, 0.0, 0.0))
        k += 1
        return ros_graph.spin_until(lambda: len(got) >= 5, timeout_s=0.02)

    assert ros_graph.spin_until(answered, timeout_s=30.0), f'{len(got)} answers to {k} poses'
    assert got[-1].header.frame_id == 'base_link'
    # The preset ramps the speed over 0.5 m (0.5 s at 2 m/s) from the first pose: pose j
    # (0.02 j s in) is answered with v = min(2, 2 · 0.02 j / 0.5) = min(2, 0.08 j) m/s.
    speeds = [msg.twist.linear.x for msg in got]
    assert speeds == sorted(speeds), speeds
    steps = [v / 0.08 for v in speeds if v < 2.0]
    assert all(abs(j - round(j)) < 1e-6 and 0 <= round(j) < k for j in steps), (speeds, k)
    assert 0.0 < speeds[-1] <= 2.0
