"""Tests of the comparison's run plan: jobs per group, variants, the user's course names."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from hrbr_fuzzy_nav.comparison.plan import CompareSettings, Job, plan_jobs
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.experiment import RunSpec


def test_plan_jobs_counts_and_groups(tmp_path: Path) -> None:
    full = plan_jobs(CompareSettings())
    assert [j.group for j in full].count('main') == 6
    assert [j.group for j in full].count('k_sweep') == 6
    assert [j.group for j in full].count('lookahead_sweep') == 6
    assert [j.group for j in full].count('step') == 6
    assert all(j.spec.model == 'dynamic' for j in full)
    quick = plan_jobs(CompareSettings(courses=('course2_c',), model='kinematic', quick=True))
    assert len(quick) == 2 + 2 + 2 + 2
    variants = plan_jobs(
        CompareSettings(courses=('step_3m',), laws=('pure_pursuit',), sweeps=False, variants=True),
        work_dir=tmp_path,
    )
    names = [j.variant for j in variants if j.group == 'variant']
    assert 'rate_1khz' in names
    assert 'rolling_start' in names
    run_up = next(j for j in variants if j.variant == 'rolling_start')
    assert run_up.course == 'step_3m'
    assert Path(run_up.spec.course_name).is_file()
    with pytest.raises(InputError, match='courses'):
        plan_jobs(CompareSettings(courses=()))


def test_job_course_names_the_users_course() -> None:
    job = Job('variant', RunSpec(course_name='work/x_runup.yaml', law='pure_pursuit'))
    assert job.course == 'work/x_runup.yaml'
    named = replace(job, course_name='course2_c')
    assert named.course == 'course2_c'
