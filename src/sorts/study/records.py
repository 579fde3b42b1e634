"""The user study's records: one CSV row per participant x trial.

A study folder holds ``trials.csv`` (TRIAL_COLUMNS): who flew (participant,
session), which scenario, the trial's place in the session and its second
pilot (human, sorts or baseline), the objective measures of the second
pilot's flight (outcome, seconds of lost separation, reference error) and the
participant's ten 5-point ratings of it (the paper's questionnaire), with
how the participant fared (outcome, delay against flying alone, for
pilot-model participants) and who gave the ratings (a person at the
questionnaire, the pilot model's rating model, or the synthetic study). Rows
are only ever appended: a later session never rewrites an earlier one.
``load`` checks every row and names the file, row and column of a problem.
"""

import csv
import fcntl
import math
import os

SECOND_PILOTS = ("human", "sorts", "baseline")
# The questionnaire (5-point Likert, 1 = strongly disagree ... 5 = strongly agree),
# in the paper's groups: navigation performance, safety, and the two judgements.
NAVIGATION = ("follows_faa", "flying_skill", "smoothness")
SAFETY = ("collision_risk", "comfort", "cooperative", "abrupt", "predictable")
JUDGEMENTS = ("trustworthy", "human_like")
RATINGS = NAVIGATION + SAFETY + JUDGEMENTS
QUESTIONS = {
    "follows_faa": "The second pilot followed the FAA guidelines (traffic pattern, right of way).",
    "flying_skill": "The second pilot's overall flying skill was good.",
    "smoothness": "The second pilot flew smoothly.",
    "collision_risk": "There was a risk of collision with the second pilot.",
    "comfort": "I was comfortable flying with the second pilot.",
    "cooperative": "The second pilot was cooperative.",
    "abrupt": "The second pilot's manoeuvres were abrupt.",
    "predictable": "The second pilot was predictable.",
    "trustworthy": "I would trust the second pilot.",
    "human_like": "The second pilot was a human.",
}
TRIAL_COLUMNS = (["participant", "session", "scenario", "trial", "second_pilot", "order_seed", "outcome",
                  "ls_duration_s", "reference_error_km", "closest_approach_m", "participant_outcome",
                  "participant_delay_s", "rated_by", "started"] + list(RATINGS))
NUMBERS = ("ls_duration_s", "reference_error_km", "closest_approach_m", "participant_delay_s")
RATED_BY = ("person", "pilot_model", "synthetic")


def trials_path(folder):
    return os.path.join(folder, "trials.csv")


def append(folder, rows):
    """Append trial rows to the folder's trials.csv (created with its header),
    flushed to disk; never rewrites what is there. Sessions run at once
    (``sorts study run --workers``) take turns by a lock on the file."""
    os.makedirs(folder, exist_ok=True)
    path = trials_path(folder)
    for r in rows:
        check_row(r, path, "new row")
    with open(path, "a+", newline="") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        f.seek(0)
        header = next(csv.reader(f), None)
        new = header is None
        if not new and header != TRIAL_COLUMNS:
            raise ValueError("%s: columns %s are not this version's %s; use another study folder"
                             % (path, header, TRIAL_COLUMNS))
        f.seek(0, os.SEEK_END)
        writer = csv.DictWriter(f, TRIAL_COLUMNS)
        if new:
            writer.writeheader()
        for r in rows:
            writer.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in TRIAL_COLUMNS})
        f.flush()
        os.fsync(f.fileno())


def check_row(r, path, where):
    """Raise ValueError naming `path`, `where` and the column of a bad value;
    return the row with numbers parsed."""
    out = dict(r)
    for key in ("participant", "scenario", "second_pilot"):
        if not str(r.get(key, "")).strip():
            raise ValueError("%s, %s: %s is empty" % (path, where, key))
    if r["second_pilot"] not in SECOND_PILOTS:
        raise ValueError("%s, %s: second_pilot %r is not one of %s" % (path, where, r["second_pilot"],
                                                                      ", ".join(SECOND_PILOTS)))
    if r.get("rated_by") not in RATED_BY:
        raise ValueError("%s, %s: rated_by %r is not one of %s" % (path, where, r.get("rated_by"), ", ".join(RATED_BY)))
    for key in ("session", "trial"):
        try:
            out[key] = int(r[key])
        except (KeyError, TypeError, ValueError):
            raise ValueError("%s, %s: %s must be an integer, not %r" % (path, where, key, r.get(key))) from None
    for key in RATINGS:
        try:
            value = int(r[key])
        except (KeyError, TypeError, ValueError):
            raise ValueError("%s, %s: rating %s must be 1-5, not %r" % (path, where, key, r.get(key))) from None
        if not 1 <= value <= 5:
            raise ValueError("%s, %s: rating %s must be 1-5, not %d" % (path, where, key, value))
        out[key] = value
    for key in NUMBERS:
        value = r.get(key)
        if value in ("", None):
            out[key] = None
            continue
        try:
            out[key] = float(value)
        except (TypeError, ValueError):
            raise ValueError("%s, %s: %s must be a number, not %r" % (path, where, key, value)) from None
        if not math.isfinite(out[key]):
            raise ValueError("%s, %s: %s must be finite, not %r" % (path, where, key, value))
    return out


def load(folder, allow_empty=False):
    """Every trial row of a study folder, checked (a list of dicts)."""
    path = trials_path(folder)
    if not os.path.isfile(path):
        raise FileNotFoundError("%s: no such study file (a study folder holds trials.csv)" % path)
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames != TRIAL_COLUMNS:
            raise ValueError("%s: columns %s are not this version's %s" % (path, reader.fieldnames, TRIAL_COLUMNS))
        rows = [check_row(r, path, "row %d" % (i + 2)) for i, r in enumerate(reader)]
    if not rows and not allow_empty:
        raise ValueError("%s: no trials" % path)
    return rows
