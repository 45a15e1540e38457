"""SALib sensitivity over the MF and plant parameters: indices per factor, seeded, written."""

from __future__ import annotations

from pathlib import Path

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.control.fuzzy import load_shipped_controller
from hrbr_fuzzy_nav.control.registry import law_params
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.tuning.sensitivity import PLANT_FACTORS, run_sensitivity
from hrbr_fuzzy_nav.tuning.vector import FisVector
from sim_jackal.kinematic import KinematicParams

PRESET = KinematicParams(use_wheel_saturation=False, speed_gain=0.76, delay_s=0.079)


def test_morris_screen_covers_every_factor_and_is_seeded() -> None:
    kwargs = {
        'base': law_params('hrbr_fuzzy'),
        'courses': [load_course('step_3m')],
        'preset': PRESET,
        'samples': 2,
        'method': 'morris',
    }
    first = run_sensitivity(seed=1, **kwargs)  # type: ignore[arg-type]
    again = run_sensitivity(seed=1, **kwargs)  # type: ignore[arg-type]
    dimension = FisVector(load_shipped_controller()).dimension + len(PLANT_FACTORS)
    assert len(first.names) == dimension
    assert first.runs == 2 * (dimension + 1) + 1
    for output in ('rmse', 'max_error'):
        assert len(first.indices[output]['mu_star']) == dimension
        assert first.indices[output] == again.indices[output]
        assert all(v >= 0.0 for v in first.indices[output]['mu_star'])
        assert any(v > 0.0 for v in first.indices[output]['mu_star'])


def test_sobol_indices_for_pure_pursuit_with_confidence_intervals(tmp_path: Path) -> None:
    out = tmp_path / 'sens'
    code = main(
        [
            'sensitivity', '--law', 'pure_pursuit', '--courses', 'step_3m',
            '--samples', '8', '-o', str(out),
        ]
    )  # fmt: skip
    assert code == 0
    text = (out / 'sensitivity.md').read_text(encoding='utf-8')
    assert 'lookahead_distance' in text
    assert 'plant.delay_offset_s' in text
    assert (out / 'sensitivity.png').is_file()
    assert (out / 'sensitivity.json').is_file()


def test_bad_samples_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(['sensitivity', '--courses', 'step_3m', '--samples', '1', '-o', str(tmp_path)])
    assert code == 2
    assert 'error: --samples: must be a power of two >= 2' in capsys.readouterr().err
