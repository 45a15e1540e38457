"""``hrbr-nav courses`` (list the shipped courses) and ``hrbr-nav course show`` (one course)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.commands.outputs import check_output_file

if TYPE_CHECKING:
    import argparse

    from hrbr_fuzzy_nav.geometry.course import Course

__all__ = ['format_course', 'format_course_table', 'register']


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``courses`` and ``course`` sub-commands."""
    listing = subparsers.add_parser(
        'courses',
        help='list the shipped courses',
        description='List the shipped courses: name, waypoints, length and description.',
    )
    listing.set_defaults(handler=courses_command)

    course = subparsers.add_parser(
        'course', help='inspect one course', description='Inspect one course.'
    )
    actions = course.add_subparsers(dest='course_action', required=True, metavar='ACTION')
    show = actions.add_parser(
        'show',
        help='print a course and optionally draw it',
        description='Print a course (a shipped name or a YAML file) and optionally draw it.',
    )
    show.add_argument('course', metavar='NAME_OR_PATH', help='shipped course name or file')
    show.add_argument('--plot', type=Path, default=None, metavar='OUT.png', help='write a PNG')
    show.set_defaults(handler=course_show_command)


def format_course_table(courses: tuple[Course, ...]) -> str:
    """Format courses as aligned lines: name, waypoint count, length [m], description."""
    width = max((len(c.name) for c in courses), default=4)
    lines = [f'{"name":<{width}}  waypoints  length_m  description']
    for c in courses:
        summary = ' '.join(c.description.split())
        if len(summary) > 72:
            summary = summary[:69] + '...'
        lines.append(f'{c.name:<{width}}  {c.n_waypoints:>9}  {c.length_m:>8.2f}  {summary}')
    return '\n'.join(lines)


def format_course(course: Course) -> str:
    """Format one course: its fields and every waypoint."""
    start = course.start
    lines = [
        f'name         {course.name}',
        f'source       {course.source if course.source is not None else "(built in code)"}',
        f'speed        {course.speed_mps:g} m/s',
        f'length       {course.length_m:.3f} m',
        f'nominal time {course.length_m / course.speed_mps:.3f} s',
        f'start        x={start.x:g} m  y={start.y:g} m  yaw={math.degrees(start.yaw):g} deg',
        f'description  {" ".join(course.description.split())}',
        f'waypoints    {course.n_waypoints}',
    ]
    lines.extend(
        f'  {i:>3}  {x:>10.4f}  {y:>10.4f}' for i, (x, y) in enumerate(course.waypoints.tolist())
    )
    return '\n'.join(lines)


def courses_command(args: argparse.Namespace) -> int:  # noqa: ARG001 - handler signature
    """Run ``hrbr-nav courses``."""
    from hrbr_fuzzy_nav.geometry.course import list_courses  # noqa: PLC0415 - lazy import

    print(format_course_table(list_courses()))
    return 0


def course_show_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav course show NAME_OR_PATH [--plot OUT.png]``."""
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415 - lazy import

    if args.plot is not None:
        check_output_file(args.plot, '--plot')
    course = load_course(args.course)
    print(format_course(course))
    if args.plot is not None:
        from hrbr_fuzzy_nav.plotting import plot_course  # noqa: PLC0415 - heavy import

        written = plot_course(course, args.plot)
        print(f'plot: {written}')
    return 0
