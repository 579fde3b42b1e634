"""The `adsb_layer` node: the planners see the other aircraft through ADS-B.

It sits between the flight simulator and the planners (self_play.launch
adsb:=true): for every true traffic picture on /traffic it publishes one
picture per autonomous aircraft on /adsb/traffic_<id> (the planner's
~traffic_topic with planner.launch adsb:=true), with the same stamp,
`decision` flag and wind, in which

* that aircraft itself is exact (it knows where it is);
* every other aircraft is its last ADS-B report if one arrived with this
  picture (``adsb_noise.LiveReceiver``: correlated horizontal error,
  25 ft altitude steps, ground-velocity error, latency, lost reports and
  outages of several seconds), stamped with the instant it describes, its
  heading the reported ground track, its airspeed the reported ground
  speed and its bank 0 (ADS-B sends neither), or missing (the planner
  predicts it on through the gap, its ~coast_s).

Every planner receives the same broadcasts: one receiver's reports serve
all. What it shows is deterministic per episode: a new episode (sim time
going back) re-seeds the receiver from ~episode_seed, which the episode
manager sets before it releases the clock (else ~seed, default 0). The
judge (episode manager) keeps reading the true /traffic.

Parameters: ~config_file (default config/adsb.yaml), ~viewers (publishers
/adsb/traffic_0 .. _<viewers - 1> made at start, so the planners connect
before the first picture; default 8; a later autonomous id gets its own
with a warning), ~seed.
"""

import math

import rospy
import yaml

from sorts.msg import AircraftState, Traffic
from sorts.paths import config_path
from sorts.traffic import adsb_noise


def load_config(path=None):
    """The layer's LiveConfig from a YAML file ({adsb: {...}}); a clear error
    naming the file on a bad one."""
    path = path or config_path("adsb.yaml")
    try:
        with open(path) as f:
            doc = yaml.safe_load(f) or {}
    except OSError as e:
        raise ValueError("%s: cannot read the ADS-B configuration (%s)" % (path, e))
    except yaml.YAMLError as e:
        raise ValueError("%s: not YAML (%s)" % (path, e))
    if not isinstance(doc, dict) or "adsb" not in doc:
        raise ValueError("%s: needs an 'adsb' mapping" % path)
    return adsb_noise.live_config(doc["adsb"], path)


def reported_state(true_state, report):
    """An AircraftState as ADS-B shows it: the report's position and ground
    velocity, stamped with the instant it describes."""
    m = AircraftState()
    m.header.frame_id = true_state.header.frame_id
    m.header.stamp = rospy.Time.from_sec(max(report.time, 0.0))
    m.id, m.role, m.on_runway = true_state.id, true_state.role, true_state.on_runway
    m.position.x, m.position.y, m.position.z = (float(v) for v in report.position)
    m.velocity.x, m.velocity.y, m.velocity.z = (float(v) for v in report.velocity)
    speed = math.hypot(report.velocity[0], report.velocity[1])
    m.heading = math.atan2(report.velocity[1], report.velocity[0]) if speed > 1.0 else true_state.heading
    m.airspeed = speed if speed > 1.0 else true_state.airspeed
    m.vertical_rate = float(report.velocity[2])
    m.bank = 0.0
    return m


def finite(a):
    return all(math.isfinite(v) for v in (a.position.x, a.position.y, a.position.z, a.velocity.x, a.velocity.y,
                                          a.velocity.z))


class AdsbLayer:
    def __init__(self):
        self.config = load_config(str(rospy.get_param("~config_file", "")) or None)
        self.base_seed = int(rospy.get_param("~seed", 0))
        viewers = int(rospy.get_param("~viewers", 8))
        if not 0 <= viewers <= 64:
            raise ValueError("~viewers must be 0-64, not %d" % viewers)
        self.receiver = adsb_noise.LiveReceiver(self.config, self.base_seed)
        self.publishers = {i: self._publisher(i) for i in range(viewers)}
        self.last_t = None
        self.reports = 0
        self.lost = 0
        rospy.Subscriber("/traffic", Traffic, self.on_traffic, queue_size=200, tcp_nodelay=True)
        rospy.loginfo("adsb_layer: %d viewers; %s", viewers, self.config.as_dict())

    @staticmethod
    def _publisher(ident):
        return rospy.Publisher("/adsb/traffic_%d" % ident, Traffic, queue_size=200, tcp_nodelay=True)

    def episode_seed(self):
        return int(rospy.get_param("~episode_seed", self.base_seed))

    def on_traffic(self, msg):
        t = msg.header.stamp.to_sec()
        if self.last_t is None or t <= self.last_t:   # the first picture, or a new episode
            seed = self.episode_seed()
            self.receiver.reset(seed)
            if self.last_t is not None:
                rospy.loginfo("adsb_layer: new episode (seed %d); %d reports so far, %d lost", seed, self.reports,
                              self.lost)
        self.last_t = t
        reports = {}
        for a in msg.aircraft:
            if not finite(a):
                continue   # nothing to broadcast; the planners drop it as they would a bad true state
            r = self.receiver.observe(a.id, t, (a.position.x, a.position.y, a.position.z),
                                      (a.velocity.x, a.velocity.y, a.velocity.z))
            self.reports += 1
            if r is None:
                self.lost += 1
            else:
                reports[a.id] = reported_state(a, r)
        for a in msg.aircraft:
            if a.role == AircraftState.ROLE_AUTONOMOUS and a.id not in self.publishers:
                rospy.logwarn("adsb_layer: autonomous aircraft %d has no viewer topic yet (~viewers); its planner "
                              "misses the pictures until it connects to /adsb/traffic_%d", a.id, a.id)
                self.publishers[a.id] = self._publisher(a.id)
        for viewer, pub in self.publishers.items():
            out = Traffic(header=msg.header, decision=msg.decision, wind=msg.wind)
            out.aircraft = [a if a.id == viewer else reports[a.id] for a in msg.aircraft
                            if a.id == viewer or a.id in reports]
            pub.publish(out)


def main():
    rospy.init_node("adsb_layer")
    try:
        AdsbLayer()
    except ValueError as e:
        rospy.logfatal("adsb_layer: %s", e)
        raise SystemExit(1)
    rospy.spin()
