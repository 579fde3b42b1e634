"""Shared by the screenshot rostest nodes: read a PNG as RGB pixels, and find
rviz's 3D view in a screenshot (the box of its background colour)."""
import subprocess

import numpy as np


def read_rgb(path):
    """(height, width, 3) int array of a PNG's pixels (ImageMagick)."""
    size = subprocess.run(["identify", "-format", "%w %h", path], capture_output=True, text=True, check=True)
    w, h = (int(v) for v in size.stdout.split())
    raw = subprocess.run(["convert", path, "-depth", "8", "rgb:-"], capture_output=True, check=True).stdout
    return np.frombuffer(raw, dtype=np.uint8).reshape(h, w, 3).astype(int)


def view_box(img, background=(20, 24, 32)):
    """(x0, x1, y0, y1) of the 3D view: the bounding box of the rows and
    columns with over 100 pixels of rviz's background colour (the panels and
    their icons around it do not count); None when there is none."""
    bg = np.all(img == background, axis=2)
    cols, rows = np.flatnonzero(bg.sum(axis=0) > 100), np.flatnonzero(bg.sum(axis=1) > 100)
    if len(cols) <= 300 or len(rows) <= 300:
        return None
    return cols[0], cols[-1], rows[0], rows[-1]
