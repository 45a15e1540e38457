"""The controller's command stamp: the node clock's now, simulated or not (in process).

The node fills one TwistStamped per command and, without simulated time, reads the system
clock directly (``ControllerNode._stamp_now``); with ``use_sim_time`` the stamp must follow
``/clock`` as ``get_clock().now()`` does.
"""

from __future__ import annotations

from collections.abc import Iterator
import os
import time

from geometry_msgs.msg import TwistStamped
import pytest
import rclpy
from rclpy.clock import ROSClock
from rclpy.time import Time

from hrbr_fuzzy_nav.ros.controller_node import ControllerNode
from hrbr_fuzzy_nav.types import Command


def _node(use_sim_time: bool) -> Iterator[ControllerNode]:
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    args = ['--ros-args', '-p', 'cmd_vel_stamped:=true', '-p', 'control_rate:=0.0']
    if use_sim_time:
        args += ['-p', 'use_sim_time:=true']
    rclpy.init(args=args, domain_id=1 + (os.getpid() + 7) % 200)
    node = ControllerNode()
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


@pytest.fixture
def wall_node() -> Iterator[ControllerNode]:
    yield from _node(use_sim_time=False)


@pytest.fixture
def sim_node() -> Iterator[ControllerNode]:
    yield from _node(use_sim_time=True)


def _published(node: ControllerNode, commands: list[Command]) -> list[tuple[int, float, float]]:
    sent: list[tuple[int, float, float]] = []

    def capture(msg: TwistStamped) -> None:
        stamp = msg.header.stamp
        sent.append(
            (stamp.sec * 1_000_000_000 + stamp.nanosec, msg.twist.linear.x, msg.twist.angular.z)
        )

    node._cmd_pub.publish = capture  # type: ignore[method-assign]
    for command in commands:
        node._publish_command(command)
    return sent


def test_without_sim_time_the_stamp_is_the_system_clock(wall_node: ControllerNode) -> None:
    before = wall_node.get_clock().now().nanoseconds
    sent = _published(wall_node, [Command(1.0, 0.5), Command(2.0, -0.25)])
    after = time.time_ns()
    assert [(v, w) for _, v, w in sent] == [(1.0, 0.5), (2.0, -0.25)]
    assert before <= sent[0][0] <= sent[1][0] <= after


def test_with_sim_time_the_stamp_follows_the_ros_clock(sim_node: ControllerNode) -> None:
    clock = sim_node.get_clock()
    assert isinstance(clock, ROSClock)
    assert clock.ros_time_is_active  # use_sim_time: TimeSource switched the clock over
    clock.set_ros_time_override(Time(seconds=42, nanoseconds=5))
    sent = _published(sim_node, [Command(1.0, 0.0)])
    assert sent == [(42_000_000_005, 1.0, 0.0)]
