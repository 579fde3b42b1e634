"""Set-points a person flies by (airspeed, bank, rate of climb) and how input
moves them. Pure: no ROS. The teleop nodes (sorts.teleop.nodes) feed keys or
sensor_msgs/Joy axes through these and publish the result as an
AircraftCommand (MODE_SETPOINTS); the simulator holds the last one.

Units inside are SI (m/s, rad, m/s); the YAML speaks pilots' units (kt, deg,
ft/min), converted once at load time."""

import dataclasses
import math

import yaml

from sorts.sim.flight_dynamics import FPM, KT
ACTIONS = ("bank_left", "bank_right", "climb", "descend", "faster", "slower", "wings_level", "level_off", "quit")
AXES = ("bank", "vertical_rate", "airspeed")


@dataclasses.dataclass(frozen=True)
class Setpoints:
    airspeed: float       # [m/s]
    bank: float           # [rad], positive into a left turn (AircraftState.bank)
    vertical_rate: float  # [m/s], positive up

    def describe(self):
        """One line for a terminal: what the pilot holds, in pilots' units."""
        turn = "left" if self.bank > 1e-9 else "right" if self.bank < -1e-9 else "wings level"
        return "airspeed %3.0f kt | bank %2.0f deg %s | vertical speed %+5.0f ft/min" % (
            self.airspeed / KT, abs(math.degrees(self.bank)), turn, self.vertical_rate / FPM)


@dataclasses.dataclass(frozen=True)
class Limits:
    min_airspeed: float
    max_airspeed: float
    max_bank: float
    max_vertical_rate: float

    def clamp(self, sp):
        return Setpoints(min(max(sp.airspeed, self.min_airspeed), self.max_airspeed),
                         min(max(sp.bank, -self.max_bank), self.max_bank),
                         min(max(sp.vertical_rate, -self.max_vertical_rate), self.max_vertical_rate))


@dataclasses.dataclass(frozen=True)
class Axis:
    index: int
    scale: float


@dataclasses.dataclass(frozen=True)
class TeleopConfig:
    rate_hz: float
    limits: Limits
    start: Setpoints
    steps: Setpoints             # one key press: airspeed, bank, rate of climb
    keys: dict                   # character -> action (one of ACTIONS)
    axes: dict                   # "bank" / "vertical_rate" / "airspeed" -> Axis
    deadzone: float


class ConfigError(ValueError):
    """A teleop YAML that cannot be used; the message names the file and key."""


