"""Field operation as real processes over DDS (issue 12): anchoring, start/stop, fence, dry run.

The closed-loop runs use the kinematic model in lockstep (deterministic, a few seconds each).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import time
from typing import TYPE_CHECKING, Any

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from std_srvs.srv import Trigger

from hrbr_fuzzy_nav.cli import main as hrbr_nav
from hrbr_fuzzy_nav.closed_loop import run_closed_loop, stop_process
from hrbr_fuzzy_nav.experiment import RunSpec, execute_run
from hrbr_fuzzy_nav.types import Pose2D

if TYPE_CHECKING:
    from pathlib import Path

    from test.integration.conftest import RosGraph

pytestmark = pytest.mark.ros

LATCHED = QoSProfile(
    depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE
)
FAR_START = Pose2D(5.0, -3.0, 2.0)
PERIOD_S = 0.02
"""The odometry (and control) period of these tests: 50 Hz."""


def _score_cli(bag: Path) -> dict[str, Any]:
    """``hrbr-nav score BAG --course course2_c --json``, told nothing about the placement."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert hrbr_nav(['score', str(bag), '--course', 'course2_c', '--json']) == 0
    return dict(json.loads(out.getvalue()))


def test_a_far_start_anchored_at_the_start_pose_scores_as_from_the_origin(
    tmp_path: Path,
) -> None:
    far = run_closed_loop(
        course='course2_c',
        law='hrbr_fuzzy',
        out_dir=tmp_path / 'far',
        model='kinematic',
        lockstep=True,
        course_frame='start_pose',
        start_pose=FAR_START,
        timeout_s=300.0,
    )
    # From the origin: the in-process run, which the lockstep cross-process run equals to 1e-6
    # (test_closed_loop.py).
    origin = execute_run(RunSpec(course_name='course2_c', law='hrbr_fuzzy', model='kinematic'))
    assert far.exit_codes == {'hrbr_evaluator': 0, 'hrbr_controller': 0, 'jackal_sim': 0}
    assert far.score['completed'] is True
    assert far.score['course_frame'] == 'start_pose'
    placement = far.score['placement']
    assert isinstance(placement, dict)
    assert math.hypot(placement['x'], placement['y']) > 5.0  # the course was moved
    for key in ('rmse_m', 'max_error_m', 'cct_s', 'path_length_m'):
        assert far.score[key] == pytest.approx(origin.score.to_dict()[key], rel=0.0, abs=1e-6)
    rescored = _score_cli(far.bag_path)
    assert rescored['placement'] == placement
    assert rescored['rmse_m'] == far.score['rmse_m']
    assert rescored['max_error_m'] == far.score['max_error_m']


def test_the_geofence_stops_the_robot_and_the_evaluator_marks_the_run(tmp_path: Path) -> None:
    fence_m = 0.05  # course2_c's kinematic hrbr_fuzzy run reaches 0.12 m: it will cross it
    result = run_closed_loop(
        course='course2_c',
        law='hrbr_fuzzy',
        out_dir=tmp_path / 'fence',
        model='kinematic',
        lockstep=True,
        extra_parameters={'hrbr_controller': {'max_cross_track_error': fence_m}},
        timeout_s=300.0,
    )
    score = result.score
    assert score['aborted'] is True
    assert score['completed'] is False
    reason = str(score['abort_reason'])
    assert score['stop_reason'] == f'aborted: {reason}'
    assert 'max_cross_track_error = 0.05 m' in reason, reason
    value_m = float(reason.split('|dist_err_line| = ')[1].split(' m', maxsplit=1)[0])
    assert value_m > fence_m
    assert score['path_length_m'] > 1.0, 'the robot drove into the fence'  # type: ignore[operator]
    log = (tmp_path / 'fence' / 'hrbr_controller.log').read_text(encoding='utf-8')
    assert 'stopping the robot: geofence' in log
    assert _score_cli(result.bag_path)['aborted'] is True


def _odometry(t_s: float, x: float) -> Odometry:
    msg = Odometry()
    msg.header.stamp.sec = int(t_s)
    msg.header.stamp.nanosec = round((t_s - int(t_s)) * 1e9)
    msg.header.frame_id = 'odom'
    msg.pose.pose.orientation.w = 1.0
    msg.pose.pose.position.x = x
    return msg


def _set(graph: RosGraph, **values: object) -> Any:  # noqa: ANN401 - rcl_interfaces result
    params = []
    for name, value in values.items():
        if isinstance(value, float):
            pv = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
        else:
            pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=str(value))
        params.append(Parameter(name=name, value=pv))
    client = graph.node.create_client(SetParameters, '/hrbr_controller/set_parameters')
    assert client.wait_for_service(timeout_sec=10.0)
    future = client.call_async(SetParameters.Request(parameters=params))
    assert graph.spin_until(future.done, timeout_s=10.0)
    return future.result().results[0]


