"""Ten back-to-back closed-loop runs in one simulator process give identical scores (issue 6 §3).

One ``jackal_sim`` (kinematic model, lockstep) and one ``hrbr_controller`` stay up for all ten
runs of ``course1_figure8``; every run gets a fresh ``hrbr_evaluator``, so each run has its own
bag and ``score.json`` scored by the product's own path. Between runs both nodes are reset
through their ``~/reset`` services (std_srvs/Trigger) in an order that starts every run the same
way as the first one, which began when the simulator started:

1. Reset the simulator. It restarts at t = 0 from the start pose. The controller, still
   ``complete``, ignores these stamps (they are before its last one) and only its watchdog's
   zero command (every 50 ms) answers, so the simulator advances once per watchdog tick.
2. Just after a tick's odometry message, reset the controller. It forgets its last stamp and
   publishes ``waiting``; it sends no stop (it was not tracking; in lockstep a stop would be
   taken as the answer to the last odometry and advance the simulator), and while waiting it
   sends nothing at all, so the lockstep simulator waits: the loop is paused. Should a message
   still in flight reach the controller after its reset, it starts tracking (``running``); the
   test lets that unrecorded lap finish and tries again (the attempts are recorded).
3. Start the run's evaluator and wait until it hears every topic. It must start after 2: the
   previous run's latched ``complete`` status would end its recording at once.
4. Reset the simulator again and wake it with one zero command from the test node. It returns
   to t = 0 (the gate forgets the wake-up), publishes odometry, the controller answers it, and
   the run proceeds as the first one did. The evaluator records the wake-up command before the
   first odometry (a zero command: the pose scores do not use it).

Asserted: every bag starts at t = 0 with the start pose, every run completes, the four pose
scores (``rmse_m``, ``max_error_m``, ``cct_s``, ``n_scored``) of the ten runs are identical (exact
equality) and equal to the in-process run (:func:`hrbr_fuzzy_nav.experiment.execute_run`)
within 1e-6. The scores are recorded for ``docs/reliability.md`` (group ``long-run``) before
the assertions.
"""

from __future__ import annotations

import json
from pathlib import Path
import sys
import time
from typing import TYPE_CHECKING, Any

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from std_srvs.srv import Trigger

from hrbr_fuzzy_nav.closed_loop import NodeProcess
from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag
from hrbr_fuzzy_nav.experiment import RunSpec, execute_run
from hrbr_fuzzy_nav.geometry.course import load_course

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the checkout, for tools/
from tools.reliability_report import record

if TYPE_CHECKING:
    from test.integration.conftest import RosGraph

pytestmark = [pytest.mark.ros, pytest.mark.slow]

COURSE = 'course1_figure8'
LAW = 'hrbr_fuzzy'
RUNS = 10
COMPARED = ('rmse_m', 'max_error_m', 'cct_s', 'n_scored')
PAUSE_CHECK_S = 0.5
"""How long the reset controller must stay ``waiting`` before the loop counts as paused [s]."""
MAX_ATTEMPTS = 3
LOCKSTEP_TIMEOUT_S = 30.0
"""Longer than the pause between runs (steps 1-4), so the simulator never advances on its own."""
LATCHED = QoSProfile(
    depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE
)


