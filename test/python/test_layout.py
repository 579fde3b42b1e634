"""The package's layout is its architecture: one subpackage per part, and
imports that point down the layers only (see sorts/__init__.py)."""

import ast
import os
import re
import subprocess

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
PACKAGE = os.path.join(ROOT, "src", "sorts")

# What each part may import besides itself. The face (_core, paths) and the
# generated ROS interfaces (msg, srv) are open to all parts.
FACE = {"sorts", "sorts._core", "sorts.paths", "sorts.msg", "sorts.srv"}
ALLOWED = {
    "traffic": set(),
    "teleop": {"sim"},
    "pilot": {"traffic", "maps"},
    "study": {"experiments", "viz", "sim", "pilot", "maps", "traffic"},
    "maps": {"traffic"},
    "sim": {"maps", "traffic"},
    "intent": {"maps", "traffic"},
    "viz": {"sim", "maps", "traffic"},
    "experiments": {"viz", "sim", "intent", "maps", "traffic", "pilot"},
    "commands": {"experiments", "viz", "sim", "intent", "maps", "traffic", "pilot", "study"},
}
FACE_MODULES = {"__init__.py", "cli.py", "paths.py"}


def _modules():
    for folder, _, names in os.walk(PACKAGE):
        for name in sorted(names):
            if name.endswith(".py"):
                yield os.path.relpath(os.path.join(folder, name), PACKAGE)


def _imports(path):
    """Every sorts module a file imports, lazy imports inside functions too."""
    with open(os.path.join(PACKAGE, path)) as f:
        tree = ast.parse(f.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "sorts":
                    yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.split(".")[0] != "sorts":
                continue
            if node.module == "sorts":  # from sorts import traffic -> the part itself
                for alias in node.names:
                    yield node.lineno, "sorts." + alias.name
            else:
                yield node.lineno, node.module


def _part(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


def test_no_flat_modules_outside_the_package_face():
    flat = [m for m in _modules() if os.sep not in m and m not in FACE_MODULES]
    assert flat == [], "modules outside a subpackage: %s" % flat


def test_every_subpackage_is_a_part_with_a_docstring_and_is_installed():
    with open(os.path.join(ROOT, "setup.py")) as f:
        installed = set(re.findall(r'"(sorts(?:\.[a-z_]+)?)"', f.read()))
    folders = sorted(d for d in os.listdir(PACKAGE)
                     if os.path.isdir(os.path.join(PACKAGE, d)) and not d.startswith("__"))
    assert set(folders) == set(ALLOWED), "parts on disk %s, in this test %s" % (folders, sorted(ALLOWED))
    for d in folders:
        init = os.path.join(PACKAGE, d, "__init__.py")
        assert os.path.isfile(init), "%s has no __init__.py" % d
        with open(init) as f:
            doc = ast.get_docstring(ast.parse(f.read()))
        assert doc and "Imports:" in doc, "sorts.%s/__init__.py must say what the part may import" % d
        assert "sorts." + d in installed, "setup.py does not install sorts.%s" % d


@pytest.mark.parametrize("path", sorted(m for m in _modules() if os.sep in m))
def test_imports_point_down_the_layers(path):
    own = path.split(os.sep)[0]
    bad = []
    for line, module in _imports(path):
        if module in FACE or module.startswith(("sorts.msg.", "sorts.srv.")):
            continue
        part = _part(module)
        if part != own and part not in ALLOWED[own]:
            bad.append("line %d: %s" % (line, module))
    assert bad == [], "sorts.%s may import only %s; %s imports %s" % (
        own, sorted(ALLOWED[own]) or "the package face", path, bad)


def test_the_package_face_imports_only_commands():
    for name in FACE_MODULES:
        for line, module in _imports(name):
            assert module in FACE or _part(module) == "commands", "%s:%d imports %s" % (name, line, module)


# ---- C++: the planner core includes no ROS header ----------------------------

ARGS_FILE = os.path.join(ROOT, "build", "sorts", "check_ros_free_args.cmake")
CHECK = os.path.join(ROOT, "cmake", "check_ros_free.cmake")


def _check_ros_free(files):
    assert os.path.isfile(ARGS_FILE), "%s is written by the CMake configure step: run `make build`" % ARGS_FILE
    return subprocess.run(["cmake", "-DARGS_FILE=" + ARGS_FILE, "-DFILES=" + ";".join(files), "-P", CHECK],
                          capture_output=True, text=True)


def test_the_core_check_passes_on_the_core_and_fails_on_a_ros_include(tmp_path):
    core = sorted(os.path.join(ROOT, "src", "core", n) for n in os.listdir(os.path.join(ROOT, "src", "core")))
    run = _check_ros_free(core)
    assert run.returncode == 0, run.stdout + run.stderr
    # A core header that (indirectly) pulls in roscpp or a generated message must fail the build.
    for include in ('<ros/ros.h>', '"sorts/Traffic.h"', '<std_msgs/Header.h>'):
        bad = tmp_path / "uses_ros.cpp"
        bad.write_text('#include "sorts/units.h"\n#include %s\n' % include)
        run = _check_ros_free([str(bad)])
        assert run.returncode != 0 and "must not include ROS headers" in run.stderr, (include, run.stderr)
