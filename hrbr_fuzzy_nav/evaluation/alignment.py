"""Put commands timed by their log time on the odometry's header clock (no rclpy).

A plain ``geometry_msgs/msg/Twist`` has no stamp: a bag holds only the time the recorder
logged it, on the recorder's clock, while the odometry is stamped by its source (in simulation
on the simulated clock). :func:`to_odometry_clock` places each such command on the odometry
header clock, where the metrics pair it with the poses as the controller did.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.metrics import CommandLog

if TYPE_CHECKING:
    import numpy.typing as npt

    from hrbr_fuzzy_nav.types import FloatArray

__all__ = ['to_odometry_clock']


def to_odometry_clock(
    commands: CommandLog,
    odom_log_s: FloatArray,
    odom_header_s: FloatArray,
    *,
    simulated: bool = False,
) -> CommandLog:
    """Put log-timed commands (plain Twist) on the odometry header clock.

    In simulation (the bag holds ``/clock``) the odometry is stamped in simulated time while
    the recorder logs wall time, and wall time says nothing about simulated time (a lockstep
    run goes as fast as the processes allow): each command is placed at the stamp of the
    odometry sample it answers, as an in-process run times it, found by
    :func:`_align_to_samples`. On a robot (no ``/clock``) wall time is physical time: each
    command is placed after the last odometry sample logged before it by the log time elapsed
    since that sample, at most up to the next sample's stamp (a controller answering each
    pose lands just after that pose, a free-running one keeps its spacing). Commands logged
    before the first sample keep the first sample's offset.
    """
    idx = np.searchsorted(odom_log_s, commands.t_s, side='right') - 1
    prev = np.maximum(idx, 0)
    before = commands.t_s + (odom_header_s[0] - odom_log_s[0])
    if simulated:
        answered = idx >= 0
        same = np.zeros(len(commands), dtype=bool)
        same[1:] = (np.diff(commands.linear_vel) == 0.0) & (np.diff(commands.angular_vel) == 0.0)
        slots = _align_to_samples(idx[answered], same[answered], len(odom_header_s))
        placed = np.array(before)
        placed[answered] = odom_header_s[slots]
        t_s = np.maximum.accumulate(placed)
    else:
        nxt = np.minimum(prev + 1, len(odom_header_s) - 1)
        elapsed_s = commands.t_s - odom_log_s[prev]
        gap_s = np.where(nxt > prev, odom_header_s[nxt] - odom_header_s[prev], np.inf)
        placed = odom_header_s[prev] + np.minimum(elapsed_s, gap_s)
        t_s = np.maximum.accumulate(np.where(idx < 0, before, placed))
    return CommandLog(t_s=t_s, linear_vel=commands.linear_vel, angular_vel=commands.angular_vel)


_SHIFTS = (-3, -2, -1, 0, 1)
"""How far :func:`_align_by_cost` may move a command from the last sample logged before it."""
_SHIFT_COST = 0.01
_SHARED_SAMPLE_COST = 1.0
_REPEAT_SHARED_COST = 0.1


def _align_to_samples(
    last_logged: npt.NDArray[np.intp], repeats: npt.NDArray[np.bool_], n_samples: int
) -> npt.NDArray[np.intp]:
    """The odometry sample each command answers, from the last sample logged before it.

    The recorder takes its messages from several subscriptions, so it can log a command after
    the next sample or several (the simulator, in lockstep, steps as soon as it has the
    command, and a loaded recorder falls behind) or, less often, just before the sample it
    answers. A controller answering each odometry message sends one command per sample, so
    the n-th command answers the n-th sample: commands are matched by count for as long as
    the log order agrees with that (each within :data:`_MAX_EARLY` samples early and
    :data:`_MAX_LAG` late, and with a median lag within one sample, which a controller
    slower or faster than the odometry does not keep); in lockstep that holds up to the stop
    sent at completion.
    The commands after are placed by :func:`_align_by_cost`.

    Args:
        last_logged: per command, in log order, the index of the last odometry sample logged
            before it (≥ 0).
        repeats: per command, whether it repeats the previous one (same v and ω).
        n_samples: the number of odometry samples.

    Returns:
        Per command, the index of its sample, non-decreasing, in [0, n_samples).
    """
    n = len(last_logged)
    count = np.arange(n, dtype=np.intp)
    lag = last_logged - count
    agrees = (lag >= -_MAX_EARLY) & (lag <= _MAX_LAG) & (count < n_samples)
    prefix = n if bool(np.all(agrees)) else int(np.argmin(agrees))
    if prefix and abs(float(np.median(lag[:prefix]))) > 1.0:
        prefix = 0  # mostly out of step: not one command per sample (a slower or faster one)
    out = np.array(count)
    if prefix < n:
        rest = _align_by_cost(last_logged[prefix:], repeats[prefix:], n_samples)
        out[prefix:] = np.maximum(rest, out[prefix - 1] if prefix else 0)
    return out


_MAX_LAG = 100
"""The most samples a command may be logged after the one it answers: a recorder stalled for
2 s of 50 Hz odometry while a lockstep simulator and the controller went on (seen: 69 with
both cores busy)."""
_MAX_EARLY = 25
"""The most samples a command may be logged before the one it answers: the recorder's odometry
subscription fell behind its command subscription (seen: 6 with both cores busy; a lockstep
simulator cannot run ahead of the command, so this is the recorder's order, not the robot's)."""


def _align_by_cost(
    last_logged: npt.NDArray[np.intp], repeats: npt.NDArray[np.bool_], n_samples: int
) -> npt.NDArray[np.intp]:
    """Place commands near ``last_logged`` so that few different commands share a sample.

    Two commands on one sample are what a swap in the log order leaves; each command is moved
    by at most :data:`_SHIFTS` samples so that, in order, as few as possible share one
    (dynamic programming over the shifts; a shared sample costs 1, a sample shared by a
    repeat of the same command 0.1, a shift only 0.01 per sample, so that a run of swapped
    commands moves as a whole; gaps cost nothing, a controller slower than the odometry
    leaves them).
    """
    n = len(last_logged)
    out = np.zeros(n, dtype=np.intp)
    if n == 0:
        return out
    base = last_logged.tolist()
    shared_cost = [_REPEAT_SHARED_COST if r else _SHARED_SAMPLE_COST for r in repeats.tolist()]
    width = len(_SHIFTS)
    cost: list[list[float]] = [[math.inf] * width for _ in range(n)]
    back = [[0] * width for _ in range(n)]
    for s, shift in enumerate(_SHIFTS):
        if 0 <= base[0] + shift < n_samples:
            cost[0][s] = _SHIFT_COST * abs(shift)
    for j in range(1, n):
        for s, shift in enumerate(_SHIFTS):
            slot = base[j] + shift
            if not 0 <= slot < n_samples:
                continue
            for p, prev_shift in enumerate(_SHIFTS):
                prev_slot = base[j - 1] + prev_shift
                if cost[j - 1][p] == math.inf or slot < prev_slot:
                    continue
                total = cost[j - 1][p] + _SHIFT_COST * abs(shift)
                if slot == prev_slot:
                    total += shared_cost[j]
                if total < cost[j][s]:
                    cost[j][s] = total
                    back[j][s] = p
    s = min(range(width), key=lambda k: cost[n - 1][k])
    for j in range(n - 1, -1, -1):
        out[j] = base[j] + _SHIFTS[s]
        s = back[j][s]
    return out
