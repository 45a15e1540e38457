"""The kinematic Jackal for N candidates at once: the equations of :mod:`sim_jackal.kinematic`.

:class:`BatchKinematic` steps N vehicles in lock-step, each with its own
:class:`~sim_jackal.kinematic.KinematicParams` (delay, lags, gains, limits, wheel mode;
one ``dt_s`` for the batch), and gives the same trajectories
as N :class:`~sim_jackal.kinematic.KinematicJackal` to rounding error (a test checks 1e-9).

Per control period the one-by-one model integrates K internal steps of ``dt_s`` (boundaries
t₀ + k·dt, the last one the period's end) and splits the step in which a delayed command is
released. Here the period is cut into the same pieces for every candidate, one spare piece
taking the release split (length 0 for the others), and the pieces are integrated as arrays
of shape (N, K + 1) instead of K + 1 Python steps:

* the lag over piece j: with E_j = e^(−h_j/τ) = 1 + expm1(−h_j/τ) and the target T_j, the gap
  to the target at the start of the piece is g_j = g₀ Π_{l<j} E_l while the target is
  constant (a cumulative product), restarted at the piece where the released command acts;
* the distance (and the heading change) of piece j: T_j h_j − g_j τ expm1(−h_j/τ), as
  :func:`sim_jackal.kinematic._lag` computes it;
* the heading at each piece start is a cumulative sum (the same additions in the same order),
  and the position advances along the arc, Δx = s sinc(Δθ/2) cos(θ + Δθ/2).

The command FIFO is a ring buffer per candidate (one push per period, for all candidates).
A command acceleration limit (``cmd_max_linear_accel_mps2``, ``cmd_max_angular_accel_radps2``,
:class:`sim_jackal.delay.CommandDelay`) is applied at the push with the same formula
(:func:`sim_jackal.delay.rate_limit`), the period as Δt.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from sim_jackal.dynamic.params import JackalParams
from sim_jackal.kinematic import step_boundaries

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt

    from hrbr_fuzzy_nav.types import FloatArray
    from sim_jackal.kinematic import KinematicParams

    IntArray = npt.NDArray[np.int64]

__all__ = ['BatchKinematic', 'BatchState']

_TIME_TOL_S = 1e-12
"""Two times closer than this are the same instant (as in :mod:`sim_jackal.kinematic`)."""

_DRIVE = JackalParams()


@dataclass(frozen=True)
class BatchState:
    """Poses of the N vehicles (arrays of shape (N,)); yaw wrapped to (−π, π]."""

    t_s: float
    x_m: FloatArray
    y_m: FloatArray
    yaw_rad: FloatArray


@dataclass(frozen=True)
class _LagLayout:
    """Decay products of the two lags over a piece layout (shapes (2N, P) unless noted).

    Stacked: the speed lag's N rows, then the turn lag's N rows.
    """

    new: FloatArray  # 1.0 on the pieces under the new target
    at_switch: FloatArray  # (2N,): Π of the decay factors before the switch piece
    before: FloatArray  # Π of the factors before each piece (old target; 0 after the switch)
    after: FloatArray  # Π of the factors since the switch (new target; 0 before it)
    tau_decay: FloatArray
    last_factor: FloatArray  # (2N,)


@dataclass(frozen=True)
class _PieceLayout:
    """The pieces of one control period per candidate, and both lags' decay products."""

    h: FloatArray  # (2N, P): the piece lengths, twice (speed rows, turn rows)
    inside: npt.NDArray[np.bool_]  # (N,): the released command acts in this period
    inside_twice: npt.NDArray[np.bool_]  # (2N,)
    lags: _LagLayout


def _column(params: Sequence[KinematicParams], name: str) -> FloatArray:
    return np.array([float(getattr(p, name)) for p in params], dtype=np.float64)


