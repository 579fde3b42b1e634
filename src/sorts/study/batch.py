"""A user study flown by pilot-model participants (``sorts study run``):
participant k (ID M01, M02, ...) flies scenario k mod 6 of the six
(protocol.SCENARIOS) with pilot profile k mod len(profiles), one session of
three trials as a `roslaunch sorts user_study.launch input:=pilot_model` job,
`workers` sessions at a time, each with its own ROS master port (the
self-play sweep's runner). Participants whose session is complete in the
study's trials.csv are skipped, an unfinished one continues, so a re-run
picks up where a study stopped; each session's roslaunch log is
<study>/logs/<ID>/roslaunch.log.
"""

import dataclasses
import os

from sorts.experiments import sweep
from sorts.study import protocol, records

BASE_PORT = 11611


@dataclasses.dataclass(frozen=True)
class Session:
    participant: str
    scenario: str
    profile: str
    count: int = len(records.SECOND_PILOTS)   # trials

    @property
    def name(self):
        return self.participant


def sessions(participants, profiles, first=1):
    return [Session("M%02d" % k, protocol.SCENARIOS[(k - 1) % len(protocol.SCENARIOS)],
                    profiles[(k - 1) % len(profiles)]) for k in range(first, first + participants)]


def trials_done(study, participant):
    """Trials of the participant's first session in the study's trials.csv."""
    if not os.path.isfile(records.trials_path(study)):
        return 0
    return sum(1 for r in records.load(study, allow_empty=True) if r["participant"] == participant and r["session"] == 1)


def run(study, participants, profiles=("careful", "average", "hurried"), seed=1, workers=2, launch_args=(),
        log=print, base_port=BASE_PORT):
    """Run the sessions not yet done; returns {participant: exit code}."""
    study = os.path.abspath(study)
    todo = [s for s in sessions(participants, list(profiles)) if trials_done(study, s.participant) < s.count]
    log("sorts study run: %d of %d pilot-model participants to fly -> %s" % (
        len(todo), participants, records.trials_path(study)))

    def command(job, _folder, port, seed_, args):
        return ["roslaunch", "-p", str(port), "sorts", "user_study.launch", "participant:=%s" % job.participant,
                "scenario:=%s" % job.scenario, "participant_profile:=%s" % job.profile, "input:=pilot_model",
                "study:=%s" % study, "seed:=%d" % seed_] + list(args)

    return sweep.run(todo, os.path.join(study, "logs"), seed, workers, launch_args, log, command, base_port,
                     finished=lambda job, _folder: trials_done(study, job.participant), unit="trials")
