"""The traffic cost map (the paper's v(s)), built from traffic data.

Every track sample counts one visit (TrajAir samples at 1 Hz, so counts are
seconds of traffic) in the cell of its

* (x, y): square cells of ``cell_size`` m over a square of ``2 * half_extent``
  m centred on the airport reference point (default 0.1 km over 24 x 24 km,
  which covers the 12 km off-track boundary);
* altitude band: half-open [e_i, e_i+1) bands of altitude above field
  elevation (default edges below, chosen so that the 1000 ft pattern
  altitude sits mid-band);
* heading sector: 8 sectors of 45 degrees centred on 0, 45, ... degrees
  (counter-clockwise from +x) of the ground-track heading, from finite
  differences of the positions over time;
* wind sign: slice 1 when the sample's wind_x (TrajAir's wind column along
  map +x) is >= 0, slice 0 when it is < 0.

Counts are clipped at a high percentile of the non-empty cells
(``clip_percentile``), divided by it (so [0, 1]) and stored as uint8
(value / 255) in the binary format of the README ("Cost-map file"), which
the C++ core loads (``sorts._core.CostMap``). Out-of-grid or NaN inputs look
up as 0.
"""

import dataclasses
import math
import struct
import zlib

import numpy as np

from sorts import _core
from sorts.traffic import track_labels, trajair

MAGIC = b"SORTSCM\0"
VERSION = 2          # 2: values zlib-compressed (1: raw values, still readable)
_FIXED = struct.Struct("<8sIIIIIIddddd")     # 72 bytes, then (n_alt + 1) float64 band edges
CELL_SIZE_M = 100.0
HALF_EXTENT_M = 12000.0
BAND_EDGES_AGL_M = (-200.0, 50.0, 150.0, 250.0, 350.0, 450.0, 600.0, 800.0, 1100.0, 1500.0)
HEADING_SECTORS = 8
WIND_SIGNS = 2
CLIP_PERCENTILE = 99.0
TWO_PI = 2.0 * math.pi


@dataclasses.dataclass
class CostMapData:
    """A cost map in memory. ``values`` has shape (n_wind, n_heading, n_alt,
    ny, nx), uint8, cost-map value = values / 255."""
    cell_size: float
    origin_x: float           # [m] lower-left corner of cell (0, 0)
    origin_y: float
    field_elevation: float    # [m] MSL; bands are altitudes above it
    band_edges_agl: np.ndarray
    values: np.ndarray
    clip_count: float = 0.0   # the visit count that maps to 1.0

    @property
    def shape(self):
        return self.values.shape


def cell_indices(cm, x, y, z, heading, wind_sign):
    """Flat indices into ``cm.values`` for arrays of inputs, -1 outside the
    grid, outside the bands or for NaN (the same arithmetic as the C++
    ``CostMap::cell_index``). ``cm`` needs the geometry fields and ``shape``."""
    n_wind, n_heading, n_alt, ny, nx = cm.shape
    x, y, z, heading, wind_sign = (np.asarray(v, dtype=float) for v in (x, y, z, heading, wind_sign))
    with np.errstate(invalid="ignore"):
        fx = np.floor((x - cm.origin_x) / cm.cell_size)
        fy = np.floor((y - cm.origin_y) / cm.cell_size)
        agl = z - cm.field_elevation
        edges = np.asarray(cm.band_edges_agl, dtype=float)
        ok = (fx >= 0) & (fx < nx) & (fy >= 0) & (fy < ny) & (agl >= edges[0]) & (agl < edges[-1]) \
            & np.isfinite(heading) & ~np.isnan(wind_sign)
        band = np.searchsorted(edges, np.where(ok, agl, edges[0]), side="right") - 1
        width = TWO_PI / n_heading
        a = np.fmod(np.where(ok, heading, 0.0) + 0.5 * width, TWO_PI)
        a = np.where(a < 0.0, a + TWO_PI, a)
        sector = np.floor(a / width).astype(np.int64) % n_heading
        wind = ((wind_sign >= 0.0) & (n_wind == 2)).astype(np.int64)
    ix = np.where(ok, fx, 0).astype(np.int64)
    iy = np.where(ok, fy, 0).astype(np.int64)
    flat = (((wind * n_heading + sector) * n_alt + band) * ny + iy) * nx + ix
    return np.where(ok, flat, -1)


def lookup(cm, x, y, z, heading, wind_sign):
    """Cost-map values in [0, 1] for arrays (or scalars) of inputs; 0 outside
    the grid, outside the altitude bands and for NaN inputs."""
    idx = cell_indices(cm, x, y, z, heading, wind_sign)
    flat = cm.values.reshape(-1)
    return np.where(idx >= 0, flat[np.maximum(idx, 0)] / 255.0, 0.0)


