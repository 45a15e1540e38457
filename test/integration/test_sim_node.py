"""jackal_sim as a real process over DDS: odometry rate, commands, lockstep, reset, bad input."""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from std_srvs.srv import Trigger

if TYPE_CHECKING:
    from test.integration.conftest import RosGraph

pytestmark = pytest.mark.ros

KINEMATIC = {'model': 'kinematic', 'odom_rate': 50.0}


def _stamp_s(msg: Odometry) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def _twist(v: float, w: float) -> Twist:
    msg = Twist()
    msg.linear.x = v
    msg.angular.z = w
    return msg


def _call(graph: RosGraph, srv_type: type, name: str, request: object) -> Any:  # noqa: ANN401
    client = graph.node.create_client(srv_type, name)
    assert client.wait_for_service(timeout_sec=10.0), f'{name} not available'
    future = client.call_async(request)
    assert graph.spin_until(future.done, timeout_s=10.0), f'{name} did not answer'
    return future.result()


def test_real_time_odometry_rate_and_command_response(ros_graph: RosGraph) -> None:
    ros_graph.start('jackal_sim', {**KINEMATIC, 'real_time_factor': 1.0}, ready='real-time')
    got: list[Odometry] = []
    ros_graph.node.create_subscription(Odometry, 'odometry/filtered', got.append, 100)
    assert ros_graph.spin_until(lambda: len(got) > 5, timeout_s=20.0), 'no odometry'
    # 100 messages (2 s at 50 Hz): the rate from their arrival times, however long they take.
    start_count, start_wall = len(got), time.monotonic()
    assert ros_graph.spin_until(lambda: len(got) >= start_count + 100, timeout_s=30.0)
    rate_hz = (len(got) - start_count) / (time.monotonic() - start_wall)
    assert 45.0 <= rate_hz <= 55.0, f'odometry at {rate_hz:.1f} Hz, configured 50 Hz'
    steps = [b - a for a, b in zip(map(_stamp_s, got), map(_stamp_s, got[1:]), strict=False)]
    assert max(abs(step - 0.02) for step in steps) < 1e-6, 'stamps are 20 ms of sim time apart'
    assert got[-1].header.frame_id == 'odom'
    assert got[-1].child_frame_id == 'base_link'
    for covariance in (got[-1].pose.covariance, got[-1].twist.covariance):
        assert [covariance[7 * i] for i in range(6)] == [1e-6] * 6  # the diagonal
    pub = ros_graph.node.create_publisher(Twist, 'cmd_vel', 10)
    assert ros_graph.spin_until(lambda: pub.get_subscription_count() > 0, timeout_s=20.0)
    # 1 m/s, repeated every 50 ms (within cmd_timeout), for 1.5 s of simulated time from the
    # last odometry before the first command: a loaded machine may stretch it in wall time.
    n = len(got)
    first_command_s = _stamp_s(got[-1])

    def commanded_for_1_5_s() -> bool:
        pub.publish(_twist(1.0, 0.0))
        ros_graph.spin_for(0.05)
        return _stamp_s(got[-1]) - first_command_s >= 1.5

    assert ros_graph.spin_until(commanded_for_1_5_s, timeout_s=60.0), 'no odometry'
    speed = got[-1].twist.twist.linear.x
    assert 0.9 < speed <= 1.0 + 1e-9, f'speed {speed:.3f} m/s after 1.5 s at 1 m/s'
    assert all(m.twist.twist.linear.x <= 1.0 + 1e-9 for m in got[n:])


def test_lockstep_waits_for_each_command(ros_graph: RosGraph) -> None:
    ros_graph.start(
        'jackal_sim',
        {
            **KINEMATIC,
            'lockstep': True,
            'lockstep_timeout': 30.0,
            'real_time_factor': 0.0,
            'wait_for_subscribers': 1,
        },
        ready='lockstep True',
    )
    got: list[Odometry] = []
    pub = ros_graph.node.create_publisher(Twist, 'cmd_vel', 10)

    def answer(msg: Odometry) -> None:
        got.append(msg)
        if len(got) <= 20:
            pub.publish(_twist(2.0, 1.0))

    ros_graph.node.create_subscription(Odometry, 'odometry/filtered', answer, 100)
    assert ros_graph.spin_until(lambda: len(got) >= 21, timeout_s=30.0), f'{len(got)} msgs'
    ros_graph.spin_for(1.0)
    assert len(got) == 21, f'lockstep advanced without a command: {len(got)} odometry messages'
    assert _stamp_s(got[-1]) == pytest.approx(20 * 0.02, abs=1e-9)
    # The commands act after the 75 ms delay: the robot has moved forward and turned left.
    assert got[-1].pose.pose.position.x > 0.3
    assert got[-1].twist.twist.angular.z > 0.5


