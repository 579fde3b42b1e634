"""The stabilised-approach landing (include/sorts/landing.h; numbers in
config/airport.yaml, ``landing``), from Python: the judge and the reports
decide landings with the planner's own code.

An aircraft lands on a runway when it crosses the gate (the threshold)
having been established on final without a break over at least
``airport.landing.min_established`` metres: inside a funnel around the
extended centreline, tracking the runway heading, not climbing, not above
the glide path (see the header for every condition).
"""

import numpy as np

from sorts import _core

ApproachProgress = _core.ApproachProgress
advance_approach = _core.advance_approach      # (airport, runway, progress, x, y, z, course, vertical_rate) -> landed
final_coordinates = _core.final_coordinates    # (airport, runway, x, y, z, course) -> FinalCoordinates
established_on_final = _core.established_on_final


def track_landing(airport, runway, xyz, dt=1.0, recorded=False):
    """Where a track (N, 3) [m], sampled every dt s, lands on runway index
    `runway`: (index of the sample that completes the first landing or None,
    ApproachProgress there, the track as judged (3, M)). Course and rate of
    climb come from the track (central differences). ``recorded``: a
    recorded (ADS-B) track that ends short of the gate is first continued to
    it along the runway heading (coverage ends low over the field)."""
    track = np.ascontiguousarray(np.asarray(xyz, dtype=float).T)
    if track.ndim != 2 or track.shape[0] != 3:
        raise ValueError("track_landing: expected positions of shape (N, 3), got %s" % (np.shape(xyz),))
    if recorded:
        track = np.ascontiguousarray(_core.continue_to_gate(airport, runway, track, dt))
    course, climb = _core.track_course_and_climb(track, dt)
    index, progress = _core.first_landing(airport, runway, track, np.asarray(course, dtype=float),
                                          np.asarray(climb, dtype=float))
    return (index if index >= 0 else None), progress, track
