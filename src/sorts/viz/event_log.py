"""The LCM event log of a run: what happened, in LCM's standard log-file
format, so `lcm-logplayer`, `lcm-logfilter` and friends read it, and
`sorts replay` re-draws it. Only LCM's log-file API is used (no multicast).

Channels and types (lcm/*.lcm, generated into the `sorts_lcm` package):

| channel            | type                          | from            |
|--------------------|-------------------------------|-----------------|
| TRAFFIC            | sorts_lcm.traffic_t           | sorts/Traffic   |
| COMMAND            | sorts_lcm.command_t           | sorts/AircraftCommand |
| PLANNER_DECISION   | sorts_lcm.planner_decision_t  | sorts/PlannerDecision |
| EVENT              | sorts_lcm.event_t             | episode events  |

Event timestamps (`utime`) are sim time in microseconds.
"""

import collections
import os
import warnings

import lcm
import numpy as np

import sorts_lcm

CHANNELS = {
    "TRAFFIC": sorts_lcm.traffic_t,
    "COMMAND": sorts_lcm.command_t,
    "PLANNER_DECISION": sorts_lcm.planner_decision_t,
    "EVENT": sorts_lcm.event_t,
}


def utime(stamp):
    """rospy Time -> microseconds."""
    return int(stamp.secs) * 1_000_000 + int(stamp.nsecs) // 1000


def traffic_to_lcm(msg):
    out = sorts_lcm.traffic_t()
    out.utime = utime(msg.header.stamp)
    out.decision = bool(msg.decision)
    for a in msg.aircraft:
        s = sorts_lcm.aircraft_state_t()
        s.utime = utime(a.header.stamp)
        s.id, s.role = a.id, a.role
        s.position = [a.position.x, a.position.y, a.position.z]
        s.velocity = [a.velocity.x, a.velocity.y, a.velocity.z]
        s.heading, s.airspeed, s.bank, s.vertical_rate = a.heading, a.airspeed, a.bank, a.vertical_rate
        out.aircraft.append(s)
    out.num_aircraft = len(out.aircraft)
    return out


def command_to_lcm(msg, now_utime):
    out = sorts_lcm.command_t()
    out.utime = now_utime
    out.decision_utime = utime(msg.decision_stamp)
    out.aircraft_id, out.mode, out.primitive_id = msg.aircraft_id, msg.mode, msg.primitive_id
    out.airspeed, out.bank, out.vertical_rate = msg.airspeed, msg.bank, msg.vertical_rate
    return out


def decision_to_lcm(msg):
    out = sorts_lcm.planner_decision_t()
    out.utime = utime(msg.header.stamp)
    out.aircraft_id, out.planner, out.primitive_id = msg.aircraft_id, msg.planner, msg.primitive_id
    out.iterations, out.nodes, out.leaves_evaluated = msg.iterations, msg.nodes, msg.leaves_evaluated
    out.intent_calls, out.intent_fallbacks, out.latency_ms = msg.intent_calls, msg.intent_fallbacks, msg.latency_ms
    n = min(len(msg.top_actions), len(msg.top_visits))
    out.num_top, out.top_actions, out.top_visits = n, list(msg.top_actions[:n]), list(msg.top_visits[:n])
    out.cornered, out.escape_partner = msg.cornered, msg.escape_partner
    out.num_announced, out.announced_by = len(msg.announced_by), list(msg.announced_by)
    out.announce_wait_ms = msg.announce_wait_ms
    return out


class EventLogWriter:
    """Appends events to an LCM log file (created with its folder)."""

    def __init__(self, path):
        folder = os.path.dirname(os.path.abspath(path))
        os.makedirs(folder, exist_ok=True)
        self.path = path
        self.log = lcm.EventLog(path, "w", overwrite=True)
        self.count = collections.Counter()

    def write(self, channel, message, event_utime=None):
        self.log.write_event(int(message.utime if event_utime is None else event_utime), channel, message.encode())
        self.count[channel] += 1

    def event(self, event_utime, kind, aircraft_id=-1, text=""):
        e = sorts_lcm.event_t()
        e.utime, e.kind, e.aircraft_id, e.text = int(event_utime), kind, int(aircraft_id), text
        self.write("EVENT", e)

    def close(self):
        self.log.close()


def read(path):
    """{channel: [decoded message, ...]} of a log, in file order. Unknown
    channels are skipped, and so are the events of a known channel written
    with another version of its type (their LCM fingerprint is not today's,
    e.g. PLANNER_DECISION in logs from before a field was added): the other
    channels of such a log stay readable, and a warning counts what was
    skipped. A corrupt file raises ValueError naming it."""
    if not os.path.isfile(path):
        raise FileNotFoundError("%s: no such LCM log" % path)
    out = collections.defaultdict(list)
    other_version = collections.Counter()
    try:
        log = lcm.EventLog(path, "r")
        for event in log:
            kind = CHANNELS.get(event.channel)
            if kind is None:
                continue
            if event.data[:8] != kind._get_packed_fingerprint():
                other_version[event.channel] += 1
                continue
            out[event.channel].append(kind.decode(event.data))
        log.close()
    except (IOError, ValueError) as e:
        raise ValueError("%s: not a readable LCM log: %s" % (path, e)) from None
    if other_version:
        warnings.warn("%s: skipped %s, written with another version of the message type"
                      % (path, ", ".join("%d %s events" % (n, c) for c, n in sorted(other_version.items()))))
    return out


def tracks(traffic):
    """{aircraft id: (t [s], xyz (N, 3) [m], role)} from TRAFFIC messages."""
    rows = collections.defaultdict(list)
    roles = {}
    for pic in traffic:
        for a in pic.aircraft:
            rows[a.id].append((pic.utime * 1e-6, *a.position))
            roles[a.id] = a.role
    return {i: (np.array(r)[:, 0], np.array(r)[:, 1:4], roles[i]) for i, r in rows.items()}