def test_reset_service_returns_to_the_start_and_time_zero(ros_graph: RosGraph) -> None:
    ros_graph.start(
        'jackal_sim',
        {**KINEMATIC, 'real_time_factor': 2.0, 'course': 'course2_c'},
        ready='real-time',
    )
    got: list[Odometry] = []
    ros_graph.node.create_subscription(Odometry, 'odometry/filtered', got.append, 100)
    pub = ros_graph.node.create_publisher(Twist, 'cmd_vel', 10)
    assert ros_graph.spin_until(lambda: len(got) > 3, timeout_s=20.0)

    def driven_half_a_metre() -> bool:  # 2 m/s, repeated every 50 ms (within cmd_timeout)
        pub.publish(_twist(2.0, 0.0))
        ros_graph.spin_for(0.05)
        return got[-1].pose.pose.position.x > 0.5

    assert ros_graph.spin_until(driven_half_a_metre, timeout_s=60.0), 'the robot did not move'
    response = _call(ros_graph, Trigger, '/jackal_sim/reset', Trigger.Request())
    assert response.success
    n = len(got)
    assert ros_graph.spin_until(lambda: len(got) > n + 1, timeout_s=10.0)
    after = [m for m in got[n:] if _stamp_s(m) < 0.05]
    assert after, 'no odometry at time 0 after the reset'
    assert after[0].pose.pose.position.x == pytest.approx(0.0, abs=1e-9)


def test_bad_parameters_are_refused_with_a_reason(ros_graph: RosGraph) -> None:
    ros_graph.start('jackal_sim', {**KINEMATIC, 'real_time_factor': 1.0}, ready='real-time')

    def set_param(name: str, value: ParameterValue) -> Any:  # noqa: ANN401
        request = SetParameters.Request(parameters=[Parameter(name=name, value=value)])
        service = '/jackal_sim/set_parameters'
        return ros_graph.call_idempotent(SetParameters, service, request).results[0]

    negative = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=-1.0)
    result = set_param('real_time_factor', negative)
    assert not result.successful
    assert 'real_time_factor' in result.reason or 'range' in result.reason
    course = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value='no_such_course')
    result = set_param('course', course)
    assert not result.successful
    assert 'no_such_course' in result.reason
    model = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value='kinematic')
    assert not set_param('model', model).successful  # read-only after start


def test_non_finite_commands_are_never_integrated(ros_graph: RosGraph) -> None:
    node = ros_graph.start('jackal_sim', {**KINEMATIC, 'real_time_factor': 1.0}, ready='real-time')
    got: list[Odometry] = []
    ros_graph.node.create_subscription(Odometry, 'odometry/filtered', got.append, 100)
    pub = ros_graph.node.create_publisher(Twist, 'cmd_vel', 10)
    assert ros_graph.spin_until(lambda: len(got) > 3, timeout_s=20.0)
    assert ros_graph.spin_until(lambda: pub.get_subscription_count() > 0, timeout_s=20.0)
    for _ in range(20):
        pub.publish(_twist(math.nan, 1.0))
        ros_graph.spin_for(0.02)
    assert ros_graph.wait_for_log('jackal_sim', 'non-finite command rejected', timeout_s=20.0)
    # Odometry from at least 0.1 s of simulated time after the warning: nothing integrated.
    n = len(got)
    assert ros_graph.spin_until(lambda: len(got) >= n + 5, timeout_s=20.0)
    assert all(math.isfinite(m.pose.pose.position.x) for m in got)
    assert got[-1].pose.pose.position.x == pytest.approx(0.0, abs=1e-12)
    assert node.log_tail(50).count('non-finite command rejected') == 1, 'warned once'


def test_a_bad_vehicle_config_exits_2(ros_graph: RosGraph) -> None:
    node = ros_graph.start('jackal_sim', {'model': 'dynamic', 'vehicle_config': '/no/such.yaml'})
    assert node.process.wait(timeout=60) == 2
    assert 'error: ' in node.log_tail()
    assert '/no/such.yaml' in node.log_tail()
