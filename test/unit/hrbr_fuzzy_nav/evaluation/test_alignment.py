"""Commands timed by their log time placed on the odometry header clock (alignment)."""

from __future__ import annotations

import numpy as np
import pytest

from hrbr_fuzzy_nav.evaluation.alignment import to_odometry_clock
from hrbr_fuzzy_nav.metrics import CommandLog


def test_log_timed_commands_move_onto_a_simulated_odometry_clock() -> None:
    # Odometry stamped in sim time 0, 0.02, 0.04 s but logged on a wall clock running 10x
    # faster from 1000 s; each command is logged 1 ms (wall) after the pose it answers, and one
    # came before any pose.
    odom_log_s = np.array([1000.000, 1000.002, 1000.004])
    odom_header_s = np.array([0.0, 0.02, 0.04])
    cmd_log_s = np.array([999.999, 1000.001, 1000.003, 1000.0051])
    commands = CommandLog(t_s=cmd_log_s, linear_vel=np.ones(4), angular_vel=np.zeros(4))
    moved = to_odometry_clock(commands, odom_log_s, odom_header_s)
    np.testing.assert_allclose(moved.t_s, [-0.001, 0.001, 0.021, 0.0411], atol=1e-9)
    np.testing.assert_array_equal(moved.linear_vel, commands.linear_vel)


def test_in_simulation_commands_take_the_stamp_of_the_pose_they_answer() -> None:
    # Lockstep: sim time 0.02 s per sample, wall time anything; one command per sample. The
    # recorder logged the command answering sample 1 after sample 2, the one answering sample
    # 4 just before sample 4, and the stop answering sample 6 only after sample 9 (it fell
    # behind); then two repeats of the stop.
    odom_log_s = np.arange(10.0)
    odom_header_s = np.linspace(0.0, 0.18, 10)
    cmd_log_s = np.array([0.1, 2.1, 2.2, 3.1, 3.9, 5.1, 9.1, 9.2, 9.3])
    omega = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.0, 0.0, 0.0])
    commands = CommandLog(t_s=cmd_log_s, linear_vel=np.sign(omega), angular_vel=omega)
    moved = to_odometry_clock(commands, odom_log_s, odom_header_s, simulated=True)
    np.testing.assert_allclose(moved.t_s[:7], odom_header_s[:7], atol=1e-12)
    assert np.all(np.diff(moved.t_s) >= 0.0)
    # Without /clock (a robot) the log time elapsed since the pose is kept.
    kept = to_odometry_clock(commands, odom_log_s, odom_header_s)
    assert kept.t_s[1] == pytest.approx(0.04 + 0.02)


def test_lockstep_commands_logged_ahead_of_their_poses_still_take_their_stamps() -> None:
    # A loaded recorder: from sample 40 on its odometry subscription falls behind the command
    # one by up to 6 samples (seen in a lockstep run with both cores busy), and later it
    # stalls 60 samples on the commands; each command still answers its own sample.
    n = 200
    odom_header_s = 0.02 * np.arange(n, dtype=np.float64)
    odom_log_s = np.arange(n, dtype=np.float64)
    behind = np.clip(np.arange(n) - 40, 0, 6)
    behind[150:] = 0
    cmd_log_s = np.arange(n, dtype=np.float64) - behind + 0.5
    cmd_log_s[100:110] = 160.5 + 0.01 * np.arange(10)  # logged 60 samples late
    cmd_log_s = np.maximum.accumulate(cmd_log_s)
    omega = np.sin(0.1 * np.arange(n))
    commands = CommandLog(t_s=cmd_log_s, linear_vel=np.ones(n), angular_vel=omega)
    moved = to_odometry_clock(commands, odom_log_s, odom_header_s, simulated=True)
    np.testing.assert_allclose(moved.t_s[:100], odom_header_s[:100], atol=1e-12)


def test_commands_that_do_not_follow_the_samples_one_to_one_are_placed_near_their_log_time() -> (
    None
):
    # Two commands per sample (a free-running controller at twice the odometry rate): no
    # count matching; each stays on the sample logged before it, one swap repaired.
    odom_log_s = np.arange(6.0)
    odom_header_s = np.linspace(0.0, 0.1, 6)
    cmd_log_s = np.array([0.2, 0.6, 1.2, 1.6, 3.1, 2.9, 3.2, 3.6, 4.2, 4.6])
    cmd_log_s.sort()
    commands = CommandLog(
        t_s=cmd_log_s, linear_vel=np.ones(10), angular_vel=np.linspace(0.0, 1.0, 10)
    )
    moved = to_odometry_clock(commands, odom_log_s, odom_header_s, simulated=True)
    slots = np.rint(moved.t_s / 0.02).astype(int)
    assert np.all(np.abs(slots - np.floor(cmd_log_s)) <= 1)
    assert np.all(np.diff(slots) >= 0)


def test_a_controller_slower_than_the_odometry_is_not_matched_by_count() -> None:
    # One command every third sample: matching the n-th command to the n-th sample would put
    # the tenth command at 0.18 s instead of 0.54 s.
    odom_log_s = np.arange(30.0)
    odom_header_s = np.linspace(0.0, 0.58, 30)
    cmd_log_s = np.linspace(0.5, 27.5, 10)
    commands = CommandLog(t_s=cmd_log_s, linear_vel=np.ones(10), angular_vel=np.zeros(10))
    moved = to_odometry_clock(commands, odom_log_s, odom_header_s, simulated=True)
    np.testing.assert_allclose(moved.t_s, 0.06 * np.arange(10), atol=1e-12)
