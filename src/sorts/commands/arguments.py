"""argparse types shared by the sub-commands: clear messages on bad values."""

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


def positive_int(text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError("expected a positive integer, got %r" % text)
    return value


def non_negative_int(text):
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError("expected a non-negative integer, got %r" % text)
    return value
