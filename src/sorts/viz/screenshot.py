"""Headless rviz screenshots: start Xvfb, start rviz on it with the SoRTS
layout, wait for the scene, save a PNG (xwd | convert), stop both.

Needs a running ROS master with the markers being published (the airport
markers are latched; traffic markers are latched too). Debian packages:
rviz, xvfb, x11-apps (xwd, xwininfo), imagemagick (convert), Mesa."""

import os
import shutil
import subprocess
import tempfile
import time

from sorts.paths import share_dir


def _free_display():
    for n in range(90, 200):
        if not os.path.exists("/tmp/.X11-unix/X%d" % n) and not os.path.exists("/tmp/.X%d-lock" % n):
            return ":%d" % n
    raise RuntimeError("no free X display between :90 and :199")


def _wait(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.2)
    raise RuntimeError("timed out after %.0f s waiting for %s" % (timeout, what))


def capture(out_png, config=None, settle=6.0, timeout=60.0, width=1200, height=900):
    """Render the rviz layout `config` (default rviz/sorts.rviz) headless into out_png."""
    for tool in ("Xvfb", "rviz", "xwd", "xwininfo", "convert"):
        if shutil.which(tool) is None:
            raise RuntimeError("%s not found: install Debian's rviz xvfb x11-apps imagemagick" % tool)
    config = config or os.path.join(share_dir(), "rviz", "sorts.rviz")
    display = _free_display()
    env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE="1", QT_X11_NO_MITSHM="1")
    logs = tempfile.TemporaryDirectory(prefix="sorts-screenshot-")
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "%dx%dx24" % (width, height), "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=open(os.path.join(logs.name, "xvfb.log"), "w"))
    rviz = None
    try:
        _wait(lambda: os.path.exists("/tmp/.X11-unix/X%s" % display[1:]), 15.0, "Xvfb on %s" % display)
        rviz = subprocess.Popen(["rviz", "-d", config], env=env, stdout=subprocess.DEVNULL,
                                stderr=open(os.path.join(logs.name, "rviz.log"), "w"))

        def window_up():
            if rviz.poll() is not None:
                raise RuntimeError("rviz exited (%d): %s" % (rviz.returncode,
                                                             open(os.path.join(logs.name, "rviz.log")).read()[-2000:]))
            tree = subprocess.run(["xwininfo", "-root", "-tree"], env=env, capture_output=True, text=True).stdout
            return "RViz" in tree or "rviz" in tree
        _wait(window_up, timeout, "the rviz window")
        time.sleep(settle)  # markers arrive and the first frames render
        dump = subprocess.run(["xwd", "-root", "-silent"], env=env, capture_output=True, check=True).stdout
        subprocess.run(["convert", "xwd:-", out_png], input=dump, check=True)
        return out_png
    finally:
        for proc in (rviz, xvfb):
            if proc is not None and proc.poll() is None:
                proc.terminate()
                try:
                    proc.wait(10)
                except subprocess.TimeoutExpired:
                    proc.kill()
        logs.cleanup()
