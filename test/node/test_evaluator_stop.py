"""The evaluator keeps recording after a final status until the controller's stop is in the bag.

In process: the node's subscription callbacks are fed serialized messages directly, in the
order a loaded recorder can hear them (status before the stop, which comes on another topic).
"""

from __future__ import annotations

from collections.abc import Iterator
import json
import os
from typing import TYPE_CHECKING

from geometry_msgs.msg import Twist
import pytest
import rclpy
from rclpy.serialization import serialize_message
from std_msgs.msg import String

from hrbr_fuzzy_nav.ros.evaluator_node import EvaluatorNode

if TYPE_CHECKING:
    from pathlib import Path


@pytest.fixture
def evaluator(tmp_path: Path) -> Iterator[EvaluatorNode]:
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    args = ['--ros-args', '-p', 'course:=step_3m', '-p', f'bag_path:={tmp_path / "bag"}']
    rclpy.init(args=args, domain_id=1 + (os.getpid() + 11) % 200)
    node = EvaluatorNode()
    try:
        yield node
    finally:
        node.finish()
        node.destroy_node()
        rclpy.try_shutdown()


def _feed(node: EvaluatorNode, topic: str, msg: object) -> None:
    subscription = node._subscriptions_by_topic[topic]
    subscription.callback(serialize_message(msg))


def _status(state: str) -> String:
    return String(data=json.dumps({'state': state, 'reason': state}))


def _twist(v: float, w: float) -> Twist:
    twist = Twist()
    twist.linear.x, twist.angular.z = v, w
    return twist


def test_a_complete_status_heard_before_the_stop_waits_for_the_stop(
    evaluator: EvaluatorNode,
) -> None:
    _feed(evaluator, evaluator.cmd_topic, _twist(2.0, 0.5))
    _feed(evaluator, evaluator.status_topic, _status('complete'))
    assert evaluator.done_reason == 'course complete'
    assert not evaluator.stop_recorded()
    _feed(evaluator, evaluator.cmd_topic, _twist(0.0, 0.0))
    assert evaluator.stop_recorded()


def test_a_stop_heard_before_the_status_ends_the_run_at_once(evaluator: EvaluatorNode) -> None:
    _feed(evaluator, evaluator.cmd_topic, _twist(2.0, -0.5))
    _feed(evaluator, evaluator.cmd_topic, _twist(0.0, 0.0))
    _feed(evaluator, evaluator.status_topic, _status('complete'))
    assert evaluator.stop_recorded()


def test_a_run_still_going_has_no_stop_to_wait_for(evaluator: EvaluatorNode) -> None:
    _feed(evaluator, evaluator.cmd_topic, _twist(2.0, 0.5))
    assert evaluator.done_reason == ''
    assert evaluator.stop_recorded()  # a time limit or an interrupt ends it as it is
