"""Meta-test: every function-local import says why it is local (issue 17 §3).

A function-local import is kept only for a heavy optional dependency (matplotlib, scipy,
Pinocchio, rosbags/mcap, SALib, cma, dask, tqdm, ...), to keep ``hrbr-nav --help`` fast (every
module of :mod:`hrbr_fuzzy_nav.commands`, and what they import, is loaded when the parser is
built) or to break an import cycle; its ``# noqa: PLC0415`` says which, after `` - ``::

    import matplotlib.pyplot as plt  # noqa: PLC0415 - matplotlib: heavy

Anything else belongs at the top of the module. The files are read as text (nothing is
imported), over both packages.
"""

from __future__ import annotations

from pathlib import Path
import re

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ('hrbr_fuzzy_nav', 'sim_jackal')

NOQA = re.compile(r'#\s*noqa:\s*[A-Z0-9, ]*PLC0415(?P<rest>.*)$')
REASON = re.compile(r'^[A-Z0-9, ]*\s+-\s+\S')
"""What follows ``PLC0415`` (other codes may follow it): `` - `` and a reason."""

PENDING: frozenset[str] = frozenset()
"""Files whose local imports may still lack a reason, for now."""


def _unexplained() -> dict[str, list[str]]:
    """Every ``noqa: PLC0415`` without a reason, as ``path:line: text`` by file."""
    found: dict[str, list[str]] = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob('*.py')):
            name = path.relative_to(ROOT).as_posix()
            lines = path.read_text(encoding='utf-8').splitlines()
            for number, line in enumerate(lines, start=1):
                match = NOQA.search(line)
                if match and not REASON.match(match['rest']):
                    found.setdefault(name, []).append(f'{name}:{number}: {line.strip()}')
    return found


def test_every_local_import_says_why() -> None:
    found = _unexplained()
    bad = [line for name, lines in found.items() if name not in PENDING for line in lines]
    assert not bad, (
        'a function-local import without a reason: hoist it to the top of the module, or say '
        "why after the noqa ('# noqa: PLC0415 - matplotlib: heavy', '- keeps --help fast', "
        "'- import cycle: <module> imports this one'):\n" + '\n'.join(bad)
    )


def test_pending_files_still_need_their_entry() -> None:
    found = _unexplained()
    stale = sorted(name for name in PENDING if name not in found)
    assert not stale, f'remove from PENDING (every local import there says why): {stale}'


def test_the_pattern_tells_a_reason_from_none() -> None:
    def explained(line: str) -> bool:
        match = NOQA.search(line)
        assert match is not None
        return bool(REASON.match(match['rest']))

    assert explained('    import yaml  # noqa: PLC0415 - keeps --help fast')
    assert explained('    from a import (  # noqa: PLC0415 - scipy: heavy')
    assert not explained('    import yaml  # noqa: PLC0415')
    assert not explained('    import yaml  # noqa: PLC0415 -')
    assert not explained('    import yaml  # noqa: PLC0415 - ')
