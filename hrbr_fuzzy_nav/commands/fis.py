"""``hrbr-nav fis build`` (hierarchy YAML -> ``.fis``) and ``hrbr-nav fis eval`` (like evalfis)."""

from __future__ import annotations

import csv
import math
from pathlib import Path
import sys
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.commands.outputs import add_force_argument, check_output_file, make_parents
from hrbr_fuzzy_nav.errors import FisError

if TYPE_CHECKING:
    import argparse

__all__ = ['build_command', 'eval_command', 'read_input_rows', 'register']


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``fis`` sub-command with its ``build`` and ``eval`` actions."""
    fis = subparsers.add_parser(
        'fis',
        help='build or evaluate fuzzy systems (.fis)',
        description='Build a MATLAB .fis file from a rule hierarchy, or evaluate one.',
    )
    actions = fis.add_subparsers(dest='fis_action', required=True, metavar='ACTION')
    build = actions.add_parser(
        'build',
        help='generate a .fis file from a rule hierarchy YAML',
        description=(
            'Generate the rules of a hierarchy (FRCS regions, e.g. '
            'config/fuzzy/hrbr_hierarchy.yaml) and write the system as a MATLAB .fis file.'
        ),
    )
    build.add_argument('hierarchy', type=Path, metavar='HIERARCHY.yaml')
    build.add_argument('-o', '--output', type=Path, required=True, metavar='OUT.fis')
    add_force_argument(build, 'an existing OUT.fis')
    build.set_defaults(handler=build_command)
    evaluate = actions.add_parser(
        'eval',
        help='evaluate a .fis file on the rows of a CSV file',
        description=(
            'Evaluate a .fis file like MATLAB evalfis: each CSV row holds the inputs in the '
            "system's input order ([Input1], [Input2], ... of the .fis; for the shipped "
            'controller: dist_err_line [m], theta_far, theta_near, theta_lookahead [rad], '
            'dist_err_target [m]); an optional header row is skipped. Prints the unsaturated '
            'outputs of each row (printf %.10g, comma-separated if there are several). An input '
            "outside its variable's range is warned about once per variable on stderr (as "
            'evalfis warns): no membership function covers it there.'
        ),
    )
    evaluate.add_argument('fis', type=Path, metavar='FIS')
    evaluate.add_argument('csv', type=Path, metavar='CSV')
    evaluate.add_argument(
        '--reference',
        action='store_true',
        help='use the plain N-sample reference instead of the compiled fast path',
    )
    evaluate.set_defaults(handler=eval_command)


def build_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav fis build HIERARCHY.yaml -o OUT.fis [--force]``."""
    from hrbr_fuzzy_nav.control.fuzzy.fis import write_fis  # noqa: PLC0415 - lazy import
    from hrbr_fuzzy_nav.control.fuzzy.hierarchy import (  # noqa: PLC0415 - lazy import
        build_system,
        full_grid_rule_count,
        load_hierarchy,
        rule_reduction_percent,
    )

    output: Path = args.output
    # A .fis is a controller (maybe a tuned one): a result, kept unless --force.
    check_output_file(output, '-o', result=True, force=args.force)
    system = build_system(load_hierarchy(args.hierarchy))
    write_fis(system, make_parents(output), overwrite=args.force)
    print(
        f'wrote {output}: {len(system.rules)} rules against {full_grid_rule_count(system)} '
        f'for the full grid ({rule_reduction_percent(system):.1f} % fewer)'
    )
    return 0


def read_input_rows(path: Path, n_inputs: int) -> list[list[float]]:
    """Read the input rows of ``hrbr-nav fis eval``: ``n_inputs`` numbers per row.

    A first row that is not all numbers is a header and is skipped; blank lines are skipped.

    Args:
        path: the CSV file.
        n_inputs: the number of inputs of the system.

    Returns:
        One list of floats per data row.

    Raises:
        FisError: the file cannot be read, a row has the wrong number of fields, or a field
            is not a finite number (the message names the file, line and column).
    """
    try:
        text = path.read_text(encoding='utf-8')
    except PermissionError:
        raise
    except (OSError, UnicodeDecodeError) as err:
        msg = f'{path}: cannot read: {getattr(err, "strerror", None) or err}'
        raise FisError(msg) from err
    rows: list[list[float]] = []
    first = True
    for number, fields in enumerate(csv.reader(text.splitlines()), start=1):
        cells = [cell.strip() for cell in fields]
        if not any(cells):
            continue
        try:
            values = [float(cell) for cell in cells]
        except ValueError:
            if first:
                first = False
                continue
            values = []
        first = False
        if len(cells) != n_inputs:
            msg = f'{path}:{number}: expected {n_inputs} inputs, got {len(cells)} fields'
            raise FisError(msg)
        if len(values) != n_inputs or not all(math.isfinite(v) for v in values):
            column = next(
                i for i, cell in enumerate(cells, start=1) if not _is_finite_number(cell)
            )
            cell = cells[column - 1]
            msg = f'{path}:{number}: column {column}: expected a finite number, got {cell!r}'
            raise FisError(msg)
        rows.append(values)
    if not rows:
        msg = f'{path}: no input rows'
        raise FisError(msg)
    return rows


def _is_finite_number(cell: str) -> bool:
    try:
        return math.isfinite(float(cell))
    except ValueError:
        return False


def eval_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav fis eval FIS CSV [--reference]``."""
    import numpy as np  # noqa: PLC0415 - lazy import

    from hrbr_fuzzy_nav.control.fuzzy.fis import (  # noqa: PLC0415 - lazy import
        inputs_out_of_range,
        read_fis,
    )
    from hrbr_fuzzy_nav.control.fuzzy.inference import (  # noqa: PLC0415 - lazy import
        CompiledFis,
        evaluate_reference,
    )

    system = read_fis(args.fis)
    rows = read_input_rows(args.csv, len(system.inputs))
    for line in inputs_out_of_range(system, rows):
        print(f'warning: {args.csv}: {line}', file=sys.stderr)
    if args.reference:
        results = np.array([evaluate_reference(system, row) for row in rows])
    else:
        inputs = np.array(rows, dtype=np.float64)
        results = np.column_stack(
            [
                CompiledFis(system, output=k).evaluate_batch(inputs)
                for k in range(len(system.outputs))
            ]
        )
    for values in results:
        print(','.join(f'{value:.10g}' for value in values))
    return 0
