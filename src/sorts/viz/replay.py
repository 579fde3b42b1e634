"""`sorts replay LOG`: re-draw a run from its LCM event log, as a PNG of the
tracks over the airport, or live in rviz by re-publishing the recorded
traffic pictures on /traffic (at the recorded pace times --speed)."""

import time

from sorts.viz import event_log


def summary(log):
    counts = ", ".join("%d %s" % (len(v), k) for k, v in sorted(log.items()))
    traffic = log.get("TRAFFIC", [])
    span = (traffic[-1].utime - traffic[0].utime) * 1e-6 if len(traffic) > 1 else 0.0
    return "%s over %.0f s of sim time" % (counts or "no events", span)


def plot(log, airport, png, title=""):
    from sorts.viz import plots

    tracks = event_log.tracks(log.get("TRAFFIC", []))
    if not tracks:
        raise ValueError("the log has no traffic pictures to draw")
    events = [(e.utime * 1e-6, e.kind, e.aircraft_id) for e in log.get("EVENT", [])]
    plots.plot_tracks(airport, tracks, png, title, events)


def to_rviz(log, speed=1.0):
    """Re-publish the TRAFFIC pictures on /traffic (traffic_markers draws them)."""
    import rospy

    from sorts.msg import AircraftState, Traffic

    rospy.init_node("sorts_replay", anonymous=True)
    pub = rospy.Publisher("/traffic", Traffic, queue_size=10, latch=True)
    time.sleep(1.0)  # let subscribers connect
    pictures = log.get("TRAFFIC", [])
    start_wall, start_sim = time.monotonic(), pictures[0].utime if pictures else 0
    for pic in pictures:
        if rospy.is_shutdown():
            return
        wait = (pic.utime - start_sim) * 1e-6 / speed - (time.monotonic() - start_wall)
        if wait > 0:
            time.sleep(wait)
        msg = Traffic()
        msg.header.stamp = rospy.Time.from_sec(pic.utime * 1e-6)
        msg.header.frame_id = "map"
        msg.decision = pic.decision
        for a in pic.aircraft:
            s = AircraftState(id=a.id, role=a.role, heading=a.heading, airspeed=a.airspeed, bank=a.bank,
                              vertical_rate=a.vertical_rate)
            s.header = msg.header
            s.position.x, s.position.y, s.position.z = a.position
            s.velocity.x, s.velocity.y, s.velocity.z = a.velocity
            msg.aircraft.append(s)
        pub.publish(msg)