def _number(tree, key, where, positive=False):
    if key not in tree:
        raise ConfigError("%s: missing %s" % (where, key))
    v = tree[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ConfigError("%s: %s must be a finite number, not %r" % (where, key, v))
    if positive and v <= 0:
        raise ConfigError("%s: %s must be positive, not %r" % (where, key, v))
    return float(v)


def _section(tree, key, where):
    v = tree.get(key) if isinstance(tree, dict) else None
    if not isinstance(v, dict):
        raise ConfigError("%s: missing section %s" % (where, key))
    return v


def parse_config(text, source="teleop.yaml"):
    """TeleopConfig from the YAML text of config/teleop.yaml; ConfigError
    naming `source` and the key for anything missing or malformed."""
    try:
        root = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ConfigError("%s: not YAML: %s" % (source, e)) from None
    t = _section(root, "teleop", source)
    where = source + ": teleop"
    lim = _section(t, "limits", where)
    speeds = lim.get("airspeed_kt")
    if (not isinstance(speeds, list) or len(speeds) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in speeds)
            or not 0 < speeds[0] < speeds[1]):
        raise ConfigError("%s.limits: airspeed_kt must be [slowest, fastest] with 0 < slowest < fastest, not %r"
                          % (where, speeds))
    limits = Limits(speeds[0] * KT, speeds[1] * KT,
                    math.radians(_number(lim, "bank_deg", where + ".limits", positive=True)),
                    _number(lim, "vertical_rate_fpm", where + ".limits", positive=True) * FPM)
    s = _section(t, "start", where)
    start = Setpoints(_number(s, "airspeed_kt", where + ".start") * KT,
                      math.radians(_number(s, "bank_deg", where + ".start")),
                      _number(s, "vertical_rate_fpm", where + ".start") * FPM)
    if limits.clamp(start) != start:
        raise ConfigError("%s.start: set-points outside the limits" % where)
    kb = _section(t, "keyboard", where)
    st = _section(kb, "steps", where + ".keyboard")
    steps = Setpoints(_number(st, "airspeed_kt", where + ".keyboard.steps", positive=True) * KT,
                      math.radians(_number(st, "bank_deg", where + ".keyboard.steps", positive=True)),
                      _number(st, "vertical_rate_fpm", where + ".keyboard.steps", positive=True) * FPM)
    keys = {}
    for action, key in _section(kb, "keys", where + ".keyboard").items():
        if action not in ACTIONS:
            raise ConfigError("%s.keyboard.keys: unknown action %r (one of %s)" % (where, action, ", ".join(ACTIONS)))
        if not isinstance(key, str) or len(key) != 1:
            raise ConfigError("%s.keyboard.keys.%s: a key is one character, not %r" % (where, action, key))
        if key in keys:
            raise ConfigError("%s.keyboard.keys: %r is bound to both %s and %s" % (where, key, keys[key], action))
        keys[key] = action
    js = _section(t, "joystick", where)
    axes = {}
    for name, spec in _section(js, "axes", where + ".joystick").items():
        if name not in AXES:
            raise ConfigError("%s.joystick.axes: unknown set-point %r (one of %s)" % (where, name, ", ".join(AXES)))
        if not isinstance(spec, dict):
            raise ConfigError("%s.joystick.axes.%s: expected {index, scale}" % (where, name))
        index = spec.get("index")
        if isinstance(index, bool) or not isinstance(index, int) or index < 0:
            raise ConfigError("%s.joystick.axes.%s: index must be an integer >= 0, not %r" % (where, name, index))
        axes[name] = Axis(index, _number(spec, "scale", "%s.joystick.axes.%s" % (where, name)))
    deadzone = _number(js, "deadzone", where + ".joystick")
    if not 0.0 <= deadzone < 1.0:
        raise ConfigError("%s.joystick: deadzone must be in [0, 1), not %r" % (where, deadzone))
    return TeleopConfig(_number(t, "rate_hz", where, positive=True), limits, start, steps, keys, axes, deadzone)


def load_config(path):
    """parse_config of a file; FileNotFoundError / ConfigError name it."""
    with open(path) as f:
        return parse_config(f.read(), path)


def apply_key(config, sp, key):
    """(set-points after pressing `key`, its action or None for an unbound key)."""
    action = config.keys.get(key)
    step = config.steps
    moved = {
        "bank_left": lambda: dataclasses.replace(sp, bank=sp.bank + step.bank),
        "bank_right": lambda: dataclasses.replace(sp, bank=sp.bank - step.bank),
        "climb": lambda: dataclasses.replace(sp, vertical_rate=sp.vertical_rate + step.vertical_rate),
        "descend": lambda: dataclasses.replace(sp, vertical_rate=sp.vertical_rate - step.vertical_rate),
        "faster": lambda: dataclasses.replace(sp, airspeed=sp.airspeed + step.airspeed),
        "slower": lambda: dataclasses.replace(sp, airspeed=sp.airspeed - step.airspeed),
        "wings_level": lambda: dataclasses.replace(sp, bank=0.0),
        "level_off": lambda: dataclasses.replace(sp, vertical_rate=0.0),
    }.get(action)
    return (config.limits.clamp(moved()) if moved else sp), action


def from_joystick(config, axes, current):
    """Set-points from a Joy message's axes (a sequence of floats); a
    set-point whose axis the message lacks (or reads NaN) keeps its value in
    `current`."""
    lim = config.limits

    def read(name):
        spec = config.axes.get(name)
        if spec is None or spec.index >= len(axes):
            return None
        v = float(axes[spec.index]) * spec.scale
        if not math.isfinite(v):
            return None
        v = min(max(v, -1.0), 1.0)
        return 0.0 if abs(v) < config.deadzone else v

    bank, climb, throttle = read("bank"), read("vertical_rate"), read("airspeed")
    middle, half = 0.5 * (lim.min_airspeed + lim.max_airspeed), 0.5 * (lim.max_airspeed - lim.min_airspeed)
    return lim.clamp(Setpoints(
        current.airspeed if throttle is None else middle + half * throttle,
        current.bank if bank is None else lim.max_bank * bank,
        current.vertical_rate if climb is None else lim.max_vertical_rate * climb))
