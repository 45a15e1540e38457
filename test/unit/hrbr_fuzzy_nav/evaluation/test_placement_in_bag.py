"""A bag of an anchored run scores against the placement it records (issue 12)."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import pytest

from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag
from hrbr_fuzzy_nav.evaluation.bag_score import resolve_placement, score_bag
from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder
from hrbr_fuzzy_nav.experiment import RunSpec, execute_run
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.geometry.placement import IDENTITY, placement_for_start, pose_to_mapping
from hrbr_fuzzy_nav.types import Pose2D
from test.unit.hrbr_fuzzy_nav.evaluation.bag_builders import (
    ODOMETRY,
    TYPESTORE,
    odometry_cdr,
    yaw_quaternion,
)

if TYPE_CHECKING:
    from pathlib import Path

    from hrbr_fuzzy_nav.runner import RunResult

STRING = 'std_msgs/msg/String'
FAR = (5.0, -3.0, 2.0)


def _status(state: str, reason: str, placement: Pose2D | None) -> bytes:
    text = json.dumps(
        {
            'state': state,
            'reason': reason,
            'course_frame': 'start_pose',
            'placement': None if placement is None else pose_to_mapping(placement),
        }
    )
    return bytes(TYPESTORE.serialize_cdr(TYPESTORE.types[STRING](data=text), STRING))


def _record(path: Path, run: RunResult, statuses: list[bytes]) -> None:
    topics = {'/odometry/filtered': ODOMETRY, '/hrbr_controller/status': STRING}
    with BagRecorder(path, topics=topics) as recorder:
        for k, data in enumerate(statuses):
            recorder.write('/hrbr_controller/status', 1 + k, data)
        for t_s, x, y, yaw in zip(
            run.column('t_s'),
            run.column('x_m'),
            run.column('y_m'),
            run.column('yaw_rad'),
            strict=True,
        ):
            stamp_ns = 1_000_000_000 + round(t_s * 1e9)
            data = odometry_cdr(
                stamp_ns=stamp_ns, x_m=x, y_m=y, quaternion_xyzw=yaw_quaternion(yaw)
            )
            recorder.write('/odometry/filtered', stamp_ns, data)


@pytest.fixture(scope='module')
def far_run() -> RunResult:
    spec = RunSpec(course_name='course2_c', law='hrbr_fuzzy').with_field_options(
        course_frame='start_pose', start_pose=FAR
    )
    return execute_run(spec)


def test_the_recorded_placement_is_used_without_being_told(
    tmp_path: Path, far_run: RunResult
) -> None:
    course = load_course('course2_c')
    placement = placement_for_start(course.start, Pose2D(*FAR))
    bag_path = tmp_path / 'bag'
    _record(
        bag_path,
        far_run,
        [_status('waiting', 'waiting for ~/start', None), _status('running', '', placement)],
    )
    score, bag = score_bag(bag_path, course='course2_c')
    assert bag.placement == placement
    assert bag.course_frame == 'start_pose'
    assert score.rmse_m == pytest.approx(far_run.score.rmse_m, rel=0.0, abs=1e-12)
    assert score.completed
    as_written, _ = score_bag(bag_path, course='course2_c', course_frame='odom')
    assert not as_written.completed


def test_start_pose_without_a_recorded_placement_anchors_at_the_first_odometry(
    tmp_path: Path, far_run: RunResult
) -> None:
    bag_path = tmp_path / 'bag'
    _record(bag_path, far_run, [])
    bag = read_bag(bag_path)
    assert bag.placement is None
    assert resolve_placement(bag, load_course('course2_c')) == IDENTITY
    score, _ = score_bag(bag_path, course='course2_c', course_frame='start_pose')
    assert score.rmse_m == pytest.approx(far_run.score.rmse_m, rel=0.0, abs=1e-9)


def test_an_abort_is_read_back_from_the_status(tmp_path: Path, far_run: RunResult) -> None:
    reason = 'geofence: cross-track error |dist_err_line| = 1.2 m > max_cross_track_error = 1 m'
    bag_path = tmp_path / 'bag'
    _record(bag_path, far_run, [_status('aborted', reason, None)])
    bag = read_bag(bag_path)
    assert bag.abort_reason == reason
    assert bag.summary()['aborted'] is True
