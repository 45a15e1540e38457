"""``hrbr-nav laws``: the registered control laws and their parameters.

``hrbr-nav laws`` prints one table per law (name, type, default, unit, range, whether
``hrbr-nav tune`` moves it, description); ``--json`` prints the same as one object;
``hrbr-nav laws NAME --yaml`` prints a law-parameter file with the law's defaults, which
``--law-params`` and the controller's ``law_params_file`` accept.
"""

from __future__ import annotations

import argparse
import json

from hrbr_fuzzy_nav.control.registry import get_law, law_names, law_params, law_params_yaml
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.schema import spec_table

__all__ = ['register']


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``laws`` to the ``hrbr-nav`` parser."""
    parser = subparsers.add_parser(
        'laws',
        help='list the registered control laws and their parameters',
        description='List the control laws (shipped, and those other installed packages add '
        'through the hrbr_fuzzy_nav.laws entry points) with every parameter.',
    )
    parser.add_argument('name', nargs='?', default=None, help='one law (default: all)')
    output = parser.add_mutually_exclusive_group()
    output.add_argument('--json', action='store_true', help='print one JSON object')
    output.add_argument(
        '--yaml',
        action='store_true',
        help='print a law-parameter file with the defaults of NAME (for --law-params)',
    )
    parser.set_defaults(handler=laws_command)


def _table(rows: list[dict[str, object]]) -> list[str]:
    columns = ('name', 'type', 'default', 'unit', 'range', 'tunable', 'description')
    cells = [[_cell(c, row[c]) for c in columns] for row in rows]
    widths = [max(len(c), *(len(r[i]) for r in cells)) for i, c in enumerate(columns)]
    widths[-1] = 0  # the description is not padded
    lines = ['  ' + '  '.join(c.ljust(w) for c, w in zip(columns, widths, strict=True)).rstrip()]
    lines += [
        '  ' + '  '.join(v.ljust(w) for v, w in zip(r, widths, strict=True)).rstrip()
        for r in cells
    ]
    return lines


def _cell(column: str, value: object) -> str:
    if isinstance(value, bool):
        if column == 'default':
            return 'true' if value else 'false'
        return 'yes' if value else '-'
    if value == '':
        return "''" if column == 'default' else '-'
    return f'{value:g}' if isinstance(value, float) else str(value)


def laws_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav laws``."""
    names = law_names() if args.name is None else (get_law(args.name).name,)
    if args.yaml:
        if args.name is None:
            msg = 'laws: --yaml: name the law (hrbr-nav laws NAME --yaml)'
            raise InputError(msg)
        header = (
            f'law-parameter file of {args.name}: its defaults (hrbr-nav laws {args.name} '
            '--yaml)\nuse with --law-params FILE, or the controller parameter law_params_file'
        )
        print(law_params_yaml(law_params(args.name), header=header), end='')
        return 0
    if args.json:
        payload = {
            name: {
                'summary': get_law(name).summary,
                'batched': get_law(name).batch is not None,
                'parameters': spec_table(get_law(name).full_schema),
            }
            for name in names
        }
        print(json.dumps(payload, indent=2))
        return 0
    for name in names:
        definition = get_law(name)
        how = [
            'batched' if definition.batch is not None else 'tuned one run at a time',
            *(['tunes its own parameter vector'] if definition.space is not None else []),
        ]
        print(f'{name}: {definition.summary} ({"; ".join(how)})')
        print('\n'.join(_table(spec_table(definition.full_schema))))
    return 0
