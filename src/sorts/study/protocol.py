"""The user-study protocol (the paper's): one participant's session is one
scenario flown three times, once with each second pilot - a human (the
reactive pilot model, or a second person), SoRTS and the baseline - in an
order drawn from a recorded seed.

The six scenarios (``config/scenarios/user_study/<P>_<S>.yaml``, P the
participant's entry direction, S the second pilot's) hold aircraft 0, the
participant (role human), and aircraft 1, the second pilot. A planner's kind
is fixed when its node starts, so each kind of second pilot flies its own
aircraft id, all from aircraft 1's spawn: SORTS_ID (a SoRTS planner),
BASELINE_ID (a baseline planner), HUMAN_ID (role human: the pilot model or a
second person's teleop). A trial's scenario is the participant with the
second pilot of that trial under its id.
"""

import dataclasses
import os
import zlib

import numpy as np

from sorts.experiments.episode import AUTONOMOUS, HUMAN
from sorts.study import records

SCENARIOS = ("N_S", "S_N", "N_W", "W_N", "S_W", "W_S")
PARTICIPANT_ID = 0
SECOND_PILOT_IDS = {"sorts": 1, "baseline": 2, "human": 3}


def scenario_path(name_or_path, folder):
    """A scenario name (N_S ... W_S, in `folder`) or a YAML path."""
    if name_or_path in SCENARIOS:
        return os.path.join(folder, name_or_path + ".yaml")
    if os.path.isfile(name_or_path):
        return name_or_path
    raise ValueError("scenario %r is neither one of %s nor a file" % (name_or_path, ", ".join(SCENARIOS)))


def check_scenario(sc, path):
    """A study scenario: aircraft 0 the participant (role human) and aircraft
    1 the second pilot, nothing else (ValueError naming the file)."""
    ids = sorted(a.id for a in sc.aircraft)
    if ids != [PARTICIPANT_ID, 1]:
        raise ValueError("%s: a study scenario holds aircraft 0 (the participant) and 1 (the second pilot), "
                         "not %s" % (path, ids))
    participant = next(a for a in sc.aircraft if a.id == PARTICIPANT_ID)
    if participant.role != HUMAN:
        raise ValueError("%s: aircraft 0 (the participant) must have role human" % path)
    return sc


def order_seed(participant, study_seed):
    """The seed of a participant's order of second pilots: it depends only on
    the participant's ID and the study's seed (recorded in every row)."""
    return zlib.crc32(("%s/%d" % (participant, study_seed)).encode()) & 0x7FFFFFFF


def trial_order(seed):
    """The three second pilots in the order drawn from `seed`."""
    rng = np.random.default_rng(seed)
    return [records.SECOND_PILOTS[i] for i in rng.permutation(len(records.SECOND_PILOTS))]


def pilot_seed(participant, study_seed, who):
    """Which pilot the pilot model is for `who` ("participant" or "human",
    the second pilot) of this participant: the same in every trial of the
    session, another for every participant."""
    return zlib.crc32(("%s/%d/%s" % (participant, study_seed, who)).encode()) & 0x7FFFFFFF


def trial_scenario(sc, second_pilot):
    """The scenario of one trial: the participant, and the second pilot under
    its kind's id and role (a planner's or the pilot model's)."""
    if second_pilot not in SECOND_PILOT_IDS:
        raise ValueError("second pilot %r is not one of %s" % (second_pilot, ", ".join(SECOND_PILOT_IDS)))
    participant = next(a for a in sc.aircraft if a.id == PARTICIPANT_ID)
    second = next(a for a in sc.aircraft if a.id == 1)
    second = dataclasses.replace(second, id=SECOND_PILOT_IDS[second_pilot],
                                 role=HUMAN if second_pilot == "human" else AUTONOMOUS)
    return dataclasses.replace(sc, name="%s/%s" % (sc.name, second_pilot), aircraft=[participant, second])