class Loop:
    """The test node's side of the loop: odometry stamps, controller states, the wake-up."""

    def __init__(self, graph: RosGraph) -> None:
        self.graph = graph
        node = graph.node
        self.stamps_ns: list[int] = []
        self.states: list[str] = []
        node.create_subscription(Odometry, 'odometry/filtered', self._on_odometry, 1000)
        node.create_subscription(String, '/hrbr_controller/status', self._on_status, LATCHED)
        self.wake = node.create_publisher(Twist, 'cmd_vel', 10)

    def _on_odometry(self, msg: Odometry) -> None:
        self.stamps_ns.append(msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)

    def _on_status(self, msg: String) -> None:
        self.states.append(json.loads(msg.data)['state'])

    def call(self, service: str) -> Any:  # noqa: ANN401 - a Trigger response
        client = self.graph.node.create_client(Trigger, service)
        assert client.wait_for_service(timeout_sec=20.0), f'{service} not available'
        future = client.call_async(Trigger.Request())
        assert self.graph.spin_until(future.done, timeout_s=20.0), f'{service} did not answer'
        response = future.result()
        assert response is not None
        assert response.success, f'{service}: {response.message}'
        self.graph.node.destroy_client(client)
        return response

    def wait_state(self, state: str, *, since: int, timeout_s: float) -> None:
        assert self.graph.spin_until(lambda: state in self.states[since:], timeout_s=timeout_s), (
            f'controller never {state!r} (states since: {self.states[since:]})'
        )


def _start_evaluator(graph: RosGraph, run_dir: Path, *, matched: bool = True) -> NodeProcess:
    """Start run ``run_dir``'s evaluator; with ``matched``, wait until it hears the other nodes."""
    run_dir.mkdir()
    evaluator = NodeProcess.start(
        'hrbr_evaluator',
        {'course': COURSE, 'law': LAW, 'bag_path': str(run_dir / 'bag')},
        env=graph.env,
        log_dir=run_dir,
    )
    graph.nodes[f'hrbr_evaluator_{run_dir.name}'] = evaluator  # stopped by the fixture
    evaluator.wait_for('recording to', timeout_s=60.0)
    if not matched:
        return evaluator
    for topic in ('/odometry/filtered', '/cmd_vel', '/hrbr_controller/status'):
        evaluator.wait_for(f'matched {topic}', timeout_s=60.0)
    graph.spin_for(0.5)  # let the writers' side of the match settle too
    return evaluator


def _try_pause(loop: Loop, graph: RosGraph) -> bool:
    """One attempt at steps 1-2; False if the reset controller took a stale message."""
    n = len(loop.stamps_ns)
    loop.call('/jackal_sim/reset')
    assert graph.spin_until(lambda: 0 in loop.stamps_ns[n:], timeout_s=20.0), (
        'no odometry at t = 0 after the simulator reset'
    )
    restarted = n + loop.stamps_ns[n:].index(0)
    # The next message follows a watchdog tick: the controller's next tick is a period away.
    assert graph.spin_until(lambda: len(loop.stamps_ns) > restarted + 1, timeout_s=20.0), (
        "the simulator did not advance on the complete controller's zero commands"
    )
    states = len(loop.states)
    loop.call('/hrbr_controller/reset')
    # The reset publishes ``waiting``. The status is latched with depth 1, so when a stale
    # message makes the controller run at once, this node may only ever see ``running`` (or
    # even ``complete``): wait for whichever status comes first.
    assert graph.spin_until(lambda: len(loop.states) > states, timeout_s=10.0), (
        'no status after the controller reset'
    )
    graph.spin_for(PAUSE_CHECK_S)
    if set(loop.states[states:]) == {'waiting'}:
        return True
    # A message published before the reset reached the controller after it: the loop is
    # driving an unrecorded lap from the start pose. Let it finish.
    loop.wait_state('complete', since=states, timeout_s=120.0)
    return False


def _pause_at_start(loop: Loop, graph: RosGraph) -> int:
    """Steps 1-2 (module docstring): leave the simulator paused, the controller waiting.

    Returns:
        How many attempts it took (a stale odometry message can beat the reset; see step 2).
    """
    for attempt in range(1, MAX_ATTEMPTS + 1):
        if _try_pause(loop, graph):
            return attempt
    msg = f'the controller took stale odometry after its reset {MAX_ATTEMPTS} times'
    raise AssertionError(msg)


