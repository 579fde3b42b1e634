"""What the sub-commands share: argparse types with clear messages on bad values, and command groups."""

import argparse
import os


def output_file(path):
    """argparse type of a file the command writes: its folder is created."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as e:
        raise argparse.ArgumentTypeError("cannot create %s: %s" % (folder, e.strerror))
    return path


def int_range(text):
    """MIN-MAX (or a single number) for argparse."""
    parts = text.split("-")
    try:
        lo, hi = (int(parts[0]), int(parts[-1])) if len(parts) in (1, 2) else (None, None)
    except ValueError:
        lo = hi = None
    if lo is None or lo > hi or lo < 1:
        raise argparse.ArgumentTypeError("expected MIN-MAX with 1 <= MIN <= MAX, e.g. 2-5, got %r" % text)
    return lo, hi


def fraction(text):
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError("expected a fraction in [0, 1], got %r" % text)
    return value


def _int_at_least(minimum, what):
    def check(text):
        try:
            value = int(text)
        except ValueError:
            value = minimum - 1
        if value < minimum:
            raise argparse.ArgumentTypeError("expected a %s integer, got %r" % (what, text))
        return value
    return check


positive_int = _int_at_least(1, "positive")
non_negative_int = _int_at_least(0, "non-negative")


def port(text):
    """A TCP port for a ROS master (1024..65000: workers add 10 per slot)."""
    value = _int_at_least(1024, "port (1024..65000)")(text)
    if value > 65000:
        raise argparse.ArgumentTypeError("expected a port in 1024..65000, got %r" % text)
    return value


def command_group(sub, name, help_text):
    """`sorts NAME ACTION ...`: a command whose actions are sub-commands; returns
    the action's sub-parsers."""
    group = sub.add_parser(name, help=help_text).add_subparsers(dest="action", metavar="ACTION")
    group.required = True
    return group