class BatchKinematic:
    """N kinematic Jackals stepped together (module doc).

    The speed and the yaw rate are integrated as one stacked array of 2N rows (the speed lags,
    then the turn lags): the same element-wise arithmetic in half the array operations.

    Args:
        params: one parameter set per candidate, all with the same ``dt_s`` (the
            ``use_wheel_saturation`` mode may differ).

    Raises:
        ParamError: no candidates, or different ``dt_s``.
    """

    name = 'kinematic'

    def __init__(self, params: Sequence[KinematicParams]) -> None:
        if not params:
            msg = 'BatchKinematic: needs at least one parameter set'
            raise ParamError(msg)
        if len({p.dt_s for p in params}) != 1:
            msg = 'BatchKinematic: all candidates need the same dt_s'
            raise ParamError(msg)
        self.size = len(params)
        self.use_wheel_saturation = np.array([p.use_wheel_saturation for p in params])
        self._wheel_twice = np.concatenate([self.use_wheel_saturation] * 2)
        self._any_wheel = bool(self.use_wheel_saturation.any())
        self.dt_s = params[0].dt_s
        self.delay_s = _column(params, 'delay_s')
        self.speed_gain = _column(params, 'speed_gain')
        self.turn_gain = _column(params, 'turn_gain')
        self.half_track_m = _column(params, 'effective_half_track_m')
        self.v_max = _column(params, 'max_linear_vel_mps')
        self.w_max = _column(params, 'max_angular_vel_radps')
        self._tau = np.concatenate(
            [_column(params, 'speed_time_constant_s'), _column(params, 'turn_time_constant_s')]
        )[:, None]
        self._gain = np.concatenate([self.speed_gain, self.turn_gain])
        self._limit = np.concatenate([self.v_max, self.w_max])
        self._neg_limit = -self._limit
        self._accel = np.concatenate(
            [
                _column(params, 'cmd_max_linear_accel_mps2'),
                _column(params, 'cmd_max_angular_accel_radps2'),
            ]
        )
        self._limited_any = bool(np.any(self._accel > 0.0))
        self._last_cmd = np.zeros(2 * self.size)  # the previous (rate-limited) command
        self._rows = np.arange(self.size)
        self._t_s = 0.0
        self._x = np.zeros(self.size)
        self._y = np.zeros(self.size)
        self._yaw = np.zeros(self.size)
        self._vw = np.zeros(2 * self.size)  # speed and yaw rate, stacked
        self._queue_len = 1
        self._ring_r = np.zeros((1, self.size))  # release times, one row per slot
        self._ring_cmd = np.zeros((2, 1, self.size))  # commanded (v, ω) per slot
        self._pushed = 0
        self._head = np.zeros(self.size, dtype=np.int64)
        self._active_cmd = np.zeros(2 * self.size)
        self._active_t = self._targets(self._active_cmd)
        self._last_period = -1.0
        self._period_pieces: tuple[int, float] = (0, 0.0)
        self._layouts: dict[tuple[int, bytes], _PieceLayout] = {}

    def reset(self, *, x_m: float, y_m: float, yaw_rad: float) -> BatchState:
        """Put every vehicle at rest at the same pose, time 0, with empty delay lines."""
        self._t_s = 0.0
        self._x = np.full(self.size, float(x_m))
        self._y = np.full(self.size, float(y_m))
        self._yaw = np.full(self.size, float(yaw_rad))
        self._vw = np.zeros(2 * self.size)
        self._last_cmd = np.zeros(2 * self.size)
        self._pushed = 0
        self._head = np.zeros(self.size, dtype=np.int64)
        self._active_cmd = np.zeros(2 * self.size)
        self._active_t = self._targets(self._active_cmd)
        return self.state

    @property
    def state(self) -> BatchState:
        """Return the current poses."""
        return BatchState(self._t_s, self._x.copy(), self._y.copy(), wrap_to_pi(self._yaw))

    # ------------------------------------------------------------------ the command FIFO

    def _ensure_ring(self, period_s: float) -> None:
        if period_s == self._last_period:
            return
        if period_s < self.dt_s:
            msg = f'BatchKinematic: the control period {period_s} s must be >= dt_s {self.dt_s} s'
            raise ParamError(msg)
        needed = math.ceil(float(np.max(self.delay_s)) / period_s) + 3
        if needed > self._queue_len:
            self._queue_len = needed
            self._ring_r = np.zeros((needed, self.size))
            self._ring_cmd = np.zeros((2, needed, self.size))
            if self._pushed:
                msg = 'BatchKinematic: the control period changed during a run'
                raise ParamError(msg)
        # The internal steps of a period (step_boundaries): `whole` steps of dt_s, the last
        # one ending at the period's end, plus one if a remainder is left.
        ratio = period_s / self.dt_s
        whole = round(ratio) if abs(ratio - round(ratio)) < 1e-9 else math.floor(ratio)
        self._period_pieces = (whole, whole * self.dt_s)
        self._last_period = period_s

    def _head_release(self) -> FloatArray:
        slot = self._head % self._queue_len
        release = self._ring_r[slot, self._rows]
        return np.where(self._head < self._pushed, release, np.inf)

    def _head_command(self, slot: IntArray) -> FloatArray:
        """The commands (v, ω) at each candidate's ``slot``, stacked (2N,)."""
        command: FloatArray = self._ring_cmd[:, slot, self._rows].reshape(-1)
        return command

    def _pop_until(self, t_s: float) -> None:
        """Make the newest command released by ``t_s`` active (``CommandDelay.active``)."""
        while True:
            due = self._head_release() <= t_s + 1e-12
            if not due.any():
                return
            slot = self._head % self._queue_len
            self._active_cmd = np.where(
                np.concatenate([due, due]), self._head_command(slot), self._active_cmd
            )
            self._head = self._head + due
            self._active_t = self._targets(self._active_cmd)

    # ------------------------------------------------------------------ targets and lags

    def _targets(self, command: FloatArray) -> FloatArray:
        """Lag targets (v*, ω*), stacked, of delayed commands (``KinematicJackal._integrate``)."""
        target: FloatArray = np.minimum(
            self._limit, np.maximum(self._neg_limit, self._gain * command)
        )
        if not self._any_wheel:
            return target
        size = self.size
        linear = command[:size]
        angular = command[size:]
        v_c = np.minimum(self.v_max, np.maximum(-self.v_max, linear))
        w_c = np.minimum(self.w_max, np.maximum(-self.w_max, angular))
        g = _DRIVE.cmd_linear_gain
        c = _DRIVE.cmd_angular_gain_m
        limit = _DRIVE.wheel_speed_limit_mps
        left = np.minimum(limit, np.maximum(-limit, g * v_c - c * w_c))
        right = np.minimum(limit, np.maximum(-limit, g * v_c + c * w_c))
        wheel = np.concatenate(
            [self.speed_gain * 0.5 * (left + right), (right - left) / (2.0 * self.half_track_m)]
        )
        mixed: FloatArray = np.where(self._wheel_twice, wheel, target)
        return mixed

    @staticmethod
    def _lag_layout(h: FloatArray, switch: IntArray, tau: FloatArray) -> _LagLayout:
        """Precompute what a lag needs of a piece layout (see :meth:`_lag`)."""
        pieces = np.arange(h.shape[1])[None, :]
        new = pieces >= switch
        with np.errstate(divide='ignore', invalid='ignore'):
            ratio = np.where(h > 0.0, -h / tau, 0.0)
        decay_minus_one = np.expm1(ratio)
        factor = 1.0 + decay_minus_one
        ones = np.ones((h.shape[0], 1))
        prod_first = np.cumprod(np.concatenate([ones, np.where(new, 1.0, factor)], axis=1), axis=1)
        prod_second = np.cumprod(
            np.concatenate([ones, np.where(new, factor, 1.0)], axis=1), axis=1
        )
        taken = np.minimum(switch, h.shape[1])
        return _LagLayout(
            new=new.astype(np.float64),
            at_switch=np.take_along_axis(prod_first, taken, axis=1)[:, 0],
            before=np.where(new, 0.0, prod_first[:, :-1]),
            after=np.where(new, prod_second[:, :-1], 0.0),
            tau_decay=tau * decay_minus_one,
            last_factor=factor[:, -1],
        )

    @staticmethod
    def _lag(
        value: FloatArray,
        target_old: FloatArray,
        target_new: FloatArray,
        h: FloatArray,
        layout: _LagLayout,
    ) -> tuple[FloatArray, FloatArray]:
        """Advance first-order lags over the pieces; return (end values, per-piece integrals).

        Args:
            value: start values, shape (R,) (R = 2N: the speeds, then the yaw rates).
            target_old: targets before the switch, shape (R,).
            target_new: targets from the switch piece on, shape (R,).
            h: piece lengths, shape (R, P) (0 for a spare piece).
            layout: the layout's precomputed decay products.

        Returns:
            The values after the last piece, shape (R,), and ∫ value dt per piece, (R, P)
            (0 for an empty piece: h and expm1(0) are 0 there).
        """
        target = target_old[:, None] + (target_new - target_old)[:, None] * layout.new
        gap0 = value - target_old
        gap_new = target_old + gap0 * layout.at_switch - target_new
        gap = gap0[:, None] * layout.before + gap_new[:, None] * layout.after
        integral = target * h - gap * layout.tau_decay
        end_value = target[:, -1] + gap[:, -1] * layout.last_factor
        return end_value, integral

    def _layout(self, t_start: float, duration_s: float, release: FloatArray) -> _PieceLayout:
        """Cut the period into pieces for every candidate (module doc), cached by release phase.

        The release of each candidate falls at the same offset into every period (its delay
        modulo the period), so after the first periods the layout comes from the cache; the
        offsets are compared to 1e-10 s. The boundaries of the period (``step_boundaries``)
        are built only when the layout is not in the cache.
        """
        t_end = t_start + duration_s
        whole, whole_s = self._period_pieces
        size = whole + 2 if whole == 0 or t_end - (t_start + whole_s) > _TIME_TOL_S else whole + 1
        inside = release < t_end - _TIME_TOL_S
        offset = np.where(inside, release - t_start, -1.0)
        key = (size, (offset * 1e10).round().astype(np.int64).tobytes())
        cached = self._layouts.get(key)
        if cached is not None:
            return cached
        bounds = np.array([t_start, *step_boundaries(t_start, duration_s, self.dt_s)])
        pieces = bounds.size  # K sub-intervals + 1 spare piece
        k_steps = pieces - 1
        index = np.searchsorted(bounds, np.where(inside, release, t_end))
        index = np.clip(index, 1, k_steps)
        lo = bounds[index - 1]
        hi = bounds[index]
        at_lo = release <= lo + _TIME_TOL_S
        at_hi = release >= hi - _TIME_TOL_S
        split = inside & ~at_lo & ~at_hi
        # s: the sub-interval holding the split (K: none); switch: first piece on the new cmd.
        s = np.where(split, index - 1, k_steps)
        switch = np.where(
            split, index, np.where(inside & at_lo, index - 1, np.where(inside, index, pieces + 1))
        )
        j = np.arange(pieces)[None, :]
        s_col = s[:, None]
        r_col = np.where(split, release, t_end)[:, None]
        padded = np.concatenate([bounds, bounds[-1:]])
        start = np.where(j <= s_col, padded[j], np.where(j == s_col + 1, r_col, padded[j - 1]))
        end = np.where(j < s_col, padded[j + 1], np.where(j == s_col, r_col, padded[j]))
        h = np.where(split[:, None] | (j < k_steps), end - start, 0.0)
        h_twice = np.concatenate([h, h])
        switch_twice = np.concatenate([switch, switch])[:, None]
        layout = _PieceLayout(
            h=h_twice,
            inside=inside,
            inside_twice=np.concatenate([inside, inside]),
            lags=self._lag_layout(h_twice, switch_twice, self._tau),
        )
        if len(self._layouts) > 64:
            self._layouts.clear()
        self._layouts[key] = layout
        return layout

    # ------------------------------------------------------------------ stepping

    def _rate_limit(
        self, linear_vel_cmd: FloatArray, angular_vel_cmd: FloatArray, period_s: float
    ) -> tuple[FloatArray, FloatArray]:
        """The commands after the acceleration limits (:func:`sim_jackal.delay.rate_limit`)."""
        command = np.concatenate(
            [np.asarray(linear_vel_cmd, dtype=np.float64), np.asarray(angular_vel_cmd)]
        )
        step = self._accel * period_s
        prev = self._last_cmd
        limited = np.where(
            self._accel > 0.0, np.minimum(prev + step, np.maximum(prev - step, command)), command
        )
        self._last_cmd = limited
        return limited[: self.size], limited[self.size :]

    def step(
        self, linear_vel_cmd: FloatArray, angular_vel_cmd: FloatArray, duration_s: float
    ) -> BatchState:
        """Give each vehicle its command now and advance ``duration_s`` of simulated time.

        Args:
            linear_vel_cmd: commanded forward speeds, shape (N,) [m/s].
            angular_vel_cmd: commanded yaw rates, shape (N,) [rad/s].
            duration_s: the control period [s], ≥ ``dt_s``.

        Returns:
            The poses at the end of the period.
        """
        self._ensure_ring(duration_s)
        t_start = self._t_s
        slot = self._pushed % self._queue_len
        self._ring_r[slot] = t_start + self.delay_s
        if self._limited_any:
            linear_vel_cmd, angular_vel_cmd = self._rate_limit(
                linear_vel_cmd, angular_vel_cmd, duration_s
            )
        self._ring_cmd[0, slot] = linear_vel_cmd
        self._ring_cmd[1, slot] = angular_vel_cmd
        self._pushed += 1
        # Every queue holds at least the command just pushed: the head's release is finite.
        head_slot = self._head % self._queue_len
        release = self._ring_r[head_slot, self._rows]
        if (release <= t_start + 1e-12).any():
            self._pop_until(t_start)
            head_slot = self._head % self._queue_len
            release = self._head_release()
        new_cmd = self._head_command(head_slot)
        layout = self._layout(t_start, duration_s, release)
        old_t = self._active_t
        new_t = self._targets(new_cmd)
        vw_end, integral = self._lag(self._vw, old_t, new_t, layout.h, layout.lags)
        size = self.size
        distance = integral[:size]
        dyaw = integral[size:]
        half = 0.5 * dyaw
        # sinc(Δθ/2): the series 1 − h²/6 + h⁴/120 is exact to rounding for |h| < 0.01 (the
        # next term is below 2e-16 relative), i.e. |ω| < 20 rad/s over 1 ms; sin(h)/h beyond.
        h2 = half * half
        sinc = 1.0 - h2 / 6.0 * (1.0 - h2 / 20.0)
        wide = np.abs(half) >= 0.01
        if wide.any():
            with np.errstate(divide='ignore', invalid='ignore'):
                sinc = np.where(wide, np.sin(half) / half, sinc)
        chord = distance * sinc
        turned = np.cumsum(dyaw, axis=1)  # heading change at each piece's end
        heading = self._yaw[:, None] + (turned - half)  # the heading at each piece's middle
        self._x = self._x + (chord * np.cos(heading)).sum(axis=1)
        self._y = self._y + (chord * np.sin(heading)).sum(axis=1)
        self._yaw = self._yaw + turned[:, -1]
        self._vw = vw_end
        # The released command is active after this period if it acted inside it.
        acted = layout.inside_twice
        self._active_cmd = np.where(acted, new_cmd, self._active_cmd)
        self._active_t = np.where(acted, new_t, old_t)
        self._head = self._head + layout.inside
        self._t_s = t_start + duration_s
        return self.state
