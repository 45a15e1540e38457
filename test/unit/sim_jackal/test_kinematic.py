"""Tests of the kinematic Jackal against closed-form solutions of its equations."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pytest

from sim_jackal.errors import SimConfigError
from sim_jackal.kinematic import KinematicJackal, KinematicParams

if TYPE_CHECKING:
    from sim_jackal.base import VehicleModel, VehicleState


def _drive(
    model: KinematicJackal, commands: list[tuple[float, float]], period_s: float
) -> list[VehicleState]:
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    return [model.step(v, w, period_s) for v, w in commands]


def test_implements_vehicle_model_protocol() -> None:
    model: VehicleModel = KinematicJackal()  # checked by mypy
    assert model.name == 'kinematic'
    state = model.reset(x_m=1.0, y_m=2.0, yaw_rad=0.5)
    assert (state.t_s, state.x_m, state.y_m, state.yaw_rad) == (0.0, 1.0, 2.0, 0.5)
    assert model.state is state


@pytest.mark.parametrize('dt_s', [0.001, 0.0007, 0.01])
def test_straight_line_follows_first_order_lag(dt_s: float) -> None:
    # v_c = 1.5 m/s from t = 0, delay d = 0.075 s, τ = 0.1 s. For t > d, with u = t − d:
    #   v(t) = 1.5 (1 − e^(−u/τ)),  x(t) = 1.5 (u − τ (1 − e^(−u/τ))),  y = 0.
    # Exact integration: the result does not depend on dt_s.
    tau = 0.1
    model = KinematicJackal(dt_s=dt_s, speed_time_constant_s=tau)
    states = _drive(model, [(1.5, 0.0)] * 100, 0.01)
    for state in states:
        u = max(0.0, state.t_s - 0.075)
        assert state.v_mps == pytest.approx(1.5 * (1.0 - math.exp(-u / tau)), abs=1e-12)
        assert state.x_m == pytest.approx(1.5 * (u - tau * (1.0 - math.exp(-u / tau))), abs=1e-12)
        assert state.y_m == 0.0
    assert states[-1].t_s == pytest.approx(1.0, abs=1e-12)
    # After 1 s: u = 0.925, e^(−9.25) = 9.6e−5 → v = 1.49986 m/s, x = 1.5 (0.925 − 0.09999) m.
    assert states[-1].v_mps == pytest.approx(1.49986, abs=1e-5)
    assert states[-1].x_m == pytest.approx(1.5 * 0.82501, abs=1e-5)


def test_speed_gain_scales_the_target() -> None:
    model = KinematicJackal(speed_gain=0.9, delay_s=0.0, speed_time_constant_s=0.0)
    state = _drive(model, [(1.0, 0.0)] * 10, 0.1)[-1]
    # No lag, no delay: v = 0.9·1.0 m/s at once; x = 0.9 m/s · 1 s.
    assert state.v_mps == pytest.approx(0.9)
    assert state.x_m == pytest.approx(0.9)


@pytest.mark.parametrize(('v', 'w'), [(1.0, 0.5), (2.0, -4.0), (0.5, 2.0)])
def test_steady_turn_is_circle_of_radius_v_over_omega(v: float, w: float) -> None:
    # No lags, no delay: from (0, 0) heading +x the robot moves on the circle of centre
    # (0, v/ω), radius |v/ω|: x = R sin(ωt), y = R (1 − cos(ωt)) with R = v/ω.
    model = KinematicJackal(delay_s=0.0, speed_time_constant_s=0.0, turn_time_constant_s=0.0)
    radius = v / w
    for state in _drive(model, [(v, w)] * 200, 0.01):
        t = state.t_s
        assert state.x_m == pytest.approx(radius * math.sin(w * t), abs=1e-9)
        assert state.y_m == pytest.approx(radius * (1.0 - math.cos(w * t)), abs=1e-9)
        assert state.yaw_rad == pytest.approx(math.remainder(w * t, 2 * math.pi), abs=1e-9)


def test_steady_turn_with_lags_settles_on_circle() -> None:
    # With the default lags and delay, after the transient the points lie on one circle of
    # radius v/ω = 1.2/0.8 = 1.5 m (centre found from the points, independent of the model).
    model = KinematicJackal()
    states = _drive(model, [(1.2, 0.8)] * 400, 0.02)[200:]  # t in [4, 8] s, well after 5 τ
    pts = np.array([(s.x_m, s.y_m) for s in states])
    # Least-squares circle: x² + y² = 2 a x + 2 b y + c.
    lhs = np.column_stack((2 * pts[:, 0], 2 * pts[:, 1], np.ones(len(pts))))
    (a, b, c), *_ = np.linalg.lstsq(lhs, (pts**2).sum(axis=1), rcond=None)
    radius = math.sqrt(c + a * a + b * b)
    assert radius == pytest.approx(1.5, abs=1e-6)
    assert np.hypot(pts[:, 0] - a, pts[:, 1] - b) == pytest.approx(
        np.full(len(pts), 1.5), abs=1e-6
    )


def test_delay_shifts_response_by_exactly_the_delay() -> None:
    # Same commands every 25 ms; the delayed model at t + 0.075 s equals the undelayed one at t.
    rng = np.random.default_rng(7)
    commands = [(float(v), float(w)) for v, w in rng.uniform((-1, -3), (2, 3), size=(120, 2))]
    delayed = _drive(KinematicJackal(delay_s=0.075), commands, 0.025)
    prompt = _drive(KinematicJackal(delay_s=0.0), commands, 0.025)
    for k in range(len(commands) - 3):
        late, early = delayed[k + 3], prompt[k]
        assert late.t_s == pytest.approx(early.t_s + 0.075, abs=1e-12)
        assert (late.x_m, late.y_m) == pytest.approx((early.x_m, early.y_m), abs=1e-12)
        assert late.yaw_rad == pytest.approx(early.yaw_rad, abs=1e-12)
        assert (late.v_mps, late.omega_radps) == pytest.approx(
            (early.v_mps, early.omega_radps), abs=1e-12
        )
    # Before the first release the delayed robot has not moved at all.
    assert (delayed[1].x_m, delayed[1].v_mps) == (0.0, 0.0)


def test_delay_not_a_multiple_of_the_step_is_still_exact() -> None:
    # Delay 0.0755 s with an internal step of 1 ms: the step is split at the release, so
    # v(t) = 1 − e^(−(t − 0.0755)/τ) exactly, sampled at 1 ms boundaries.
    tau = 0.1
    model = KinematicJackal(delay_s=0.0755, speed_time_constant_s=tau)
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    model.step(1.0, 0.0, 0.075)
    assert model.state.v_mps == 0.0
    state = model.step(1.0, 0.0, 0.001)  # t = 0.076: 0.5 ms of response
    assert state.v_mps == pytest.approx(1.0 - math.exp(-0.0005 / tau), rel=1e-12)
    assert state.x_m == pytest.approx(0.0005 - tau * (1.0 - math.exp(-0.0005 / tau)), rel=1e-9)


def test_command_waits_for_the_delay() -> None:
    model = KinematicJackal()
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    assert model.step(2.0, 1.0, 0.075).v_mps == 0.0  # released exactly at the end
    state = model.step(0.0, 0.0, 0.001)
    assert state.v_mps == pytest.approx(2.0 * (1.0 - math.exp(-0.001 / 0.1)), rel=1e-12)
    assert state.omega_radps == pytest.approx(1.0 * (1.0 - math.exp(-0.001 / 0.1)), rel=1e-12)


@pytest.mark.parametrize(
    ('command', 'expected'),
    [((5.0, -10.0), (2.0, -4.0)), ((-3.0, 9.0), (-2.0, 4.0)), ((1.5, 0.5), (1.5, 0.5))],
)
def test_limits_clamp(command: tuple[float, float], expected: tuple[float, float]) -> None:
    state = _drive(KinematicJackal(), [command] * 100, 0.05)[-1]  # 5 s ≫ τ
    assert (state.v_mps, state.omega_radps) == pytest.approx(expected, abs=1e-9)


def test_limits_apply_after_the_gains() -> None:
    model = KinematicJackal(speed_gain=2.0, turn_gain=3.0)
    state = _drive(model, [(1.5, 1.0)] * 100, 0.05)[-1]
    # 2·1.5 = 3 → 2 m/s; 3·1.0 = 3 rad/s (under 4).
    assert (state.v_mps, state.omega_radps) == pytest.approx((2.0, 3.0), abs=1e-9)


def test_reset_restores_rest_and_clears_delay_line() -> None:
    model = KinematicJackal()
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    for _ in range(10):
        model.step(2.0, 2.0, 0.02)
    model.step(2.0, 2.0, 0.01)  # leaves commands pending in the delay line
    state = model.reset(x_m=3.0, y_m=-1.0, yaw_rad=7.0)
    assert (state.t_s, state.x_m, state.y_m, state.v_mps, state.omega_radps) == (
        0.0,
        3.0,
        -1.0,
        0.0,
        0.0,
    )
    assert state.yaw_rad == pytest.approx(7.0 - 2 * math.pi)
    after = model.step(0.0, 0.0, 0.2)
    assert (after.x_m, after.y_m, after.v_mps, after.omega_radps) == (3.0, -1.0, 0.0, 0.0)


def test_deterministic() -> None:
    rng = np.random.default_rng(3)
    commands = [(float(v), float(w)) for v, w in rng.uniform((-2, -4), (2, 4), size=(300, 2))]
    first = _drive(KinematicJackal(), commands, 0.0173)
    second = _drive(KinematicJackal(), commands, 0.0173)
    assert first == second


def test_step_advances_exactly_duration_with_remainder() -> None:
    model = KinematicJackal(dt_s=0.001)
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    assert model.step(1.0, 0.0, 0.0025).t_s == 0.0025
    assert model.step(1.0, 0.0, 0.0).t_s == 0.0025
    assert model.step(1.0, 0.0, 0.3).t_s == pytest.approx(0.3025, abs=1e-15)


def test_internal_step_does_not_change_a_turn_much() -> None:
    # Lags and turn together are integrated along arcs per step: fine and coarse steps agree.
    commands = [(1.5, 2.0)] * 50 + [(1.0, -3.0)] * 50
    fine = _drive(KinematicJackal(dt_s=0.0001), commands, 0.02)[-1]
    coarse = _drive(KinematicJackal(dt_s=0.01), commands, 0.02)[-1]
    assert (coarse.x_m, coarse.y_m) == pytest.approx((fine.x_m, fine.y_m), abs=1e-4)
    assert coarse.yaw_rad == pytest.approx(fine.yaw_rad, abs=1e-12)  # heading is exact


def test_yaw_reported_wrapped() -> None:
    model = KinematicJackal(delay_s=0.0, turn_time_constant_s=0.0)
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    state = model.step(0.0, 4.0, 1.0)  # 4 rad
    assert state.yaw_rad == pytest.approx(4.0 - 2 * math.pi)
    assert -math.pi < state.yaw_rad <= math.pi


@pytest.mark.parametrize(
    ('name', 'value'),
    [
        ('delay_s', -0.1),
        ('speed_time_constant_s', -1.0),
        ('turn_time_constant_s', math.nan),
        ('speed_gain', 0.0),
        ('turn_gain', math.inf),
        ('max_linear_vel_mps', -2.0),
        ('max_angular_vel_radps', 0.0),
        ('dt_s', 0.0),
        ('dt_s', 0.5),
    ],
)
def test_invalid_parameter_raises_naming_it(name: str, value: float) -> None:
    with pytest.raises(SimConfigError, match=name):
        KinematicJackal(**{name: value})  # type: ignore[arg-type]
    with pytest.raises(SimConfigError, match=name):
        KinematicParams(**{name: value})


def test_params_and_keywords_are_exclusive() -> None:
    with pytest.raises(SimConfigError, match='either params'):
        KinematicJackal(params=KinematicParams(), delay_s=0.1)


def test_params_object_is_used() -> None:
    params = KinematicParams(delay_s=0.0, speed_time_constant_s=0.0)
    model = KinematicJackal(params=params)
    assert model.params is params
    assert _drive(model, [(1.0, 0.0)], 0.5)[-1].x_m == pytest.approx(0.5)


@pytest.mark.parametrize(
    ('args', 'match'),
    [
        ((math.nan, 0.0, 0.1), 'command must be finite'),
        ((0.0, math.inf, 0.1), 'command must be finite'),
        ((0.0, 0.0, -0.1), 'duration_s'),
        ((0.0, 0.0, math.nan), 'duration_s'),
    ],
)
def test_invalid_step_raises(args: tuple[float, float, float], match: str) -> None:
    model = KinematicJackal()
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    with pytest.raises(SimConfigError, match=match):
        model.step(*args)


def test_invalid_reset_pose_raises() -> None:
    with pytest.raises(SimConfigError, match='reset pose'):
        KinematicJackal().reset(x_m=math.nan, y_m=0.0, yaw_rad=0.0)


def test_from_mapping_defaults_missing_keys() -> None:
    params = KinematicParams.from_mapping(
        {'delay_s': 0.068, 'speed_gain': 0.9782}, source='config/kinematic.yaml'
    )
    assert params == KinematicParams(delay_s=0.068, speed_gain=0.9782)


def test_from_mapping_unknown_key_names_file_and_key() -> None:
    with pytest.raises(SimConfigError, match=r"config/kinematic\.yaml: unknown key 'tau_s'"):
        KinematicParams.from_mapping({'tau_s': 0.1}, source='config/kinematic.yaml')


@pytest.mark.parametrize(
    ('data', 'match'),
    [
        ({'delay_s': 'soon'}, r"k\.yaml: delay_s must be a number, got 'soon'"),
        ({'dt_s': True}, r'k\.yaml: dt_s must be a number'),
        ({'turn_gain': -1}, r'k\.yaml: turn_gain must be > 0'),
    ],
)
def test_from_mapping_bad_value_names_file_and_key(data: dict[str, object], match: str) -> None:
    with pytest.raises(SimConfigError, match=match):
        KinematicParams.from_mapping(data, source='k.yaml')
