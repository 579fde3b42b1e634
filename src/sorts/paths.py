"""Where the package's shared files live, in the source tree or installed."""

import os

_HERE = os.path.dirname(os.path.abspath(__file__))


def share_dir():
    """The package's share folder: config/, launch/, rviz/ live under it.

    Found as (1) $SORTS_SHARE_DIR, (2) the source tree this module sits in
    (src/sorts/..), (3) the install prefix (lib/python3/dist-packages/sorts ->
    share/sorts).
    """
    candidates = []
    if os.environ.get("SORTS_SHARE_DIR"):
        candidates.append(os.environ["SORTS_SHARE_DIR"])
    candidates.append(os.path.normpath(os.path.join(_HERE, "..", "..")))
    candidates.append(os.path.normpath(os.path.join(_HERE, "..", "..", "..", "..", "share", "sorts")))
    for path in candidates:
        if os.path.isfile(os.path.join(path, "config", "airport.yaml")):
            return path
    raise FileNotFoundError(
        "cannot find the sorts share folder (config/airport.yaml); tried: " + ", ".join(candidates)
        + ". Set SORTS_SHARE_DIR to the package folder.")


def config_path(name):
    """Path of a file in the package's config/ folder, e.g. config_path('airport.yaml')."""
    return os.path.join(share_dir(), "config", name)


def reference_dir():
    """The shared reference data (validation only); None when absent.

    $SORTS_REFERENCE_DIR, else ../shared/reference beside the source checkout
    (found through share_dir(), which the `sorts` command points at the checkout).
    """
    path = os.environ.get("SORTS_REFERENCE_DIR")
    if not path:
        try:
            path = os.path.join(share_dir(), "..", "shared", "reference")
        except FileNotFoundError:
            return None
    return os.path.normpath(path) if os.path.isdir(path) else None
