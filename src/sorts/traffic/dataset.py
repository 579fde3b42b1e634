"""A generated data set on disk.

Layout of ``DIR``:

    DIR/train/scene_000000.txt ...   TrajAir scene files, one folder per split
    DIR/val/...  DIR/test/...
    DIR/manifest.json                seed, configuration, counts, and per scene:
                                     split, wind, runway, "close" flag, and per
                                     aircraft its labels (id, kind, runway,
                                     entry/exit direction, route, maneuvers, frames)

Scenes are generated in parallel worker processes; each depends only on the
master seed and its index, so the result does not depend on the number of
workers.
"""

import concurrent.futures
import json
import os

from sorts import _core
from sorts.paths import config_path
from sorts.traffic import trajair
from sorts.traffic.generator import SPLITS, GeneratorConfig, generate_scene

MANIFEST = "manifest.json"
_worker_state = {}


def _old_scene_files(out):
    return [os.path.join(out, split, name) for split in SPLITS if os.path.isdir(os.path.join(out, split))
            for name in os.listdir(os.path.join(out, split)) if name.startswith("scene_") and name.endswith(".txt")]


def _prepare_folder(out, overwrite):
    """Create the output folders; a clear error when that is impossible, or
    when they already hold a data set (unless ``overwrite``: then its scene
    files go, so that no stale scene outlives the new manifest)."""
    old = _old_scene_files(out) if os.path.isdir(out) else []
    if old or os.path.isfile(os.path.join(out, MANIFEST)):
        if not overwrite:
            raise FileExistsError("%s already holds a generated data set (%d scene files); choose another"
                                  " folder or pass --overwrite" % (out, len(old)))
        for path in old:
            os.remove(path)
    try:
        for split in SPLITS:
            os.makedirs(os.path.join(out, split), exist_ok=True)
        probe = os.path.join(out, ".write_test")
        with open(probe, "w"):
            pass
        os.remove(probe)
    except OSError as e:
        raise OSError("cannot write to output folder %s: %s" % (out, e.strerror or e)) from None


def _load_airport(path):
    # The airport model straight from the core: traffic sits below sorts.maps
    # (whose reference paths and cost map are built from traffic), so it does
    # not import sorts.maps.airport.
    return _core.load_airport(path or config_path("airport.yaml"))


def _init_worker(config, seed, out, airport_path):
    _worker_state.update(config=config, seed=seed, out=out, airport=_load_airport(airport_path))


def _make_scene(index):
    """Generate and write one scene; its labels (for the manifest)."""
    s = _worker_state
    gen = generate_scene(s["airport"], s["config"], s["seed"], index)
    path = os.path.join(s["out"], gen.split, gen.name + ".txt")
    trajair.write_scene(gen.scene(), path)
    labels = gen.labels()
    labels["file"] = os.path.join(gen.split, gen.name + ".txt")
    return labels


def generate_dataset(out, scenes, seed, config=None, workers=1, progress=False, airport_path=None,
                     overwrite=False):
    """Write ``scenes`` scenes and the manifest under ``out``; the manifest dict."""
    config = config or GeneratorConfig()
    config.validate()
    if scenes < 1:
        raise ValueError("number of scenes must be at least 1, got %d" % scenes)
    if seed < 0:
        raise ValueError("seed must be a non-negative integer, got %d" % seed)
    _prepare_folder(out, overwrite)
    indices = range(scenes)
    if workers <= 1:
        _init_worker(config, seed, out, airport_path)
        results = map(_make_scene, indices)
        pool = None
    else:
        pool = concurrent.futures.ProcessPoolExecutor(workers, initializer=_init_worker,
                                                      initargs=(config, seed, out, airport_path))
        results = pool.map(_make_scene, indices, chunksize=max(1, min(32, scenes // (4 * workers))))
    if progress:
        from tqdm import tqdm
        results = tqdm(results, total=scenes, unit="scene", desc="generating")
    try:
        labels = list(results)
    finally:
        if pool is not None:
            pool.shutdown()
    manifest = build_manifest(labels, seed, config)
    with open(os.path.join(out, MANIFEST), "w") as f:
        json.dump(manifest, f, indent=1)
    return manifest


def build_manifest(scene_labels, seed, config):
    tracks = [a for s in scene_labels for a in s["aircraft"]]
    counts = {"scenes": len(scene_labels), "tracks": len(tracks),
              "arrivals": sum(a["kind"] == "arrival" for a in tracks),
              "departures": sum(a["kind"] == "departure" for a in tracks),
              "close_scenes": sum(s["close"] for s in scene_labels),
              "dropped_aircraft": sum(s["dropped_aircraft"] for s in scene_labels),
              "by_split": {sp: sum(s["split"] == sp for s in scene_labels) for sp in SPLITS},
              "by_runway": {}, "by_route": {}, "maneuvers": {}}
    for a in tracks:
        counts["by_runway"][a["runway"]] = counts["by_runway"].get(a["runway"], 0) + 1
        counts["by_route"][a["route"]] = counts["by_route"].get(a["route"], 0) + 1
        for m in a["maneuvers"]:
            counts["maneuvers"][m] = counts["maneuvers"].get(m, 0) + 1
    return {"format": "TrajAir text (frame id x_km y_km z_km wind_x wind_y), 1 Hz",
            "generator": "sorts.traffic.generator", "seed": seed, "config": config.as_dict(),
            "counts": counts, "scenes": scene_labels}


def load_manifest(folder):
    path = os.path.join(folder, MANIFEST)
    if not os.path.isfile(path):
        raise FileNotFoundError("%s: no %s (is this a folder written by `sorts data generate`?)" % (folder, MANIFEST))
    with open(path) as f:
        return json.load(f)
