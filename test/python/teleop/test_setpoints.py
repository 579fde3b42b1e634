"""Teleop: the committed config, keys and joystick axes to set-points, bad config."""
import math

import pytest

from sorts import paths
from sorts.maps import primitives
from sorts.teleop import setpoints as sp_mod
from sorts.teleop.setpoints import FPM, KT, Setpoints


@pytest.fixture(scope="module")
def config():
    return sp_mod.load_config(paths.config_path("teleop.yaml"))


def test_the_committed_limits_are_the_primitive_envelope(config):
    # What the planners fly, a human flies: config/primitives.yaml's grid.
    lib = primitives.load_library()
    speeds = sorted({lib.spec(i).airspeed for i in range(lib.size)})
    banks = [abs(lib.spec(i).bank) for i in range(lib.size)]
    rates = [abs(lib.spec(i).vertical_rate) for i in range(lib.size)]
    assert config.limits.min_airspeed == pytest.approx(speeds[0], rel=1e-4)
    assert config.limits.max_airspeed == pytest.approx(speeds[-1], rel=1e-4)
    assert config.limits.max_bank == pytest.approx(max(banks), rel=1e-6)
    assert config.limits.max_vertical_rate == pytest.approx(max(rates), rel=1e-4)
    assert config.start == Setpoints(80 * KT, 0.0, 0.0)


def press(config, keys, sp=None):
    sp = sp or config.start
    for k in keys:
        sp, _ = sp_mod.apply_key(config, sp, k)
    return sp


def test_keys_move_one_setpoint_by_one_step(config):
    s = config.start
    assert press(config, "a").bank == pytest.approx(math.radians(5.0))    # left: positive bank
    assert press(config, "dd").bank == pytest.approx(-math.radians(10.0))
    assert press(config, "w").vertical_rate == pytest.approx(250 * FPM)
    assert press(config, "ss").vertical_rate == pytest.approx(-500 * FPM)
    assert press(config, "e").airspeed == pytest.approx(s.airspeed + 5 * KT)
    assert press(config, "q").airspeed == pytest.approx(s.airspeed - 5 * KT)
    moved = press(config, "aaw")
    assert press(config, "x", moved) == Setpoints(moved.airspeed, 0.0, moved.vertical_rate)
    assert press(config, "c", moved) == Setpoints(moved.airspeed, moved.bank, 0.0)
    # An unbound key changes nothing and says so.
    assert sp_mod.apply_key(config, moved, "z") == (moved, None)
    assert sp_mod.apply_key(config, moved, "\x1b")[1] == "quit"


def test_keys_stop_at_the_envelope(config):
    assert press(config, "a" * 20).bank == pytest.approx(math.radians(30.0))
    assert press(config, "s" * 20).vertical_rate == pytest.approx(-1000 * FPM)
    assert press(config, "e" * 20).airspeed == pytest.approx(120 * KT)
    assert press(config, "q" * 20).airspeed == pytest.approx(60 * KT)


def test_joystick_axes_span_the_envelope(config):
    cur = config.start
    # Default mapping: axis 0 bank, 1 rate of climb, 3 airspeed.
    full_left_climb_fast = sp_mod.from_joystick(config, [1.0, 1.0, 0.0, 1.0], cur)
    assert full_left_climb_fast == Setpoints(pytest.approx(120 * KT), pytest.approx(math.radians(30)),
                                             pytest.approx(1000 * FPM))
    right_descend_slow = sp_mod.from_joystick(config, [-0.5, -1.0, 0.0, -1.0], cur)
    assert right_descend_slow.bank == pytest.approx(-math.radians(15))
    assert right_descend_slow.vertical_rate == pytest.approx(-1000 * FPM)
    assert right_descend_slow.airspeed == pytest.approx(60 * KT)
    # A stick at rest (inside the deadzone) is wings level and level flight, mid speed.
    rest = sp_mod.from_joystick(config, [0.03, -0.02, 0.0, 0.0], cur)
    assert rest == Setpoints(pytest.approx(90 * KT), 0.0, 0.0)
    # Out of range is clamped; a missing or NaN axis keeps what was held.
    assert sp_mod.from_joystick(config, [3.0, 0.0, 0.0, 0.0], cur).bank == pytest.approx(math.radians(30))
    short = sp_mod.from_joystick(config, [0.5, 0.5], right_descend_slow)
    assert short.airspeed == right_descend_slow.airspeed
    nan = sp_mod.from_joystick(config, [float("nan"), 0.5, 0.0, 0.0], right_descend_slow)
    assert nan.bank == right_descend_slow.bank


def test_describe_in_pilots_units():
    line = Setpoints(80 * KT, -math.radians(15), 500 * FPM).describe()
    assert "80 kt" in line and "15 deg right" in line and "+500 ft/min" in line


def good_text():
    with open(paths.config_path("teleop.yaml")) as f:
        return f.read()


@pytest.mark.parametrize("old,new,message", [
    ("rate_hz: 5.0", "rate_hz: 0", "rate_hz must be positive"),
    ("airspeed_kt: [60.0, 120.0]", "airspeed_kt: [120.0, 60.0]", "airspeed_kt must be [slowest, fastest]"),
    ("      bank_left: a", "      bank_left: aa", "a key is one character"),
    ("      bank_right: d", "      bank_right: a", "bound to both"),
    ("      climb: w", "      jump: w", "unknown action 'jump'"),
    ("      bank: {index: 0, scale: 1.0}", "      bank: {index: -1, scale: 1.0}", "index must be an integer >= 0"),
    ("    deadzone: 0.05", "    deadzone: 1.5", "deadzone must be in [0, 1)"),
    ("    airspeed_kt: 80.0", "    airspeed_kt: 200.0", "start: set-points outside the limits"),
    ("teleop:", "tele:", "missing section teleop"),
])
def test_bad_config_names_the_key(old, new, message):
    text = good_text()
    assert old in text
    with pytest.raises(sp_mod.ConfigError, match="mine.yaml.*" + message.replace("[", r"\[").replace("(", r"\(")
                       .replace(")", r"\)")):
        sp_mod.parse_config(text.replace(old, new, 1), "mine.yaml")
