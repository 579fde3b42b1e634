"""A gamepad through evdev as Joy values (the `joy` package's convention:
left and up positive, axes and buttons in code order), fed synthetic events."""
import pytest
from evdev import AbsInfo, InputEvent, ecodes

from sorts.teleop.gamepad import GamepadState

STICK = AbsInfo(value=0, min=-32768, max=32767, fuzz=16, flat=128, resolution=0)
TRIGGER = AbsInfo(value=0, min=0, max=255, fuzz=0, flat=0, resolution=0)


def pad():
    # Deliberately out of order: the state sorts by code.
    return GamepadState({ecodes.ABS_RZ: TRIGGER, ecodes.ABS_X: STICK, ecodes.ABS_Y: STICK,
                         ecodes.ABS_RX: STICK, ecodes.ABS_MISC: AbsInfo(0, 0, 0, 0, 0, 0)},
                        [ecodes.BTN_SOUTH, ecodes.KEY_A, ecodes.BTN_EAST])


def ev(kind, code, value):
    return InputEvent(0, 0, kind, code, value)


def test_axes_and_buttons_in_code_order():
    s = pad()
    assert s.axis_codes == [ecodes.ABS_X, ecodes.ABS_Y, ecodes.ABS_RX, ecodes.ABS_RZ]  # a fixed axis is left out
    assert s.button_codes == [ecodes.BTN_SOUTH, ecodes.BTN_EAST]                       # a keyboard key is not a button
    assert s.axes == [0.0] * 4 and s.buttons == [0, 0]


def test_left_and_up_are_positive_and_an_update_ends_at_syn_report():
    s = pad()
    assert not s.apply(ev(ecodes.EV_ABS, ecodes.ABS_X, -32768))   # stick full left
    assert not s.apply(ev(ecodes.EV_ABS, ecodes.ABS_Y, 32767))    # and full down
    assert not s.apply(ev(ecodes.EV_ABS, ecodes.ABS_RZ, 255))     # trigger pressed
    assert not s.apply(ev(ecodes.EV_KEY, ecodes.BTN_EAST, 1))
    assert s.apply(ev(ecodes.EV_SYN, ecodes.SYN_REPORT, 0))
    assert s.axes[0] == pytest.approx(1.0)
    assert s.axes[1] == pytest.approx(-1.0)
    assert s.axes[2] == 0.0
    assert s.axes[3] == pytest.approx(-1.0)
    assert s.buttons == [0, 1]
    s.apply(ev(ecodes.EV_ABS, ecodes.ABS_X, 0))
    assert s.axes[0] == pytest.approx(0.0, abs=1e-4)              # centred
    s.apply(ev(ecodes.EV_KEY, ecodes.BTN_EAST, 0))
    assert s.buttons == [0, 0]


def test_unknown_codes_and_out_of_range_values():
    s = pad()
    s.apply(ev(ecodes.EV_ABS, ecodes.ABS_HAT0X, 1))   # not an axis of this device: ignored
    s.apply(ev(ecodes.EV_KEY, ecodes.KEY_A, 1))       # a key, not a button: ignored
    assert s.axes == [0.0] * 4 and s.buttons == [0, 0]
    s.apply(ev(ecodes.EV_ABS, ecodes.ABS_RZ, 400))    # past its maximum: clamped
    assert s.axes[3] == -1.0
