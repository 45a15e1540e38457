"""Packaging checks in place of ament_xmllint/ament_copyright (not installable from PyPI here).

They keep the ament_python package buildable with colcon: a well-formed format-3 manifest with
the runtime dependencies, the ament index marker, and setup.cfg's script directories that
``ros2 run`` looks in.
"""

from __future__ import annotations

import configparser
from pathlib import Path
import xml.etree.ElementTree as ET

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = 'hrbr_fuzzy_nav'

pytestmark = pytest.mark.linter


def test_package_xml_is_format_3_ament_python_with_runtime_deps() -> None:
    root = ET.parse(ROOT / 'package.xml').getroot()  # noqa: S314 - our own file
    assert root.tag == 'package'
    assert root.get('format') == '3'
    assert root.findtext('name') == PACKAGE
    assert root.findtext('export/build_type') == 'ament_python'
    deps = {element.text for element in root.findall('exec_depend')}
    for needed in ('rclpy', 'nav_msgs', 'geometry_msgs', 'std_msgs', 'std_srvs', 'rosgraph_msgs'):
        assert needed in deps, f'package.xml lacks <exec_depend>{needed}</exec_depend>'


def test_package_xml_version_matches_setup_and_module() -> None:
    from hrbr_fuzzy_nav import __version__

    root = ET.parse(ROOT / 'package.xml').getroot()  # noqa: S314 - our own file
    assert root.findtext('version') == __version__
    assert f"version='{__version__}'" in (ROOT / 'setup.py').read_text(encoding='utf-8')


def test_ament_index_marker_and_script_dirs() -> None:
    assert (ROOT / 'resource' / PACKAGE).is_file()
    config = configparser.ConfigParser()
    config.read(ROOT / 'setup.cfg')
    assert config['develop']['script_dir'] == f'$base/lib/{PACKAGE}'
    assert config['install']['install_scripts'] == f'$base/lib/{PACKAGE}'


def test_every_module_has_a_docstring_and_future_annotations() -> None:
    for package in (PACKAGE, 'sim_jackal'):
        for path in sorted((ROOT / package).rglob('*.py')):
            text = path.read_text(encoding='utf-8')
            assert text.startswith('"""'), f'{path}: module docstring must come first'
            assert 'from __future__ import annotations' in text, f'{path}: needs future import'


def test_launch_file_starts_the_installed_executables() -> None:
    import ast
    import re

    text = (ROOT / 'launch' / 'sim_closed_loop.launch.py').read_text(encoding='utf-8')
    tree = ast.parse(text)
    assert any(
        isinstance(n, ast.FunctionDef) and n.name == 'generate_launch_description'
        for n in tree.body
    )
    setup_text = (ROOT / 'setup.py').read_text(encoding='utf-8')
    scripts = set(re.findall(r"'(\w+) = [\w.]+:entry_point'", setup_text))
    executables = set(re.findall(r"executable='(\w+)'", text))
    assert executables == {'jackal_sim', 'hrbr_controller', 'hrbr_evaluator'}
    assert executables <= scripts


def test_launch_file_arguments_are_declared_and_parameters_exist() -> None:
    """Check the launch file's arguments and parameters against the nodes' schemas.

    Every LaunchConfiguration it reads is declared, and every parameter it hands a node is one
    that node declares (the launch file cannot run here: launch_ros is not installable).
    """
    import ast

    from hrbr_fuzzy_nav.control.settings import controller_settings_schema
    from hrbr_fuzzy_nav.evaluation.settings import EVALUATOR_SETTINGS_SCHEMA
    from sim_jackal.settings import SIM_SETTINGS_SCHEMA

    text = (ROOT / 'launch' / 'sim_closed_loop.launch.py').read_text(encoding='utf-8')
    tree = ast.parse(text)
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call)]

    def name_of(call: ast.Call) -> str:
        func = call.func
        return func.id if isinstance(func, ast.Name) else ''

    declared = {
        c.args[0].value
        for c in calls
        if name_of(c) == 'DeclareLaunchArgument' and isinstance(c.args[0], ast.Constant)
    }
    used = {
        c.args[0].value
        for c in calls
        if name_of(c) == 'LaunchConfiguration' and isinstance(c.args[0], ast.Constant)
    }
    used |= {'initial_x', 'initial_y', 'initial_yaw'}  # read in a comprehension over names
    assert used <= declared, used - declared
    schemas = {
        'hrbr_controller': {s.name for s in controller_settings_schema()},
        'hrbr_evaluator': {s.name for s in EVALUATOR_SETTINGS_SCHEMA},
        'jackal_sim': {s.name for s in SIM_SETTINGS_SCHEMA},
    }
    for call in calls:
        if name_of(call) != 'Node':
            continue
        keywords = {k.arg: k.value for k in call.keywords}
        executable = keywords['executable']
        assert isinstance(executable, ast.Constant)
        assert isinstance(executable.value, str)
        node_schema = schemas[executable.value]
        names = {
            key.value
            for params in ast.walk(keywords['parameters'])
            if isinstance(params, ast.Dict)
            for key in params.keys
            if isinstance(key, ast.Constant)
        }
        assert names, executable.value
        assert names <= node_schema, (executable.value, names - node_schema)


def test_every_data_file_inside_the_packages_is_installed() -> None:
    # Issue 17 §4: the installed package must not depend on files it does not install (a
    # page generator read tuning/tuning_reading.md, which package_data did not ship).
    import ast
    import fnmatch

    tree = ast.parse((ROOT / 'setup.py').read_text(encoding='utf-8'))
    patterns: dict[str, list[str]] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.keyword) and node.arg == 'package_data':
            assert isinstance(node.value, ast.Dict)
            for key, value in zip(node.value.keys, node.value.values, strict=True):
                assert key is not None  # no ** in package_data
                name = PACKAGE if isinstance(key, ast.Name) else ast.literal_eval(key)
                patterns[name] = list(ast.literal_eval(value))
    missing = []
    for package in (PACKAGE, 'sim_jackal'):
        for path in sorted((ROOT / package).rglob('*')):
            if path.is_dir() or path.suffix in {'.py', '.pyc'} or '__pycache__' in path.parts:
                continue
            relative = path.relative_to(ROOT / package).as_posix()
            if not any(fnmatch.fnmatch(relative, p) for p in patterns.get(package, [])):
                missing.append(f'{package}/{relative}')
    assert not missing, f'not in setup.py package_data: {missing}'
