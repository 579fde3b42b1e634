"""Named pilot profiles for the reactive pilot model (config/pilot_profiles.yaml).

A profile says how a pilot reacts to traffic: how late it sees it, the
spacing it wants behind the aircraft ahead, when it flies a 360 or goes
around, and how often it acts on a spacing or right-of-way encounter. A
malformed file is refused with a message that names the file, the profile
and the key.
"""

import dataclasses
import math

import yaml

from sorts.paths import config_path


@dataclasses.dataclass(frozen=True)
class PilotProfile:
    name: str
    reaction_time_s: float
    preferred_spacing_m: float
    orbit_spacing_m: float
    max_extension_m: float
    go_around_spacing_m: float
    short_final_m: float
    conflict_distance_m: float
    lookahead_s: float
    compliance: float


KEYS = tuple(f.name for f in dataclasses.fields(PilotProfile) if f.name != "name")
# (lowest, highest) accepted value of each key.
RANGES = {"reaction_time_s": (0.0, 30.0), "compliance": (0.0, 1.0), "lookahead_s": (1.0, 300.0)}
DEFAULT_PROFILE = "average"


def default_path():
    return config_path("pilot_profiles.yaml")


def parse(doc, source="<dict>"):
    """{name: PilotProfile} from a loaded YAML document."""
    if not isinstance(doc, dict) or not isinstance(doc.get("profiles"), dict) or not doc["profiles"]:
        raise ValueError("%s: expected a map with a non-empty 'profiles' map" % source)
    unknown_top = sorted(set(doc) - {"profiles"})
    if unknown_top:
        raise ValueError("%s: unknown top-level keys %s" % (source, unknown_top))
    out = {}
    for name, values in doc["profiles"].items():
        where = "%s: profile %r" % (source, name)
        if not isinstance(values, dict):
            raise ValueError("%s: expected a map of %s" % (where, ", ".join(KEYS)))
        missing = [k for k in KEYS if k not in values]
        unknown = sorted(set(values) - set(KEYS))
        if missing or unknown:
            raise ValueError("%s: %s" % (where, "; ".join(
                (["missing %s" % ", ".join(missing)] if missing else []) +
                (["unknown %s" % ", ".join(unknown)] if unknown else []))))
        numbers = {}
        for key in KEYS:
            value = values[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError("%s: %s must be a number, not %r" % (where, key, value))
            lo, hi = RANGES.get(key, (1.0, 20000.0))
            if not lo <= value <= hi:
                raise ValueError("%s: %s = %g is outside [%g, %g]" % (where, key, value, lo, hi))
            numbers[key] = float(value)
        if numbers["orbit_spacing_m"] > numbers["preferred_spacing_m"]:
            raise ValueError("%s: orbit_spacing_m (%g) must not exceed preferred_spacing_m (%g)"
                             % (where, numbers["orbit_spacing_m"], numbers["preferred_spacing_m"]))
        out[str(name)] = PilotProfile(name=str(name), **numbers)
    return out


def load(path=None):
    """Every profile of a profiles YAML (default config/pilot_profiles.yaml)."""
    path = path or default_path()
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise ValueError("cannot read pilot profiles %s: %s" % (path, e)) from None
    except yaml.YAMLError as e:
        raise ValueError("%s: not valid YAML: %s" % (path, e)) from None
    return parse(doc, path)


def get(name, path=None):
    """One named profile; an unknown name is an error listing the known ones."""
    profiles = load(path)
    if name not in profiles:
        raise ValueError("unknown pilot profile %r (%s has %s)" % (name, path or default_path(), sorted(profiles)))
    return profiles[name]
