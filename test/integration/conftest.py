"""Fixtures for tests with real ROS 2 processes: a private domain, node processes, a test node.

Every test reserves its own ``ROS_DOMAIN_ID`` (:mod:`hrbr_fuzzy_nav.ros_domain`: an exclusive
lock held until the test's processes are stopped) with discovery on localhost, so parallel runs
on one machine cannot cross-talk. Nodes are the installed executables started with
``subprocess`` (launch_testing is not installable from the package index here); they are
stopped with SIGINT, then SIGTERM, then SIGKILL.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterator
import os
from pathlib import Path
import time
from typing import Any
import warnings

import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from hrbr_fuzzy_nav.closed_loop import NodeProcess, ros_environment, stop_process
from hrbr_fuzzy_nav.ros_domain import reserve_domain_id


class RosGraph:
    """The processes of one test, in one ROS domain, plus an in-test rclpy node."""

    def __init__(self, tmp_path: Path) -> None:
        self._domain = reserve_domain_id()
        self.domain_id = self._domain.domain_id
        self.env = ros_environment(self.domain_id)
        self.log_dir = tmp_path
        self.nodes: dict[str, NodeProcess] = {}
        self._context: Context | None = None
        self._node: Node | None = None
        self._executor: SingleThreadedExecutor | None = None

    def start(
        self,
        name: str,
        parameters: dict[str, object],
        *,
        ready: str = '',
        ros_args: tuple[str, ...] = (),
    ) -> NodeProcess:
        node = NodeProcess.start(
            name, parameters, env=self.env, log_dir=self.log_dir, ros_args=ros_args
        )
        self.nodes[name] = node
        if ready:
            node.wait_for(ready, timeout_s=60.0)
        return node

    def stop(self, name: str) -> int:
        return stop_process(self.nodes[name].process)

    @property
    def node(self) -> Node:
        """An rclpy node of the test itself, in the graph's domain."""
        if self._node is None:
            os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
            context = Context()
            rclpy.init(context=context, domain_id=self.domain_id)
            self._context = context
            self._node = rclpy.create_node(f'test_probe_{os.getpid()}', context=context)
            self._executor = SingleThreadedExecutor(context=context)
            self._executor.add_node(self._node)
        return self._node

    def spin_for(self, seconds: float) -> None:
        """Spin the test node for ``seconds``.

        Only to pace a stimulus (publishing at a rate) or to watch that something does *not*
        happen; to wait for something, use :meth:`spin_until` or :meth:`wait_for_log`.
        """
        self.spin_until(lambda: False, timeout_s=seconds)

    def spin_until(self, predicate: Callable[[], bool], *, timeout_s: float) -> bool:
        """Spin the test node until ``predicate()`` holds or ``timeout_s`` passes."""
        deadline = time.monotonic() + timeout_s
        _ = self.node
        assert self._executor is not None
        while time.monotonic() < deadline:
            if predicate():
                return True
            self._executor.spin_once(timeout_sec=0.01)
        return predicate()

    def call_idempotent(
        self,
        srv_type: type,
        name: str,
        request: object,
        *,
        timeout_s: float = 60.0,
        attempt_s: float = 10.0,
    ) -> Any:  # noqa: ANN401 - the service's response type
        """Call service ``name`` and return its response, asking again if none comes.

        A response can be lost when the server answers before its reply writer has matched
        this client (discovery is slow on a loaded machine), so an unanswered request is sent
        again every ``attempt_s`` until ``timeout_s``. Only for requests that may be applied
        twice (setting parameters; not a reset).
        """
        client = self.node.create_client(srv_type, name)
        try:
            assert client.wait_for_service(timeout_sec=timeout_s), f'{name} not available'
            deadline = time.monotonic() + timeout_s
            while True:
                future = client.call_async(request)
                remaining = deadline - time.monotonic()
                if self.spin_until(future.done, timeout_s=max(0.0, min(attempt_s, remaining))):
                    return future.result()
                client.remove_pending_request(future)
                assert time.monotonic() < deadline, f'{name} did not answer in {timeout_s:g} s'
        finally:
            self.node.destroy_client(client)

    def log_count(self, name: str, marker: str) -> int:
        """Return how often ``marker`` occurs in node ``name``'s output so far."""
        return (
            self.nodes[name].log_path.read_text(encoding='utf-8', errors='replace').count(marker)
        )

    def wait_for_log(self, name: str, marker: str, *, count: int = 1, timeout_s: float) -> bool:
        """Spin the test node until node ``name`` has logged ``marker`` ``count`` times.

        The event to wait for when a node reports something only in its log; False when
        ``timeout_s`` passed first (the caller asserts, with its own message).
        """
        return self.spin_until(lambda: self.log_count(name, marker) >= count, timeout_s=timeout_s)

    def foreign_nodes(self) -> list[str]:
        """Return the nodes in this domain beyond those this graph started.

        Another run in the same domain (cross-talk), or a node killed by the test that
        discovery has not forgotten yet.
        """
        if self._node is None:
            return []
        seen = Counter(name for name, _ in self._node.get_node_names_and_namespaces())
        ours = Counter(node.name for node in self.nodes.values())
        ours[self._node.get_name()] += 1
        return sorted(name for name, n in seen.items() if n > ours.get(name, 0))

    def close(self) -> None:
        foreign = self.foreign_nodes()
        if foreign:  # tells a failure from cross-talk apart from the test's own
            warnings.warn(
                f'ROS domain {self.domain_id} also holds {foreign}: another run, or a killed '
                'node not yet forgotten',
                stacklevel=1,
            )
        for node in self.nodes.values():
            stop_process(node.process, timeout_s=5.0)
        if self._executor is not None:
            self._executor.shutdown()
        if self._node is not None:
            self._node.destroy_node()
        if self._context is not None:
            self._context.try_shutdown()
        self._domain.release()


@pytest.fixture
def ros_graph(tmp_path: Path) -> Iterator[RosGraph]:
    graph = RosGraph(tmp_path)
    try:
        yield graph
    finally:
        graph.close()


LOCKSTEP_EXACT_METRICS = (
    'rmse_m',
    'max_error_m',
    'cct_s',
    'rms_nearest_m',
    'max_nearest_m',
    'path_length_m',
    'n_scored',
    # Metrics of the commands: computed in simulated time on the commands up to completion,
    # so a lockstep run across processes gives the in-process run's numbers (issue 9).
    'mean_abs_angular_accel_radps2',
    'saturation_fraction',
)


@pytest.fixture
def lockstep_exact_metrics() -> tuple[str, ...]:
    """The score keys a lockstep run across processes reproduces from the in-process run."""
    return LOCKSTEP_EXACT_METRICS
