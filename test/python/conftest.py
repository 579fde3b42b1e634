"""Shared fixtures: the package's models, and the shared reference data when present."""
import os

import pytest

from sorts.maps import airport, primitives
from sorts.paths import reference_dir

# Test the checkout this file belongs to (its config/ and the ../shared beside it),
# whichever copy of the package is imported.
os.environ.setdefault("SORTS_SHARE_DIR", os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..")))


@pytest.fixture(scope="session")
def library():
    return primitives.load_library()


@pytest.fixture(scope="session")
def kbtp():
    return airport.load()


@pytest.fixture(scope="session")
def reference_primitives():
    ref = reference_dir()
    files = ref and (os.path.join(ref, "primitives", "traj_lib_0SI.txt"),
                     os.path.join(ref, "primitives", "traj_index_0SI.txt"))
    if not files or not all(os.path.isfile(f) for f in files):
        pytest.skip("shared reference primitives not found (../shared/reference or $SORTS_REFERENCE_DIR)")
    return files
