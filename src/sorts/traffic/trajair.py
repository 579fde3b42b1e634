"""TrajAir traffic data: reading, writing and validating the text format.

One scene per text file, space-separated rows

    frame aircraft_id x y z wind_x wind_y

with frame in seconds at 1 Hz, x / y / z in km in the airport frame (z MSL)
and wind in m/s. In memory everything is SI: a ``Scene`` holds one ``Track``
per aircraft, positions in metres.

``read_scene`` is strict: the first malformed row raises ``TrajAirFormatError``
naming the file and line. ``iter_folder`` reads a folder one file at a time (a
100 MB folder never sits in memory at once), skips empty files with a
warning, and by default drops malformed rows instead, counting them by reason
in a ``ReadReport``.
"""

import collections
import dataclasses
import decimal
import glob
import logging
import math
import os

import numpy as np

log = logging.getLogger("sorts.traffic.trajair")

KM = 1000.0
MAX_RANGE_M = 50_000.0          # a position farther than this from the origin is not airport traffic
ALTITUDE_RANGE_M = (-500.0, 15_000.0)
MAX_WIND_MPS = 100.0


class TrajAirFormatError(ValueError):
    """A malformed TrajAir row; ``path`` and ``line`` say where."""

    def __init__(self, path, line, reason):
        super().__init__("%s:%d: %s" % (path, line, reason))
        self.path, self.line, self.reason = path, line, reason


@dataclasses.dataclass
class Track:
    """One aircraft's samples, time-ordered, SI units."""
    aircraft_id: int
    t: np.ndarray      # (N,) time [s] (the frame numbers)
    xyz: np.ndarray    # (N, 3) position in map [m], z = altitude MSL
    wind: np.ndarray   # (N, 2) wind components as in the file [m/s]

    def __len__(self):
        return len(self.t)


@dataclasses.dataclass
class Scene:
    name: str
    tracks: dict       # aircraft_id -> Track

    def num_rows(self):
        return sum(len(tr) for tr in self.tracks.values())


@dataclasses.dataclass
class ReadReport:
    """What a lenient read dropped, and why."""
    files: int = 0
    empty_files: int = 0
    rows: int = 0
    dropped: collections.Counter = dataclasses.field(default_factory=collections.Counter)

    def summary(self):
        reasons = ", ".join("%d %s" % (n, why) for why, n in sorted(self.dropped.items())) or "none"
        return "%d files (%d empty, skipped), %d rows kept, dropped: %s" % (
            self.files, self.empty_files, self.rows, reasons)


class _RowError(ValueError):
    """A bad row: ``key`` groups drop counts, the message is for people."""

    def __init__(self, key, message):
        super().__init__(message)
        self.key = key


def _parse_row(fields, previous_frame):
    """Values of one row in SI, or raise _RowError."""
    if len(fields) != 7:
        raise _RowError("wrong column count", "expected 7 columns (frame id x y z wind_x wind_y), found %d" % len(fields))
    try:
        values = [float(f) for f in fields]
        # km -> m by moving the decimal point, so the metre value is the
        # correctly rounded one and write_scene can reproduce the text exactly.
        values[2:5] = [_km_text_to_m(f) for f in fields[2:5]]
    except (ValueError, decimal.InvalidOperation):
        raise _RowError("non-numeric value", "non-numeric value") from None
    if not all(math.isfinite(v) for v in values):
        raise _RowError("NaN or infinite value", "NaN or infinite value")
    frame, ident = values[0], values[1]
    if ident != int(ident) or ident < 0:
        raise _RowError("bad aircraft id", "aircraft id %r is not a non-negative integer" % fields[1])
    if previous_frame is not None and frame < previous_frame:
        raise _RowError("time going backwards", "time goes backwards (frame %s after %s)" % (fields[0], previous_frame))
    x, y, z = values[2], values[3], values[4]
    if math.hypot(x, y) > MAX_RANGE_M:
        raise _RowError("position out of range", "position %.1f km from the airport (limit %.0f km)"
                         % (math.hypot(x, y) / KM, MAX_RANGE_M / KM))
    if not ALTITUDE_RANGE_M[0] <= z <= ALTITUDE_RANGE_M[1]:
        raise _RowError("altitude out of range", "altitude %.3f km out of range" % (z / KM))
    if abs(values[5]) > MAX_WIND_MPS or abs(values[6]) > MAX_WIND_MPS:
        raise _RowError("wind out of range", "wind over %.0f m/s" % MAX_WIND_MPS)
    return frame, int(ident), x, y, z, values[5], values[6]


