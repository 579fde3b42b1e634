"""The questionnaire after each trial: asked of a person at a terminal, or
answered by the rating model of a pilot-model participant.

``ask`` puts the paper's ten statements (records.QUESTIONS) one by one and
reads a rating 1-5 for each (1 = strongly disagree ... 5 = strongly agree);
anything else is asked again. An end of input (a closed terminal) is a
clear error, not a made-up answer.

``RatingModel`` stands in for a pilot rating the second pilot when the
participant is the reactive pilot model. It sees only what a pilot in the
participant's seat sees of the second pilot's flight (``observe``): how
close it came and for how long within separation, how far it strayed from
the traffic pattern's path (reference error), whether it flew the pattern
(a downwind or a natural straight-in, an established final, no low
crossing of the field), how smoothly it turned, and how much it delayed the
participant. It is never told who the second pilot is. Each statement's
rating is 3 + a participant's leniency + the statement's evidence (each
measure mapped linearly between a good and a bad anchor to +1 ... -1, the
anchors below with their reason) + trial noise, rounded into 1-5; the
negatively worded statements (collision risk, abrupt) fall with the
evidence. Which evidence each statement rests on is in ``evidence`` (no two
statements but the reverse-worded pair smoothness / abrupt share all of theirs). The anchors are modelling choices, stated so that they can be
argued with; the study's conclusions about SoRTS are only as good as them
until pilots fly it.
"""

import dataclasses
import math

import numpy as np

from sorts.study import records

SCALE = "1 = strongly disagree, 2 = disagree, 3 = neutral, 4 = agree, 5 = strongly agree"

# Evidence anchors: (good, bad) values of each measure. The closest approach's
# are the participant's own: at its profile's conflict distance + CLOSEST_EASE_M
# it is at ease, at the separation minimum (CLOSEST_BAD_M) it is not.
CLOSEST_EASE_M = 500.0
CLOSEST_BAD_M = 500.0
LS_S = (0.0, 30.0)                 # any time within separation is bad; half a minute is as bad as it gets
REFERENCE_KM = (0.4, 1.5)          # the pattern's own scatter among real pilots vs. clearly off it
FINAL_KM = (1.2, 0.4)              # a 3/4 nmi established final vs. AC 90-66C's 1/4 mile minimum
DELAY_S = (0.0, 180.0)             # no delay vs. a 360 and an extended downwind forced on the participant
TURN_JERK = (0.4, 2.0)             # RMS change of turn rate [deg/s per s]: eased turns vs. snapped bank
LENIENCY_STD = 0.4                 # participants differ in how generously they rate
NOISE_STD = 0.45                   # and from item to item


@dataclasses.dataclass(frozen=True)
class Observation:
    """What the participant saw of the second pilot in one trial."""
    landed: bool
    closest_m: float
    ls_s: float
    reference_km: float          # None when its track is too short
    flew_pattern: bool           # a downwind, or a straight-in where that is natural
    established_final_km: float  # None when it did not land by the stabilised-approach definition
    crossed_field_low: bool
    turn_jerk: float             # RMS change of turn rate [deg/s per s]
    participant_delay_s: float   # None when not measured (the participant did not land both times)


def _evidence(value, anchors):
    """+1 at the good anchor, -1 at the bad one, linear between, clipped."""
    if value is None or not math.isfinite(value):
        return 0.0
    good, bad = anchors
    return float(np.clip(1.0 - 2.0 * (value - good) / (bad - good), -1.0, 1.0))


def turn_jerk(t, xy):
    """RMS change of turn rate [deg/s per s] along a track (t [s], xy [m])."""
    t, xy = np.asarray(t, float), np.asarray(xy, float)
    if len(t) < 4:
        return None
    v = np.diff(xy, axis=0) / np.diff(t)[:, None]
    moving = np.hypot(v[:, 0], v[:, 1]) > 5.0
    course = np.unwrap(np.arctan2(v[:, 1], v[:, 0]))
    tm = 0.5 * (t[1:] + t[:-1])
    rate = np.degrees(np.diff(course)) / np.diff(tm)
    ok = moving[1:] & moving[:-1]
    jerk = np.diff(rate) / np.diff(tm[1:])
    ok = ok[1:] & ok[:-1]
    return float(np.sqrt(np.mean(jerk[ok] ** 2))) if ok.any() else None


class RatingModel:
    """The ratings a pilot-model participant gives (module docstring)."""

    def __init__(self, seed, conflict_distance_m=1000.0):
        """`conflict_distance_m`: the participant's profile's (config/pilot_profiles.yaml)."""
        self.rng = np.random.default_rng(seed)
        self.leniency = float(self.rng.normal(0.0, LENIENCY_STD))
        self.closest = (conflict_distance_m + CLOSEST_EASE_M, CLOSEST_BAD_M)

    def evidence(self, o):
        """Each statement's evidence in [-1, 1] (+1: the best a pilot could say of it)."""
        near = min(_evidence(o.closest_m, self.closest), _evidence(o.ls_s, LS_S))
        path = _evidence(o.reference_km, REFERENCE_KM)
        final = _evidence(o.established_final_km, FINAL_KM) if o.landed else -1.0
        pattern = np.mean([1.0 if o.flew_pattern else -1.0, -1.0 if o.crossed_field_low else 1.0, final])
        smooth = _evidence(o.turn_jerk, TURN_JERK)
        delay = _evidence(o.participant_delay_s, DELAY_S)
        landed = 1.0 if o.landed else -1.0
        faa = float(np.mean([pattern, path]))
        # Where the pattern says it will be, turning so that its intent can be read.
        predictable = float(np.mean([path, pattern, smooth]))
        return {
            "follows_faa": faa,
            "flying_skill": float(np.mean([landed, faa, smooth])),
            "smoothness": smooth,
            "collision_risk": near,            # worded negatively: rated high when near is bad
            # At ease with traffic that keeps its distance and does what the pattern says it will.
            "comfort": float(np.mean([near, predictable])),
            # Made room (did not delay the participant) and shared the circuit rather than cutting in.
            "cooperative": float(np.mean([delay, pattern])),
            "abrupt": smooth,                  # worded negatively
            "predictable": predictable,
            "trustworthy": float(np.mean([near, faa, landed])),
            "human_like": float(np.mean([pattern, smooth])),
        }

    def rate(self, observation):
        """{statement: 1-5} for one trial."""
        out = {}
        for name, e in self.evidence(observation).items():
            sign = -1.0 if name in ("collision_risk", "abrupt") else 1.0
            value = 3.0 + sign * (2.0 * e + self.leniency) + self.rng.normal(0.0, NOISE_STD)
            out[name] = int(np.clip(np.rint(value), 1, 5))
        return out


def ask(read_line, write, second_pilot_label="the second pilot"):
    """Ask the ten statements; `read_line()` returns one line of input ('' at
    the end of input), `write(text)` shows text. Returns {statement: 1-5}."""
    write("\nQuestionnaire about %s (%s)\n" % (second_pilot_label, SCALE))
    out = {}
    for k, name in enumerate(records.RATINGS, start=1):
        while True:
            write("%2d/%d  %s  [1-5]: " % (k, len(records.RATINGS), records.QUESTIONS[name]))
            line = read_line()
            if line == "":
                raise EOFError("the questionnaire's input ended before statement %d (%s)" % (k, name))
            text = line.strip()
            if text in ("1", "2", "3", "4", "5"):
                out[name] = int(text)
                break
            write("    please answer with one number from 1 to 5\n")
    return out
