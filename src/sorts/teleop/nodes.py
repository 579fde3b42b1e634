"""The teleop nodes: a person's input to one aircraft's set-points.

teleop_keyboard: keys from the terminal it runs in (cbreak mode, like
teleop_twist_keyboard; run it with `output="screen"` and `launch-prefix` of a
terminal, or by `rosrun` in one) and from the ~keys topic (std_msgs/String,
each character one key press: for a remote panel, and for tests).
teleop_joystick: sensor_msgs/Joy on ~joy (remapped to /joy by default, the
`joy` package's topic).
teleop_gamepad: reads a gamepad or joystick through evdev and publishes
sensor_msgs/Joy on /joy (~device: an event device path; default the first
with X and Y axes), for teleop_joystick.

teleop_keyboard and teleop_joystick publish sorts/AircraftCommand
(MODE_SETPOINTS) for ~aircraft_id on /aircraft_command at the config's
rate_hz, and print the set-points when they change. Params: ~aircraft_id
(required), ~config (default config/teleop.yaml)."""

import select
import sys
import threading

import rospy
from sensor_msgs.msg import Joy
from std_msgs.msg import String

from sorts import paths
from sorts.msg import AircraftCommand
from sorts.teleop import setpoints


def _key_name(key):
    """How a key reads in the help line: 'a', Esc, Ctrl-X."""
    if key.isprintable():
        return repr(key)
    return "Esc" if key == "\x1b" else "Ctrl-" + chr(ord(key) + 64)


class _Teleop:
    """What both nodes share: the config, the set-points, the publishing loop."""

    def __init__(self, name):
        rospy.init_node(name)
        if not rospy.has_param("~aircraft_id"):
            rospy.logfatal("%s: set ~aircraft_id (the aircraft to fly)" % name)
            raise SystemExit(2)
        ident = rospy.get_param("~aircraft_id")
        if isinstance(ident, bool) or not isinstance(ident, int) or ident < 0:
            rospy.logfatal("%s: ~aircraft_id must be an aircraft id (an integer >= 0), not %r" % (name, ident))
            raise SystemExit(2)
        self.aircraft_id = ident
        path = rospy.get_param("~config", "") or paths.config_path("teleop.yaml")
        try:
            self.config = setpoints.load_config(path)
        except (OSError, setpoints.ConfigError) as e:
            rospy.logfatal("%s: %s" % (name, e))
            raise SystemExit(2)
        self.name = name
        self.lock = threading.Lock()
        self.sp = self.config.start
        self.shown = None
        self.pub = rospy.Publisher("/aircraft_command", AircraftCommand, queue_size=10)

    def command(self):
        with self.lock:
            sp = self.sp
        msg = AircraftCommand(aircraft_id=self.aircraft_id, mode=AircraftCommand.MODE_SETPOINTS,
                              airspeed=sp.airspeed, bank=sp.bank, vertical_rate=sp.vertical_rate)
        msg.header.stamp = rospy.Time.now()
        return msg, sp

    def spin(self):
        rate = rospy.Rate(self.config.rate_hz)
        while not rospy.is_shutdown():
            msg, sp = self.command()
            self.pub.publish(msg)
            if sp != self.shown:
                self.shown = sp
                rospy.loginfo("%s: aircraft %d: %s" % (self.name, self.aircraft_id, sp.describe()))
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


class KeyboardTeleop(_Teleop):
    def __init__(self):
        super().__init__("teleop_keyboard")
        rospy.Subscriber("~keys", String, lambda m: self.keys(m.data), queue_size=100)
        names = {a: k for k, a in self.config.keys.items()}
        rospy.loginfo("teleop_keyboard: aircraft %d; keys: %s" % (self.aircraft_id, ", ".join(
            "%s %s" % (_key_name(names[a]), a.replace("_", " ")) for a in setpoints.ACTIONS if a in names)))

    def keys(self, text):
        for key in text:
            with self.lock:
                self.sp, action = setpoints.apply_key(self.config, self.sp, key)
            if action == "quit":
                rospy.signal_shutdown("quit key")

    def read_terminal(self):
        """Keys from stdin in cbreak mode while it is a terminal (restored on exit)."""
        import termios
        import tty
        fd = sys.stdin.fileno()
        saved = termios.tcgetattr(fd)
        try:
            tty.setcbreak(fd)  # keys one by one, Ctrl-C still a SIGINT (rospy shuts down)
            while not rospy.is_shutdown():
                ready, _, _ = select.select([fd], [], [], 0.1)
                if ready:
                    self.keys(sys.stdin.read(1))
        finally:
            termios.tcsetattr(fd, termios.TCSADRAIN, saved)


class JoystickTeleop(_Teleop):
    def __init__(self):
        super().__init__("teleop_joystick")
        rospy.Subscriber("~joy", Joy, self.on_joy, queue_size=10)

    def on_joy(self, msg):
        with self.lock:
            self.sp = setpoints.from_joystick(self.config, msg.axes, self.sp)


def keyboard_main():
    node = KeyboardTeleop()
    if sys.stdin.isatty():
        threading.Thread(target=node.read_terminal, daemon=True).start()
    else:
        rospy.loginfo("teleop_keyboard: stdin is not a terminal; keys come from %s only" % rospy.resolve_name("~keys"))
    node.spin()


def joystick_main():
    JoystickTeleop().spin()


def gamepad_main():
    """The teleop_gamepad node: evdev events -> sensor_msgs/Joy on /joy at each complete update."""
    from sorts.teleop import gamepad

    rospy.init_node("teleop_gamepad")
    try:
        device, state = gamepad.open_gamepad(rospy.get_param("~device", ""))
    except (RuntimeError, ImportError) as e:
        rospy.logfatal("teleop_gamepad: %s" % e)
        raise SystemExit(2)
    rospy.loginfo("teleop_gamepad: %s (%s): %d axes, %d buttons -> /joy" % (
        device.path, device.name, len(state.axes), len(state.buttons)))
    pub = rospy.Publisher("/joy", Joy, queue_size=10)
    rospy.on_shutdown(device.close)
    try:
        for event in device.read_loop():
            if rospy.is_shutdown():
                break
            if state.apply(event):
                msg = Joy(axes=list(state.axes), buttons=list(state.buttons))
                msg.header.stamp = rospy.Time.now()
                msg.header.frame_id = device.path
                pub.publish(msg)
    except OSError as e:
        rospy.logfatal("teleop_gamepad: %s stopped: %s (unplugged?)" % (device.path, e.strerror or e))
        raise SystemExit(1)
