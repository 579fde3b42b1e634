"""IntentNode goal codes (msg/IntentNode.msg): -1 unknown, 0 / 1 land on runway
08 / 26, 2..9 depart towards N, NE, E, SE, S, SW, W, NW."""

import os
import re

UNKNOWN = -1
RUNWAYS = ("08", "26")
DIRECTIONS = ("N", "NE", "E", "SE", "S", "SW", "W", "NW")
NUM_CODES = 2 + len(DIRECTIONS)      # known goals; the model adds one slot for "unknown"


def goal_code(kind, runway=None, direction=None):
    """The code of a labelled track; UNKNOWN when the label does not say enough."""
    if kind == "arrival" and runway in RUNWAYS:
        return RUNWAYS.index(runway)
    if kind == "departure" and direction in DIRECTIONS:
        return 2 + DIRECTIONS.index(direction)
    return UNKNOWN


_ARRIVAL = re.compile(r"arrival_from_([A-Z]+)_to_(\d\d)$")
_DEPARTURE = re.compile(r"departure_(\d\d)_to_([A-Z]+)$")


def goal_from_filename(path):
    """The goal a reference-track file name states (``arrival_from_N_to_08.csv``,
    ``departure_26_to_SW.csv``), or None when the name says nothing."""
    stem = os.path.splitext(os.path.basename(path))[0]
    m = _ARRIVAL.match(stem)
    if m:
        return goal_code("arrival", m.group(2), m.group(1))
    m = _DEPARTURE.match(stem)
    if m:
        return goal_code("departure", m.group(1), m.group(2))
    return None


def is_valid(code):
    return UNKNOWN <= int(code) < NUM_CODES