class CostMapBuilder:
    """Accumulates visit counts track by track (bounded memory for any folder)."""

    def __init__(self, airport, cell_size=CELL_SIZE_M, half_extent=HALF_EXTENT_M,
                 band_edges_agl=BAND_EDGES_AGL_M, heading_sectors=HEADING_SECTORS, wind_signs=WIND_SIGNS):
        edges = np.asarray(band_edges_agl, dtype=float)
        if len(edges) < 2 or not np.all(np.diff(edges) > 0) or not np.isfinite(edges).all():
            raise ValueError("altitude band edges must be finite and strictly increasing: %r" % (band_edges_agl,))
        if wind_signs not in (1, 2):
            raise ValueError("wind_signs must be 1 or 2")
        n = int(round(2.0 * half_extent / cell_size))
        ref = np.asarray(airport.reference_point, dtype=float)
        self.cell_size = float(cell_size)
        self.origin_x = float(ref[0] - 0.5 * n * cell_size)
        self.origin_y = float(ref[1] - 0.5 * n * cell_size)
        self.field_elevation = float(airport.field_elevation)
        self.band_edges_agl = edges
        self.counts = np.zeros((wind_signs, heading_sectors, len(edges) - 1, n, n), dtype=np.uint32)
        self.samples = 0

    @property
    def shape(self):
        return self.counts.shape

    def add_track(self, track):
        """Count one track's samples (those with a defined heading, inside the grid)."""
        if len(track) < 2:
            return 0
        heading = track_labels.ground_track_headings(track.xyz, track.t)
        idx = cell_indices(self, track.xyz[:, 0], track.xyz[:, 1], track.xyz[:, 2], heading, track.wind[:, 0])
        idx = idx[idx >= 0]
        np.add.at(self.counts.reshape(-1), idx, 1)
        self.samples += len(idx)
        return len(idx)

    def finish(self, clip_percentile=CLIP_PERCENTILE):
        """The normalised map: counts clipped at the percentile of non-empty cells."""
        nonzero = self.counts[self.counts > 0]
        clip = float(np.percentile(nonzero, clip_percentile)) if len(nonzero) else 1.0
        clip = max(clip, 1.0)
        values = np.round(np.minimum(self.counts / clip, 1.0) * 255.0).astype(np.uint8)
        return CostMapData(self.cell_size, self.origin_x, self.origin_y, self.field_elevation,
                           self.band_edges_agl.copy(), values, clip)


def build_from_tracks(airport, tracks, clip_percentile=CLIP_PERCENTILE, **kwargs):
    """A cost map from an iterable of ``trajair.Track``."""
    builder = CostMapBuilder(airport, **kwargs)
    for tr in tracks:
        builder.add_track(tr)
    return builder.finish(clip_percentile), builder


def build_from_folder(airport, folder, report=None, clip_percentile=CLIP_PERCENTILE, **kwargs):
    """A cost map from a TrajAir folder (``trajair.iter_folder``, lenient)."""
    builder = CostMapBuilder(airport, **kwargs)
    for scene in trajair.iter_folder(folder, strict=False, report=report):
        for tr in scene.tracks.values():
            builder.add_track(tr)
    return builder.finish(clip_percentile), builder


def write(cm, path):
    """Write the binary file (little-endian; layout in the README)."""
    n_wind, n_heading, n_alt, ny, nx = cm.values.shape
    if len(cm.band_edges_agl) != n_alt + 1:
        raise ValueError("%d band edges for %d bands" % (len(cm.band_edges_agl), n_alt))
    with open(path, "wb") as out:
        out.write(_FIXED.pack(MAGIC, VERSION, nx, ny, n_alt, n_heading, n_wind, cm.cell_size, cm.origin_x,
                              cm.origin_y, cm.field_elevation, cm.clip_count))
        out.write(np.asarray(cm.band_edges_agl, dtype="<f8").tobytes())
        # Mostly-empty airspace compresses ~50x; the planner inflates it once at start-up.
        out.write(zlib.compress(np.ascontiguousarray(cm.values, dtype=np.uint8).tobytes(), 9))


def read(path):
    """Read a binary cost-map file with numpy (independently of the C++
    loader); raises ValueError naming the file and byte offset."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < _FIXED.size:
        raise ValueError("%s: byte %d: file too short for a cost-map header" % (path, len(data)))
    magic, version, nx, ny, n_alt, n_heading, n_wind, cell, ox, oy, fe, clip = _FIXED.unpack_from(data)
    if magic != MAGIC:
        raise ValueError("%s: byte 0: not a cost-map file (bad magic)" % path)
    if version not in (1, 2):
        raise ValueError("%s: byte 8: unsupported cost-map version %d" % (path, version))
    header = _FIXED.size + 8 * (n_alt + 1)
    cells = nx * ny * n_alt * n_heading * n_wind
    if min(nx, ny, n_alt, n_heading, n_wind) < 1 or len(data) < header:
        raise ValueError("%s: byte %d: bad dimensions or truncated header" % (path, min(len(data), header)))
    payload = data[header:]
    if version == 2:
        try:
            payload = zlib.decompress(payload)
        except zlib.error as e:
            raise ValueError("%s: byte %d: corrupt compressed values: %s" % (path, header, e)) from None
    if len(payload) != cells:
        raise ValueError("%s: byte %d: %d values, header says %d" % (path, header, len(payload), cells))
    edges = np.frombuffer(data, dtype="<f8", count=n_alt + 1, offset=_FIXED.size).astype(float)
    values = np.frombuffer(payload, dtype=np.uint8).reshape(n_wind, n_heading, n_alt, ny, nx)
    return CostMapData(cell, ox, oy, fe, edges, values.copy(), clip)


def load(path):
    """The C++ ``CostMap`` of a file (raises RuntimeError naming the file and byte)."""
    return _core.CostMap.load(path)


def sector_names(n):
    """Labels of heading sectors, e.g. '0 deg' (centred on +x, CCW)."""
    return ["%g deg" % (360.0 * k / n) for k in range(n)]
