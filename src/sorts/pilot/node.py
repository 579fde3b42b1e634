"""The `pilot_model` node: reactive pilot models fly the simulator's human aircraft.

It answers every traffic picture (/traffic) with AircraftCommand set-points
(MODE_SETPOINTS, decision_stamp = the picture's stamp) for each human aircraft
it flies: those in ~aircraft_ids, or every human aircraft in the picture
when that list is empty (the default). In lockstep the simulator waits for
these answers at every picture (its ~paced_humans), so an episode with pilot
models is as repeatable as one without.

Each aircraft gets its pilot when it first appears in an episode (a picture
at t = 0, or sim time going back, starts a new one), from
~aircraft_<id>/{runway, profile, seed} when set (the episode manager sets
them before it releases the clock), else from ~runway (default "26"),
~profile (default "average") and ~seed (default 0). Profiles come from
~profiles_file (default config/pilot_profiles.yaml). What a pilot decides
(go_around, extend_downwind, orbit, give_way) goes to /sorts/events with
the reason as text, and to the log.
"""

import rospy

from sorts.maps import airport as airport_model
from sorts.msg import AircraftCommand, AircraftState, Event, Traffic
from sorts.pilot import profiles
from sorts.pilot.reactive import ReactivePilot


def _state(a):
    return {"id": a.id, "position": (a.position.x, a.position.y, a.position.z),
            "velocity": (a.velocity.x, a.velocity.y), "heading": a.heading, "airspeed": a.airspeed,
            "vertical_rate": a.vertical_rate, "on_runway": a.on_runway}


class PilotModelNode:
    def __init__(self):
        ids = rospy.get_param("~aircraft_ids", [])
        if not isinstance(ids, list) or any(isinstance(i, bool) or not isinstance(i, int) or i < 0 for i in ids):
            raise ValueError("~aircraft_ids must be a list of aircraft ids (integers >= 0), not %r" % (ids,))
        self.ids = set(ids)
        self.profiles_file = str(rospy.get_param("~profiles_file", "") or profiles.default_path())
        self.profiles = profiles.load(self.profiles_file)
        self.default = {"runway": str(rospy.get_param("~runway", "26")),
                        "profile": str(rospy.get_param("~profile", profiles.DEFAULT_PROFILE)),
                        "seed": int(rospy.get_param("~seed", 0))}
        if self.default["profile"] not in self.profiles:
            raise ValueError("unknown ~profile %r (%s has %s)" % (self.default["profile"], self.profiles_file,
                                                                 sorted(self.profiles)))
        self.airport = airport_model.from_rosparam(rospy.get_param("~airport_namespace", "/airport"))
        self.pilots = {}            # id -> ReactivePilot, or None when it could not be made
        self.last_t = None
        self.commands = rospy.Publisher("/aircraft_command", AircraftCommand, queue_size=100)
        self.events = rospy.Publisher("/sorts/events", Event, queue_size=100)
        rospy.Subscriber("/traffic", Traffic, self.on_traffic, queue_size=200)
        rospy.loginfo("pilot_model: flying %s, profile %s by default (%s)",
                      "human aircraft %s" % sorted(self.ids) if self.ids else "every human aircraft",
                      self.default["profile"], self.profiles_file)

    def settings(self, ident):
        """runway, profile and seed of aircraft `ident` for this episode."""
        mine = rospy.get_param("~aircraft_%d" % ident, {})
        out = dict(self.default)
        if isinstance(mine, dict):
            out.update({k: mine[k] for k in ("runway", "profile", "seed") if k in mine})
        return out

    def pilot(self, ident, state):
        if ident not in self.pilots:
            s = self.settings(ident)
            try:
                if s["profile"] not in self.profiles:
                    raise ValueError("unknown profile %r (%s has %s)" % (s["profile"], self.profiles_file,
                                                                        sorted(self.profiles)))
                self.pilots[ident] = ReactivePilot(self.airport, ident, str(s["runway"]), self.profiles[s["profile"]],
                                                   int(s["seed"]), state)
                rospy.loginfo("pilot_model: aircraft %d: a %s pilot (seed %d) to runway %s by %s", ident,
                              s["profile"], int(s["seed"]), s["runway"], self.pilots[ident].route_type)
            except (ValueError, TypeError) as e:
                # Answered with wings level all the same, so a lockstep simulator is not kept waiting.
                rospy.logerr("pilot_model: cannot fly aircraft %d: %s; it holds wings level", ident, e)
                self.pilots[ident] = None
        return self.pilots[ident]

    def on_traffic(self, msg):
        t = msg.header.stamp.to_sec()
        if self.last_t is not None and (t < self.last_t - 1e-6 or t <= 1e-6):
            self.pilots.clear()          # a new episode
        self.last_t = t
        states = [_state(a) for a in msg.aircraft]
        for a, s in zip(msg.aircraft, states):
            if a.role != AircraftState.ROLE_HUMAN or a.on_runway or (self.ids and a.id not in self.ids):
                continue
            pilot = self.pilot(a.id, s)
            cmd = (a.airspeed, 0.0, 0.0) if pilot is None else pilot.command(t, states)
            if pilot is not None:
                for when, kind, text in pilot.drain_events():
                    rospy.loginfo("pilot_model: t=%.0f s aircraft %d: %s: %s", when, a.id, kind, text)
                    ev = Event(kind=kind, aircraft_id=a.id, text=text)
                    ev.header.stamp = rospy.Time.from_sec(when)
                    self.events.publish(ev)
            if cmd is None:
                continue
            out = AircraftCommand(aircraft_id=a.id, mode=AircraftCommand.MODE_SETPOINTS, airspeed=cmd[0],
                                  bank=cmd[1], vertical_rate=cmd[2])
            out.header.stamp = msg.header.stamp
            out.decision_stamp = msg.header.stamp
            self.commands.publish(out)


def main():
    rospy.init_node("pilot_model")
    try:
        PilotModelNode()
    except (ValueError, OSError) as e:
        rospy.logfatal("pilot_model: %s", e)
        raise SystemExit(2)
    rospy.spin()
