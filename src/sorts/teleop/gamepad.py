"""A gamepad or joystick read through Linux evdev (the `evdev` package),
as sensor_msgs/Joy values the way the ROS `joy` package reports them:
axes in [-1, 1] with left and up positive (the device's absolute axes in
code order: X, Y, Z, RX, RY, RZ, throttle, ...), buttons 0 / 1 (its joystick
and gamepad buttons in code order). ``GamepadState`` is pure (it is fed
evdev events); ``open_gamepad`` finds and opens a device."""

from evdev import ecodes

# Joystick and gamepad buttons (BTN_JOYSTICK .. BTN_THUMBR, and the trigger
# happy range); keyboard keys on the same device are not buttons of a Joy.
_BUTTONS = set(range(ecodes.BTN_JOYSTICK, ecodes.BTN_DIGI)) | set(
    range(ecodes.BTN_TRIGGER_HAPPY, ecodes.BTN_TRIGGER_HAPPY40 + 1))


class GamepadState:
    """Axes and buttons of one device, from its capabilities: `absinfo`
    {ABS_* code: AbsInfo (min, max)} and `buttons` (EV_KEY codes)."""

    def __init__(self, absinfo, buttons):
        self.axis_codes = sorted(c for c, info in absinfo.items() if info.max > info.min)
        self.info = {c: absinfo[c] for c in self.axis_codes}
        self.button_codes = sorted(c for c in buttons if c in _BUTTONS)
        self.axes = [0.0] * len(self.axis_codes)
        self.buttons = [0] * len(self.button_codes)
        self._axis_index = {c: i for i, c in enumerate(self.axis_codes)}
        self._button_index = {c: i for i, c in enumerate(self.button_codes)}

    def normalised(self, code, value):
        """A raw value of axis `code` in [-1, 1]: its minimum (left, up) +1,
        its maximum -1, the middle 0 (as the `joy` package)."""
        info = self.info[code]
        v = 1.0 - 2.0 * (value - info.min) / float(info.max - info.min)
        return min(max(v, -1.0), 1.0)

    def apply(self, event):
        """Feed one evdev InputEvent; True at a SYN_REPORT (a complete
        update: publish a Joy), else False."""
        if event.type == ecodes.EV_ABS and event.code in self._axis_index:
            self.axes[self._axis_index[event.code]] = self.normalised(event.code, event.value)
        elif event.type == ecodes.EV_KEY and event.code in self._button_index:
            self.buttons[self._button_index[event.code]] = 1 if event.value else 0
        return event.type == ecodes.EV_SYN and event.code == ecodes.SYN_REPORT


def state_for(device):
    """The GamepadState of an opened evdev InputDevice."""
    caps = device.capabilities(absinfo=True)
    absinfo = dict(caps.get(ecodes.EV_ABS, []))
    return GamepadState(absinfo, caps.get(ecodes.EV_KEY, []))


def open_gamepad(path=""):
    """(InputDevice, GamepadState) for `path`, or for the first device with
    X and Y axes. Raises RuntimeError with what to do when there is none or
    it cannot be read."""
    import evdev

    if path:
        try:
            device = evdev.InputDevice(path)
        except PermissionError:
            raise RuntimeError("cannot read %s: permission denied (add yourself to the `input` group)" % path) from None
        except OSError as e:
            raise RuntimeError("cannot open %s: %s" % (path, e.strerror or e)) from None
        return device, state_for(device)
    seen = []
    for p in evdev.list_devices():
        try:
            device = evdev.InputDevice(p)
        except OSError:
            continue
        caps = dict(device.capabilities(absinfo=True).get(ecodes.EV_ABS, []))
        if ecodes.ABS_X in caps and ecodes.ABS_Y in caps:
            return device, state_for(device)
        seen.append("%s (%s)" % (p, device.name))
        device.close()
    raise RuntimeError("no gamepad or joystick found (devices with X and Y axes under /dev/input; readable: %s); "
                       "plug one in, or give ~device:=/dev/input/eventN" % (", ".join(seen) or "none"))