def _finish(graph: RosGraph, loop: Loop, evaluator: NodeProcess, *, since: int) -> dict[str, Any]:
    loop.wait_state('complete', since=since, timeout_s=120.0)
    assert graph.spin_until(lambda: evaluator.process.poll() is not None, timeout_s=60.0), (
        'the evaluator did not stop after the course was complete'
    )
    assert evaluator.process.returncode == 0, evaluator.log_tail()
    score: dict[str, Any] = json.loads(
        (evaluator.log_path.parent / 'bag' / 'score.json').read_text(encoding='utf-8')
    )
    return score


def test_ten_runs_in_one_simulator_score_identically(ros_graph: RosGraph, tmp_path: Path) -> None:
    start = load_course(COURSE).start
    evaluator = _start_evaluator(ros_graph, tmp_path / 'run01', matched=False)
    ros_graph.start(
        'hrbr_controller', {'course': COURSE, 'law': LAW, 'control_rate': 0.0}, ready='law '
    )
    evaluator.wait_for('matched /cmd_vel')
    loop = Loop(ros_graph)
    ros_graph.start(
        'jackal_sim',
        {
            'course': COURSE,
            'model': 'kinematic',
            'lockstep': True,
            'lockstep_timeout': LOCKSTEP_TIMEOUT_S,
            'real_time_factor': 0.0,
            'wait_for_subscribers': 3,  # the controller, the evaluator and this test
        },
    )
    assert ros_graph.spin_until(lambda: loop.wake.get_subscription_count() > 0, timeout_s=30.0)

    scores: list[dict[str, Any]] = []
    first_poses: list[tuple[float, float, float, float]] = []
    wall_s: list[float] = []
    attempts: list[int] = [1]
    for run in range(1, RUNS + 1):
        began = time.monotonic()
        since = len(loop.states)
        if run > 1:
            attempts.append(_pause_at_start(loop, ros_graph))
            paused_at = len(loop.stamps_ns)
            since = len(loop.states)
            evaluator = _start_evaluator(ros_graph, tmp_path / f'run{run:02d}')
            assert len(loop.stamps_ns) == paused_at, f'run {run}: the simulator did not pause'
            loop.call('/jackal_sim/reset')
            loop.wake.publish(Twist())  # ends the paused wait: the simulator resets to t = 0
        scores.append(_finish(ros_graph, loop, evaluator, since=since))
        wall_s.append(time.monotonic() - began)
        trajectory = read_bag(evaluator.log_path.parent / 'bag').trajectory
        first_poses.append(
            (
                float(trajectory.t_s[0]),
                float(trajectory.x_m[0]),
                float(trajectory.y_m[0]),
                float(trajectory.yaw_rad[0]),
            )
        )

    local = execute_run(RunSpec(course_name=COURSE, law=LAW, model='kinematic')).score.to_dict()
    sim_log = ros_graph.nodes['jackal_sim'].log_path.read_text(encoding='utf-8')
    record(
        'long-run',
        test='back-to-back',
        course=COURSE,
        law=LAW,
        model='kinematic',
        runs=[
            {**{key: s.get(key) for key in (*COMPARED, 'completed')}, 'wall_s': w}
            for s, w in zip(scores, wall_s, strict=True)
        ],
        in_process={key: local[key] for key in COMPARED},
        pause_attempts=attempts,
        identical=all(all(s.get(k) == scores[0].get(k) for k in COMPARED) for s in scores),
    )

    assert 'lockstep: no command in time' not in sim_log, sim_log
    for run, (t_s, x_m, y_m, yaw_rad) in enumerate(first_poses, start=1):
        assert t_s == 0.0, f'run {run}: the bag starts at t = {t_s} s, not 0'
        assert (x_m, y_m, yaw_rad) == pytest.approx((start.x, start.y, start.yaw), abs=1e-9), run
    for run, score in enumerate(scores, start=1):
        assert score['completed'] is True, f'run {run}: {score}'
        for key in COMPARED:
            assert score[key] == scores[0][key], (
                f'run {run}: {key} {score[key]!r} != run 1 {scores[0][key]!r}'
            )
    for key in COMPARED:
        assert scores[0][key] == pytest.approx(local[key], rel=0.0, abs=1e-6), key