class Field:
    """Odometry to two controllers (``/`` and ``/dry``) and what each sends back."""

    def __init__(self, graph: RosGraph) -> None:
        node = graph.node
        self.graph = graph
        self.commands: list[tuple[float, Twist]] = []
        self.real_from_dry: list[Twist] = []
        self.dry: list[Twist] = []
        self.statuses: list[dict[str, Any]] = []
        self.odom = node.create_publisher(Odometry, 'odometry/filtered', 100)
        self.odom_dry = node.create_publisher(Odometry, '/dry/odometry/filtered', 100)
        node.create_subscription(
            Twist, 'cmd_vel', lambda m: self.commands.append((time.monotonic(), m)), 1000
        )
        node.create_subscription(Twist, '/dry/cmd_vel', self.real_from_dry.append, 1000)
        node.create_subscription(Twist, '/dry/hrbr_controller/cmd_vel_dry', self.dry.append, 1000)
        node.create_subscription(
            String,
            '/hrbr_controller/status',
            lambda m: self.statuses.append(json.loads(m.data)),  # type: ignore[attr-defined]
            LATCHED,
        )
        self.start = node.create_client(Trigger, '/hrbr_controller/start')
        self.stop = node.create_client(Trigger, '/hrbr_controller/stop')
        self.t_s = 0.0

    def ready(self) -> bool:
        return (
            self.odom.get_subscription_count() > 0
            and self.odom_dry.get_subscription_count() > 0
            and bool(self.statuses)
            and self.start.service_is_ready()
            and self.stop.service_is_ready()
        )

    def publish(self) -> None:
        """One odometry message to both controllers: along +x at 2 m/s."""
        self.t_s += PERIOD_S
        for publisher in (self.odom, self.odom_dry):
            publisher.publish(_odometry(self.t_s, 2.0 * self.t_s))

    def drive(self, n: int) -> None:
        for _ in range(n):
            self.publish()
            self.graph.spin_for(PERIOD_S)


def test_start_stop_dry_run_and_refused_values(ros_graph: RosGraph) -> None:
    course = {'law': 'hrbr_fuzzy', 'course': 'line_offset_1m'}
    # The graph keeps one process per executable name: it stops the dry-run controller, the
    # test stops the other one.
    controller = ros_graph.start('hrbr_controller', {**course, 'autostart': False}, ready='law ')
    try:
        ros_graph.start(
            'hrbr_controller',
            {**course, 'dry_run': True},
            ready='law ',
            ros_args=('-r', '__ns:=/dry'),
        )
        _start_stop_dry_run_and_refused_values(ros_graph)
    finally:
        assert stop_process(controller.process) == 0


def _start_stop_dry_run_and_refused_values(ros_graph: RosGraph) -> None:
    field = Field(ros_graph)
    assert ros_graph.spin_until(field.ready, timeout_s=20.0), 'controllers not discovered'

    # autostart off: odometry, but nothing commanded until ~/start
    field.drive(15)
    assert field.commands == []
    assert field.statuses[-1]['state'] == 'waiting'
    assert field.statuses[-1]['reason'] == 'waiting for ~/start'
    future = field.start.call_async(Trigger.Request())
    assert ros_graph.spin_until(future.done, timeout_s=5.0)
    assert future.result().success
    field.drive(15)
    assert ros_graph.spin_until(lambda: len(field.commands) >= 10, timeout_s=5.0)
    assert all(m.linear.x == 2.0 for _, m in field.commands)
    assert field.statuses[-1]['state'] == 'running'

    # ~/stop mid-course: odometry keeps coming at 50 Hz; a zero command within one period
    asked_s = time.monotonic()
    future = field.stop.call_async(Trigger.Request())
    while not future.done() and time.monotonic() - asked_s < 5.0:
        field.publish()
        ros_graph.spin_for(PERIOD_S)
    assert future.result().success
    field.drive(10)

    def first_zero_after_request() -> bool:
        return any(t >= asked_s and m.linear.x == 0.0 for t, m in field.commands)

    assert ros_graph.spin_until(first_zero_after_request, timeout_s=5.0)
    zeros = [(t, k) for k, (t, m) in enumerate(field.commands) if t >= asked_s and m.linear.x == 0]
    assert zeros, 'no zero command after ~/stop'
    latency_s = zeros[0][0] - asked_s
    print(f'~/stop → zero command: {latency_s * 1e3:.1f} ms')
    assert latency_s < PERIOD_S + 0.1, f'{latency_s:.3f} s (one period + slack for a loaded CI)'
    after = [m for _, m in field.commands[zeros[0][1] :]]
    assert all(m.linear.x == 0.0 and m.angular.z == 0.0 for m in after)
    assert field.statuses[-1]['state'] == 'stopped'
    assert field.statuses[-1]['reason'] == 'stopped by request'

    # dry run: the command it would send on ~/cmd_vel_dry, nothing on cmd_vel
    assert ros_graph.spin_until(lambda: len(field.dry) >= 20, timeout_s=5.0), len(field.dry)
    assert any(m.linear.x == 2.0 for m in field.dry)
    assert field.real_from_dry == []
    assert ros_graph.node.count_publishers('/dry/cmd_vel') == 0

    # bad values refused by name at run time ...
    negative = _set(ros_graph, max_cross_track_error=-1.0)
    assert not negative.successful
    assert 'max_cross_track_error' in negative.reason
    unknown = _set(ros_graph, course_frame='map')
    assert not unknown.successful
    assert 'course_frame must be one of odom, start_pose' in unknown.reason


@pytest.mark.parametrize(
    ('values', 'named'),
    [
        ({'max_cross_track_error': -1.0}, 'max_cross_track_error'),
        ({'course_frame': 'map'}, 'course_frame must be one of odom, start_pose'),
    ],
)
def test_bad_field_values_are_refused_by_name_at_start_up(
    ros_graph: RosGraph, values: dict[str, object], named: str
) -> None:
    node = ros_graph.start('hrbr_controller', values)
    assert node.process.wait(timeout=60) == 2
    assert named in node.log_tail()
    assert 'Traceback' not in node.log_tail()
