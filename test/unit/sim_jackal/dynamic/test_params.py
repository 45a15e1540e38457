"""JackalParams: PAPER.md §5 values, the shipped config file, and refusal of bad fields."""

from __future__ import annotations

from dataclasses import replace
import math
from pathlib import Path

import pytest
import yaml

from sim_jackal.dynamic.params import (
    JackalParams,
    load_jackal_params,
    max_stable_dt_s,
    static_penetration_m,
)
from sim_jackal.errors import SimConfigError

CONFIG = Path(__file__).resolve().parents[4] / 'config' / 'jackal.yaml'


def _write(tmp_path: Path, data: object) -> Path:
    path = tmp_path / 'jackal.yaml'
    path.write_text(yaml.safe_dump(data), encoding='utf-8')
    return path


def _shipped() -> dict[str, object]:
    data = yaml.safe_load(CONFIG.read_text(encoding='utf-8'))
    assert isinstance(data, dict)
    return data


def test_defaults_are_the_paper_values() -> None:
    p = JackalParams()
    # Typed in from PAPER.md §5, not from the code.
    assert p.chassis_mass_kg == 16.523
    assert p.chassis_box_size_m == (0.420, 0.310, 0.184)
    assert p.chassis_com_m == (0.012, 0.002, 0.067)
    assert p.chassis_inertia_kgm2[0] == (0.3136, -0.0008, 0.0164)
    assert p.chassis_inertia_kgm2[2][2] == 0.4485
    assert (p.wheel_mass_kg, p.wheel_radius_m, p.wheel_width_m) == (0.477, 0.098, 0.040)
    assert p.wheel_inertia_kgm2 == (0.0013, 0.0024, 0.0013)
    hubs = p.wheel_hub_positions_m
    assert hubs[0] == (0.131, 0.187795, -0.0345)
    assert hubs[3] == (-0.131, -0.187795, -0.0345)
    assert hubs[0][0] - hubs[2][0] == pytest.approx(0.262)  # wheelbase
    assert hubs[0][1] - hubs[1][1] == pytest.approx(0.37559)  # track
    assert p.rim_points == 32
    assert (p.ground_stiffness_npm1p5, p.ground_damping_nspm1p5) == (1e6, 1000.0)
    assert p.ground_friction_mu == 0.85
    assert (p.pid_kp_nm_per_mps, p.pid_ki_nm_per_m, p.pid_kd_nm_per_mps2) == (4.0, 500.0, -0.002)
    assert (p.wheel_speed_limit_mps, p.wheel_torque_limit_nm) == (2.2, 7.0)
    assert (p.cmd_linear_gain, p.cmd_angular_gain_m) == (0.9782, 0.275)
    assert (p.delay_s, p.dt_s) == (0.075, 0.0005)
    assert p.total_mass_kg == pytest.approx(18.431)


def test_shipped_config_equals_the_defaults() -> None:
    assert load_jackal_params(CONFIG) == JackalParams()


def test_static_penetration_by_hand() -> None:
    # (18.431 kg * 9.81 / 4 / 1e6)^(2/3) = (4.52020e-5)^(2/3)
    assert static_penetration_m(JackalParams()) == pytest.approx(1.26893e-3, rel=1e-4)


def test_stability_bound_by_hand() -> None:
    # Defaults: the slip relaxation 2 D / K = 2 ms binds.
    assert max_stable_dt_s(JackalParams()) == pytest.approx(2e-3)
    # With D ten times larger the explicit tangential damping on the wheel's rolling mass binds:
    # 2 (I_yy / r²) / (D sqrt(3 δ_s)) with δ_s = 1.26893e-3 m, I_yy / r² = 0.249896 kg.
    damped = JackalParams(ground_damping_nspm1p5=1e4, dt_s=1e-4)
    expected = 2.0 * 0.249896 / (1e4 * math.sqrt(3.0 * 1.26893e-3))
    assert max_stable_dt_s(damped) == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize('dt_s', [0.0, -1e-3, 2.5e-3, 1e-7, math.nan, math.inf])
def test_bad_dt_is_refused(dt_s: float) -> None:
    with pytest.raises(SimConfigError, match='dt_s'):
        JackalParams(dt_s=dt_s)


def test_one_ms_step_is_accepted() -> None:
    assert JackalParams(dt_s=1e-3).dt_s == 1e-3


@pytest.mark.parametrize(
    ('field', 'value'),
    [
        ('chassis_mass_kg', -1.0),
        ('wheel_radius_m', 0.0),
        ('ground_friction_mu', 0.0),
        ('ground_stiffness_npm1p5', math.inf),
        ('rim_points', 2),
        ('delay_s', -0.1),
        ('wheel_torque_limit_nm', math.nan),
        ('cmd_max_linear_accel_mps2', -20.0),
        ('cmd_max_angular_accel_radps2', math.inf),
        ('cmd_max_angular_accel_radps2', math.nan),
    ],
)
def test_bad_scalar_is_refused(field: str, value: float) -> None:
    with pytest.raises(SimConfigError, match=field):
        replace(JackalParams(), **{field: value})  # type: ignore[arg-type]