def read_scene(path, strict=True, report=None):
    """Read one scene file. strict: raise on the first malformed row; otherwise
    drop it and count it in ``report``."""
    rows = collections.defaultdict(list)
    previous_frame = None
    last_frame_of = {}
    with open(path) as f:
        for line_no, line in enumerate(f, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            try:
                row = _parse_row(text.split(), previous_frame)
                if row[1] in last_frame_of and row[0] <= last_frame_of[row[1]]:
                    raise _RowError("duplicate frame", "aircraft %d has two rows for frame %g" % (row[1], row[0]))
            except _RowError as e:
                if strict:
                    raise TrajAirFormatError(path, line_no, str(e)) from None
                if report is not None:
                    report.dropped[e.key] += 1
                continue
            previous_frame = row[0]
            last_frame_of[row[1]] = row[0]
            rows[row[1]].append(row)
    tracks = {}
    for ident, samples in rows.items():
        a = np.array(samples, dtype=float)
        tracks[ident] = Track(ident, a[:, 0].copy(), a[:, 2:5].copy(), a[:, 5:7].copy())
    if report is not None:
        report.files += 1
        report.rows += sum(len(s) for s in rows.values())
    return Scene(os.path.splitext(os.path.basename(path))[0], tracks)


def scene_files(folder):
    """The scene files of a folder (``*.txt``, sorted, recursively)."""
    return sorted(glob.glob(os.path.join(folder, "**", "*.txt"), recursive=True))


def iter_folder(folder, strict=False, report=None):
    """Yield the scenes of a folder one at a time; empty files are skipped with
    a warning. Pass a ``ReadReport`` to learn what was dropped."""
    report = report if report is not None else ReadReport()
    files = scene_files(folder)
    if not files:
        raise FileNotFoundError("%s: no TrajAir scene files (*.txt)" % folder)
    for path in files:
        if os.path.getsize(path) == 0:
            log.warning("%s: empty file, skipped", path)
            report.files += 1
            report.empty_files += 1
            continue
        scene = read_scene(path, strict=strict, report=report)
        if not scene.tracks:
            log.warning("%s: no valid rows, skipped", path)
            continue
        yield scene


def _km_text_to_m(text):
    return float(decimal.Decimal(text).scaleb(3))


def _m_to_km_text(metres):
    """The km text whose reading gives back exactly ``metres``: the shortest
    decimal of the metre value with the point moved three places."""
    text = format(decimal.Decimal(repr(float(metres))).scaleb(-3).normalize(), "f")
    return text if "." in text else text + ".0"


def write_scene(scene, path):
    """Write a scene in the TrajAir text format, rows ordered by frame then id."""
    rows = []
    for ident, tr in scene.tracks.items():
        for i in range(len(tr)):
            rows.append((tr.t[i], ident, tr.xyz[i], tr.wind[i]))
    rows.sort(key=lambda r: (r[0], r[1]))
    with open(path, "w") as out:
        for frame, ident, xyz, wind in rows:
            frame_text = "%d" % frame if float(frame).is_integer() else repr(float(frame))
            out.write("%s %d %s %s %s %r %r\n" % (frame_text, ident, _m_to_km_text(xyz[0]), _m_to_km_text(xyz[1]),
                                                  _m_to_km_text(xyz[2]), float(wind[0]), float(wind[1])))


def read_csv_track(path, aircraft_id=0):
    """A track in the CSV form of the shared reference tracks (header
    ``x_km,y_km,z_km``, one row per second), as a Track with zero wind."""
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as e:
        raise TrajAirFormatError(path, 0, "not a x_km,y_km,z_km CSV track: %s" % e) from None
    if data.shape[1] != 3 or not np.isfinite(data).all():
        raise TrajAirFormatError(path, 0, "expected 3 finite columns x_km,y_km,z_km")
    n = len(data)
    return Track(aircraft_id, np.arange(n, dtype=float), data * KM, np.zeros((n, 2)))
