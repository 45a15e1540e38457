"""Tests of the kinematic Jackal against closed-form solutions of its equations.

``UNICYCLE`` (``use_wheel_saturation=False``) is the pure unicycle of the first version; the
default is the wheel front end (rim mapping of PAPER.md §5 with its 2.2 m/s clamp), whose
targets are worked by hand below from g = 0.9782, c = 0.275 m.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pytest

from sim_jackal.dynamic.params import JackalParams
from sim_jackal.errors import SimConfigError
from sim_jackal.kinematic import KinematicJackal, KinematicParams

if TYPE_CHECKING:
    from sim_jackal.base import VehicleModel, VehicleState

UNICYCLE = {'use_wheel_saturation': False}
INSTANT = {'delay_s': 0.0, 'speed_time_constant_s': 0.0, 'turn_time_constant_s': 0.0}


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
    model = KinematicJackal(use_wheel_saturation=False, dt_s=dt_s, speed_time_constant_s=tau)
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
    model = KinematicJackal(
        use_wheel_saturation=False, speed_gain=0.9, delay_s=0.0, speed_time_constant_s=0.0
    )
    state = _drive(model, [(1.0, 0.0)] * 10, 0.1)[-1]
    # No lag, no delay: v = 0.9·1.0 m/s at once; x = 0.9 m/s · 1 s.
    assert state.v_mps == pytest.approx(0.9)
    assert state.x_m == pytest.approx(0.9)


@pytest.mark.parametrize(('v', 'w'), [(1.0, 0.5), (2.0, -4.0), (0.5, 2.0)])
def test_steady_turn_is_circle_of_radius_v_over_omega(v: float, w: float) -> None:
    # No lags, no delay: from (0, 0) heading +x the robot moves on the circle of centre
    # (0, v/ω), radius |v/ω|: x = R sin(ωt), y = R (1 − cos(ωt)) with R = v/ω.
    model = KinematicJackal(**UNICYCLE, **INSTANT)  # type: ignore[arg-type]
    radius = v / w
    for state in _drive(model, [(v, w)] * 200, 0.01):
        t = state.t_s
        assert state.x_m == pytest.approx(radius * math.sin(w * t), abs=1e-9)
        assert state.y_m == pytest.approx(radius * (1.0 - math.cos(w * t)), abs=1e-9)
        assert state.yaw_rad == pytest.approx(math.remainder(w * t, 2 * math.pi), abs=1e-9)


def test_steady_turn_with_lags_settles_on_circle() -> None:
    # With the default lags, delay and wheel front end, after the transient the points lie on
    # one circle (centre found from the points, independent of the model). (1.2, 0.8) does not
    # saturate: v_l = 0.9782·1.2 − 0.275·0.8 = 0.95384, v_r = 1.39384, so v* = 1.17384 m/s and
    # ω* = 0.44 / (2·0.275) = 0.8 rad/s: radius 1.17384 / 0.8 = 1.4673 m.
    model = KinematicJackal()
    states = _drive(model, [(1.2, 0.8)] * 400, 0.02)[200:]  # t in [4, 8] s, well after 5 τ
    pts = np.array([(s.x_m, s.y_m) for s in states])
    # Least-squares circle: x² + y² = 2 a x + 2 b y + c.
    lhs = np.column_stack((2 * pts[:, 0], 2 * pts[:, 1], np.ones(len(pts))))
    (a, b, c), *_ = np.linalg.lstsq(lhs, (pts**2).sum(axis=1), rcond=None)
    radius = math.sqrt(c + a * a + b * b)
    assert radius == pytest.approx(1.4673, abs=1e-6)
    assert np.hypot(pts[:, 0] - a, pts[:, 1] - b) == pytest.approx(
        np.full(len(pts), 1.4673), abs=1e-6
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
    model = KinematicJackal(use_wheel_saturation=False, delay_s=0.0755, speed_time_constant_s=tau)
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    model.step(1.0, 0.0, 0.075)
    assert model.state.v_mps == 0.0
    state = model.step(1.0, 0.0, 0.001)  # t = 0.076: 0.5 ms of response
    assert state.v_mps == pytest.approx(1.0 - math.exp(-0.0005 / tau), rel=1e-12)
    assert state.x_m == pytest.approx(0.0005 - tau * (1.0 - math.exp(-0.0005 / tau)), rel=1e-9)


def test_command_waits_for_the_delay() -> None:
    model = KinematicJackal(use_wheel_saturation=False)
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
    state = _drive(KinematicJackal(use_wheel_saturation=False), [command] * 100, 0.05)[-1]
    assert (state.v_mps, state.omega_radps) == pytest.approx(expected, abs=1e-9)


def test_limits_apply_after_the_gains() -> None:
    model = KinematicJackal(use_wheel_saturation=False, speed_gain=2.0, turn_gain=3.0)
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


@pytest.mark.parametrize('use_wheel_saturation', [True, False])
def test_deterministic(*, use_wheel_saturation: bool) -> None:
    rng = np.random.default_rng(3)
    commands = [(float(v), float(w)) for v, w in rng.uniform((-2, -4), (2, 4), size=(300, 2))]
    first = _drive(KinematicJackal(use_wheel_saturation=use_wheel_saturation), commands, 0.0173)
    second = _drive(KinematicJackal(use_wheel_saturation=use_wheel_saturation), commands, 0.0173)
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
        ('effective_half_track_m', 0.0),
        ('effective_half_track_m', -0.2),
        ('effective_half_track_m', math.nan),
        ('use_wheel_saturation', 1),
        ('use_wheel_saturation', 'yes'),
        ('dt_s', 0.0),
        ('dt_s', 0.5),
    ],
)
def test_invalid_parameter_raises_naming_it(name: str, value: object) -> None:
    with pytest.raises(SimConfigError, match=name):
        KinematicJackal(**{name: value})  # type: ignore[arg-type]
    with pytest.raises(SimConfigError, match=name):
        KinematicParams(**{name: value})  # type: ignore[arg-type]


def test_params_and_keywords_are_exclusive() -> None:
    with pytest.raises(SimConfigError, match='either params'):
        KinematicJackal(params=KinematicParams(), delay_s=0.1)


def test_params_object_is_used() -> None:
    params = KinematicParams(delay_s=0.0, speed_time_constant_s=0.0)
    model = KinematicJackal(params=params)
    assert model.params is params
    # Wheel mode: both rims at 0.9782·1.0 m/s, so 0.9782 m/s for 0.5 s.
    assert _drive(model, [(1.0, 0.0)], 0.5)[-1].x_m == pytest.approx(0.4891)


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


# --- The wheel front end (use_wheel_saturation, the default) ---------------------------------
#
# Hand-worked rim targets, g = 0.9782, c = 0.275 m, clamp 2.2 m/s (PAPER.md §5):
#   v = 2, ω = +4: v_l = 1.9564 − 1.1 = 0.8564, v_r = 1.9564 + 1.1 = 3.0564 → 2.2 (right clamps)
#       v* = (0.8564 + 2.2)/2 = 1.5282;  ω* = (2.2 − 0.8564)/(2 b) = 1.3436/(2 b)
#   v = 2, ω = −4: the mirror image, the left wheel clamps: v* = 1.5282, ω* = −1.3436/(2 b)
#   v = −2, ω = +4: v_l = −3.0564 → −2.2 (left clamps), v_r = −0.8564:
#       v* = −1.5282, ω* = +1.3436/(2 b)
#   v = 1, ω = 2: v_l = 0.4282, v_r = 1.5282 (no clamp): v* = 0.9782, ω* = 1.1/(2 b)
#   v = 0, ω = 4: v_l = −1.1, v_r = 1.1: v* = 0, ω* = 2.2/(2 b)


@pytest.mark.parametrize(
    ('command', 'half_track_m', 'expected'),
    [
        ((2.0, 4.0), 0.275, (1.5282, 1.3436 / 0.55)),  # ω* = 2.44291 instead of 4
        ((2.0, 4.0), 0.25, (1.5282, 1.3436 / 0.5)),  # ω* = 2.6872
        ((2.0, -4.0), 0.25, (1.5282, -1.3436 / 0.5)),
        ((-2.0, 4.0), 0.25, (-1.5282, 1.3436 / 0.5)),
        ((1.0, 2.0), 0.25, (0.9782, 1.1 / 0.5)),  # below the clamp ω* = (c / b) ω = 2.2
        ((0.0, 4.0), 0.25, (0.0, 2.2 / 0.5)),  # may exceed ±4: the rims bound it, not the box
    ],
)
def test_wheel_front_end_hand_worked_targets(
    command: tuple[float, float], half_track_m: float, expected: tuple[float, float]
) -> None:
    model = KinematicJackal(effective_half_track_m=half_track_m, **INSTANT)  # type: ignore[arg-type]
    state = _drive(model, [command] * 5, 0.02)[-1]
    assert (state.v_mps, state.omega_radps) == pytest.approx(expected, abs=1e-12)


def test_wheel_front_end_speed_gain_scales_v_only() -> None:
    model = KinematicJackal(speed_gain=0.9, effective_half_track_m=0.25, **INSTANT)  # type: ignore[arg-type]
    state = _drive(model, [(2.0, 4.0)], 0.02)[-1]
    # v* = 0.9 · 1.5282 = 1.37538; ω* is the rim difference over 2 b, unchanged: 2.6872.
    assert (state.v_mps, state.omega_radps) == pytest.approx((1.37538, 2.6872), abs=1e-12)


def test_wheel_front_end_saturates_at_v2_above_0_886_radps() -> None:
    # At v = 2 the outer rim reaches 2.2 m/s at ω = (2.2 − 1.9564)/0.275 = 0.885818 rad/s.
    # Just below, nothing clamps: v* = 1.9564, ω* = ω. Just above, v* drops below 1.9564 and
    # ω* falls short of ω.
    below = _drive(KinematicJackal(**INSTANT), [(2.0, 0.885)], 0.02)[-1]  # type: ignore[arg-type]
    assert (below.v_mps, below.omega_radps) == pytest.approx((1.9564, 0.885), abs=1e-12)
    above = _drive(KinematicJackal(**INSTANT), [(2.0, 0.9)], 0.02)[-1]  # type: ignore[arg-type]
    # v_l = 1.9564 − 0.2475 = 1.7089, v_r → 2.2: v* = 1.95445, ω* = 0.4911/0.55 = 0.892909.
    assert (above.v_mps, above.omega_radps) == pytest.approx((1.95445, 0.4911 / 0.55), abs=1e-12)


def test_wheel_front_end_clamps_the_command_to_the_box_first() -> None:
    # (5, −10) is clamped to (2, −4) before the mapping: the left wheel clamps, as for (2, −4).
    state = _drive(KinematicJackal(**INSTANT), [(5.0, -10.0)], 0.02)[-1]  # type: ignore[arg-type]
    assert (state.v_mps, state.omega_radps) == pytest.approx((1.5282, -1.3436 / 0.55), abs=1e-12)


def test_wheel_front_end_uses_the_dynamic_models_constants() -> None:
    # One concept, one place: the default half track is the mapping's c of JackalParams.
    assert KinematicParams().effective_half_track_m == JackalParams().cmd_angular_gain_m
    assert KinematicParams().use_wheel_saturation is True


def test_flag_off_reproduces_the_unicycle_bit_for_bit() -> None:
    # Golden values: the state of the model of commit fc8830b (sim_jackal/kinematic.py before
    # the wheel front end existed) after this exact run, printed with float.hex. The commands
    # exceed the box (±2.5 m/s, ±5 rad/s), so the old clamps are exercised too.
    rng = np.random.default_rng(11)
    commands = [(float(v), float(w)) for v, w in rng.uniform((-2.5, -5), (2.5, 5), size=(250, 2))]
    model = KinematicJackal(
        use_wheel_saturation=False,
        delay_s=0.0813,
        speed_time_constant_s=0.13,
        turn_time_constant_s=0.07,
        speed_gain=0.93,
        turn_gain=1.12,
        dt_s=0.0017,
    )
    model.reset(x_m=0.5, y_m=-1.0, yaw_rad=2.0)
    states = [model.step(v, w, 0.02) for v, w in commands]
    golden = {
        49: ('0x1.0000000000002p+0', '0x1.059ec986f0677p-1', '-0x1.2d40269487a36p+0',
             '0x1.5d510f515e726p+0', '-0x1.b0e0490f1298dp-2', '-0x1.7a4d74edf5e88p-4'),
        149: ('0x1.8000000000005p+1', '0x1.db15f24d23656p-2', '-0x1.5d6fe10e941f6p+0',
              '0x1.75554fde733a7p+0', '-0x1.e4662922724bep-2', '-0x1.e28711a20dcbcp-2'),
        249: ('0x1.3ffffffffffebp+2', '0x1.0472bfd55c5b4p-1', '-0x1.645c40372daf1p+0',
              '0x1.1881528e57de2p+0', '-0x1.a110320b162d6p-4', '-0x1.5fb4eeedf2492p+0'),
    }  # fmt: skip
    for k, expected in golden.items():
        s = states[k]
        got = (s.t_s, s.x_m, s.y_m, s.yaw_rad, s.v_mps, s.omega_radps)
        assert tuple(value.hex() for value in got) == expected


@pytest.mark.parametrize(
    ('kwargs', 'match'),
    [
        ({'turn_gain': 0.9121}, 'turn_gain must be 1 with use_wheel_saturation'),
        (
            {'use_wheel_saturation': False, 'effective_half_track_m': 0.25},
            'effective_half_track_m is used only with use_wheel_saturation',
        ),
    ],
)
def test_a_parameter_of_the_other_mode_is_refused(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(SimConfigError, match=match):
        KinematicParams(**kwargs)  # type: ignore[arg-type]


def test_from_mapping_reads_the_flag() -> None:
    params = KinematicParams.from_mapping(
        {'use_wheel_saturation': False, 'turn_gain': 0.9}, source='k.yaml'
    )
    assert params == KinematicParams(use_wheel_saturation=False, turn_gain=0.9)
    params = KinematicParams.from_mapping({'effective_half_track_m': 0.25}, source='k.yaml')
    assert (params.use_wheel_saturation, params.effective_half_track_m) == (True, 0.25)


@pytest.mark.parametrize(
    ('data', 'match'),
    [
        ({'use_wheel_saturation': 'no'}, r'k\.yaml: use_wheel_saturation must be true or false'),
        ({'use_wheel_saturation': 0}, r'k\.yaml: use_wheel_saturation must be true or false'),
        ({'effective_half_track_m': 'wide'}, r'k\.yaml: effective_half_track_m must be a number'),
        # A config of the old unicycle (turn_gain fitted, no flag) is refused, not misread.
        ({'turn_gain': 0.9121}, r'k\.yaml: turn_gain must be 1 with use_wheel_saturation'),
    ],
)
def test_from_mapping_bad_flag_or_mode_names_file_and_key(
    data: dict[str, object], match: str
) -> None:
    with pytest.raises(SimConfigError, match=match):
        KinematicParams.from_mapping(data, source='k.yaml')


@pytest.mark.parametrize('use_wheel_saturation', [False, True])
def test_command_acceleration_limit_turns_an_omega_step_into_a_ramp(
    *, use_wheel_saturation: bool
) -> None:
    # No lag and no delay: the yaw rate is the (rate-limited) command, 25 rad/s² as the
    # Jackal's controller (jackal_control/config/control.yaml); in the wheel mode the default
    # half track is the mapping's c, so ω* = ω_c below the rim limit.
    sim = KinematicJackal(
        use_wheel_saturation=use_wheel_saturation,
        delay_s=0.0,
        turn_time_constant_s=0.0,
        cmd_max_angular_accel_radps2=25.0,
    )
    sim.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    rates = [sim.step(0.0, 0.8, 0.01).omega_radps for _ in range(5)]
    assert rates == pytest.approx([0.25, 0.5, 0.75, 0.8, 0.8], abs=1e-12)


def test_command_acceleration_limits_off_give_the_same_trajectory() -> None:
    rng = np.random.default_rng(3)
    plain = KinematicJackal(use_wheel_saturation=False, speed_gain=0.8)
    zero = KinematicJackal(
        use_wheel_saturation=False,
        speed_gain=0.8,
        cmd_max_linear_accel_mps2=0.0,
        cmd_max_angular_accel_radps2=0.0,
    )
    limited = KinematicJackal(
        use_wheel_saturation=False, speed_gain=0.8, cmd_max_angular_accel_radps2=25.0
    )
    states = []
    for sim in (plain, zero, limited):
        sim.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    for _ in range(100):
        v, w = rng.uniform(0.0, 2.0), rng.uniform(-4.0, 4.0)
        states = [sim.step(v, w, 0.02) for sim in (plain, zero, limited)]
    assert states[0] == states[1]
    assert states[2].yaw_rad != pytest.approx(states[0].yaw_rad, abs=1e-3)


@pytest.mark.parametrize('name', ['cmd_max_linear_accel_mps2', 'cmd_max_angular_accel_radps2'])
@pytest.mark.parametrize('value', [-0.1, math.nan, math.inf])
def test_invalid_command_acceleration_limit_is_refused(name: str, value: float) -> None:
    with pytest.raises(SimConfigError, match=name):
        KinematicParams(**{name: value})  # type: ignore[arg-type]
    with pytest.raises(SimConfigError, match=f'cfg.yaml: {name}'):
        KinematicParams.from_mapping({name: value}, source='cfg.yaml')