def test_inertia_must_be_positive_definite() -> None:
    bad = ((1.0, 2.0, 0.0), (2.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    with pytest.raises(SimConfigError, match='positive definite'):
        JackalParams(chassis_inertia_kgm2=bad)


def test_wheel_order_is_checked() -> None:
    hubs = JackalParams().wheel_hub_positions_m
    with pytest.raises(SimConfigError, match='front_left'):
        JackalParams(wheel_hub_positions_m=(hubs[1], hubs[0], hubs[2], hubs[3]))


def test_unknown_field_names_file_and_field(tmp_path: Path) -> None:
    data = _shipped()
    data['wheel_radius'] = 0.1
    path = _write(tmp_path, data)
    with pytest.raises(SimConfigError, match=r'jackal\.yaml: unknown field .wheel_radius.'):
        load_jackal_params(path)


def test_missing_field_names_file_and_field(tmp_path: Path) -> None:
    data = _shipped()
    del data['ground_friction_mu']
    path = _write(tmp_path, data)
    with pytest.raises(SimConfigError, match=r'jackal\.yaml: missing field .ground_friction_mu.'):
        load_jackal_params(path)


def test_non_finite_field_names_file_and_field(tmp_path: Path) -> None:
    path = tmp_path / 'jackal.yaml'
    text = CONFIG.read_text(encoding='utf-8').replace(
        'wheel_mass_kg: 0.477', 'wheel_mass_kg: .nan'
    )
    path.write_text(text, encoding='utf-8')
    with pytest.raises(SimConfigError, match=r'jackal\.yaml: wheel_mass_kg must be finite'):
        load_jackal_params(path)


def test_wrong_shape_names_the_element(tmp_path: Path) -> None:
    data = _shipped()
    data['chassis_com_m'] = [0.0, 0.0]
    with pytest.raises(SimConfigError, match='chassis_com_m must be a list of 3'):
        load_jackal_params(_write(tmp_path, data))
    data['chassis_com_m'] = [0.0, 'x', 0.0]
    with pytest.raises(SimConfigError, match=r'chassis_com_m\[1\] must be a number'):
        load_jackal_params(_write(tmp_path, data))


def test_range_error_names_the_file(tmp_path: Path) -> None:
    data = _shipped()
    data['dt_s'] = 0.01
    with pytest.raises(SimConfigError, match=r'jackal\.yaml: dt_s must be in'):
        load_jackal_params(_write(tmp_path, data))


def test_rim_points_must_be_an_integer(tmp_path: Path) -> None:
    data = _shipped()
    data['rim_points'] = 32.5
    with pytest.raises(SimConfigError, match='rim_points must be an integer'):
        load_jackal_params(_write(tmp_path, data))


def test_unreadable_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(SimConfigError, match='cannot read'):
        load_jackal_params(tmp_path / 'absent.yaml')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('a: [1, 2', encoding='utf-8')
    with pytest.raises(SimConfigError, match='invalid YAML'):
        load_jackal_params(bad)
    listed = tmp_path / 'list.yaml'
    listed.write_text('- 1\n- 2\n', encoding='utf-8')
    with pytest.raises(SimConfigError, match='must be a mapping'):
        load_jackal_params(listed)


def test_command_acceleration_limits_are_optional_in_a_file(tmp_path: Path) -> None:
    data = _shipped()
    assert 'cmd_max_angular_accel_radps2' not in data  # off in the shipped model
    assert load_jackal_params(_write(tmp_path, data)).cmd_max_angular_accel_radps2 == 0.0
    data['cmd_max_linear_accel_mps2'] = 20.0
    data['cmd_max_angular_accel_radps2'] = 25.0
    loaded = load_jackal_params(_write(tmp_path, data))
    assert (loaded.cmd_max_linear_accel_mps2, loaded.cmd_max_angular_accel_radps2) == (20.0, 25.0)
    data['cmd_max_angular_accel_radps2'] = -1.0
    with pytest.raises(SimConfigError, match=r'jackal\.yaml: cmd_max_angular_accel_radps2'):
        load_jackal_params(_write(tmp_path, data))


def test_odometry_model_is_optional_and_checked_in_a_file(tmp_path: Path) -> None:
    data = _shipped()
    assert 'odometry_model' not in data  # the authors' model: ground truth
    assert load_jackal_params(_write(tmp_path, data)).odometry_model == 'ground_truth'
    data['odometry_model'] = 'wheel_imu'
    assert load_jackal_params(_write(tmp_path, data)).odometry_model == 'wheel_imu'
    for bad in ('gps', 3):
        data['odometry_model'] = bad
        with pytest.raises(SimConfigError, match=r'jackal\.yaml: odometry_model must be one of'):
            load_jackal_params(_write(tmp_path, data))
