"""The ``sorts`` command line (installed as .venv/bin/sorts by ``make setup``).

    sorts primitives export FILE [--index FILE] [--config YAML]
    sorts primitives compare [--reference DIR] [--json]
    sorts airport plot --out PNG
    sorts sim bench [--aircraft N ...] [--json]
    sorts screenshot --out PNG [--config RVIZ] [--settle S]
    sorts replay LOG [--out PNG | --rviz [--speed X]]
    sorts experiments run --out DIR [--planners ...] [--agents ...] [--episodes N] [--workers K] [--shard i/n]
    sorts experiments merge DIR... --out DIR
    sorts report DIR... [--out FILE.md]
    sorts refpaths build --tracks DIR --out FILE [--plot PNG]
    sorts refpaths show --paths FILE --out PNG
    sorts costmap build --tracks DIR --out FILE
    sorts costmap show --map FILE --out DIR
    sorts demo [--out DIR]
    sorts data generate --out DIR --scenes N --seed S [--aircraft-per-scene MIN-MAX] [--close-fraction F] ...
    sorts data compare-real --generated DIR [--real DIR] [--json]
    sorts data plot --scene FILE --out PNG
    sorts intent train [--config YAML] [--out DIR] [--export PT] [--restart]
    sorts intent eval --tracks DIR [--checkpoint PT] [--predictor NAME] [--json]
    sorts intent bench [--batch B ...] [--aircraft A ...]
"""

import argparse
import json
import os
import sys


def _output_file(path):
    """argparse type of a file the command writes: its folder is created."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as e:
        raise argparse.ArgumentTypeError("cannot create %s: %s" % (folder, e.strerror))
    return path


def _cmd_primitives_export(args):
    from sorts import primitives

    library = primitives.load_library(args.config)
    primitives.write_library_text(library, args.file, args.index)
    print("wrote %d primitives x %d samples to %s%s" % (
        library.size, library.samples, args.file, (" and index " + args.index) if args.index else ""))
    return 0


def _reference_files(reference):
    from sorts.paths import reference_dir

    ref = reference or reference_dir()
    if not ref:
        return None
    lib = os.path.join(ref, "primitives", "traj_lib_0SI.txt")
    index = os.path.join(ref, "primitives", "traj_index_0SI.txt")
    return (lib, index) if os.path.isfile(lib) and os.path.isfile(index) else None


def _cmd_primitives_compare(args):
    from sorts import primitives

    files = _reference_files(args.reference)
    if files is None:
        print("sorts: no reference library found (give --reference DIR holding primitives/)", file=sys.stderr)
        return 2
    result = primitives.compare(primitives.load_library(args.config), *files)
    if args.json:
        print(json.dumps(result))
    else:
        print("compared %(primitives)d primitives x %(samples)d samples: largest difference %(max_difference_m).3f m,"
              " mean %(mean_difference_m).3f m" % result)
    return 0


def _cmd_airport_plot(args):
    from sorts import airport, plots, primitives

    plots.plot_airport(airport.load(args.config), primitives.load_library(), args.out)
    print("wrote", args.out)
    return 0


def _cmd_demo(args):
    """The package's main job with defaults, in a few minutes: a short
    self-play experiment (2 aircraft, a few episodes of SoRTS and of the
    baseline, headless, lockstep), its table and plots; plus the primitive
    library checked against the published one and the airport model drawn."""
    from sorts import airport, experiments, plots, primitives, report

    os.makedirs(args.out, exist_ok=True)
    library = primitives.load_library()
    files = _reference_files(None)
    if files:
        result = primitives.compare(library, *files)
        print("[demo] primitive library: %d primitives; against the paper's library: largest difference %.3f m"
              % (library.size, result["max_difference_m"]))
    plots.plot_airport(airport.load(), library, os.path.join(args.out, "airport.png"))

    sweep = os.path.join(args.out, "self_play")
    todo = experiments.jobs(["sorts", "baseline"], [2], args.episodes, args.episodes)
    print("[demo] self-play: %d episodes with 2 aircraft for each of sorts and baseline (logs: %s/*/chunk_*/roslaunch.log)"
          % (args.episodes, sweep), flush=True)
    codes = experiments.run(todo, sweep, seed=args.seed, workers=2)
    merged = experiments.merge([sweep], os.path.join(sweep, "merged"))
    if not merged:
        print("sorts: the self-play runs wrote no results (see the roslaunch.log files)", file=sys.stderr)
        return 1
    text, png = report.write(merged, os.path.join(args.out, "report.md"))
    print(text)
    print("[demo] table %s, bar chart %s, episode plots %s/merged/*/episodes/ep_*.png"
          % (os.path.join(args.out, "report.md"), png, sweep))
    return 0 if all(code == 0 for code in codes.values()) else 1


def _cmd_sim_bench(args):
    from sorts import sim_bench

    result = sim_bench.bench(tuple(args.aircraft), args.seconds)
    if args.json:
        print(json.dumps(result))
    else:
        for r in result["results"]:
            print("%(aircraft)3d aircraft: %(real_time_factor)7.1f x real time (%(sim_seconds).0f sim s in "
                  "%(wall_seconds).2f s, %(step_hz).0f Hz steps)" % r)
    return 0


def _cmd_screenshot(args):
    from sorts import screenshot

    screenshot.capture(args.out, config=args.config, settle=args.settle)
    print("wrote", args.out)
    return 0


# ---- data: the traffic generator (sorts data generate | compare-real | plot) ----

def _range_arg(text):
    """MIN-MAX (or a single number) for argparse."""
    parts = text.split("-")
    try:
        lo, hi = (int(parts[0]), int(parts[-1])) if len(parts) in (1, 2) else (None, None)
    except ValueError:
        lo = hi = None
    if lo is None or lo > hi or lo < 1:
        raise argparse.ArgumentTypeError("expected MIN-MAX with 1 <= MIN <= MAX, e.g. 2-5, got %r" % text)
    return lo, hi


def _fraction_arg(text):
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError("expected a fraction in [0, 1], got %r" % text)
    return value


def _positive_int_arg(text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError("expected a positive integer, got %r" % text)
    return value


def _non_negative_int_arg(text):
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError("expected a non-negative integer, got %r" % text)
    return value


def _cmd_data_generate(args):
    import time

    from sorts import traffic_dataset
    from sorts.traffic_generator import GeneratorConfig

    config = GeneratorConfig(aircraft_per_scene=args.aircraft_per_scene, close_fraction=args.close_fraction,
                             arrival_fraction=args.arrival_fraction, go_around_fraction=args.go_around_fraction)
    start = time.time()
    manifest = traffic_dataset.generate_dataset(args.out, args.scenes, args.seed, config, workers=args.workers,
                                                progress=not args.quiet, overwrite=args.overwrite)
    c = manifest["counts"]
    minutes = max(time.time() - start, 1e-6) / 60.0
    print("wrote %d scenes (%s) with %d tracks (%d arrivals, %d departures; runway %s) to %s in %.1f s"
          " (%.0f tracks/min); manifest %s" % (
              c["scenes"], ", ".join("%s %d" % kv for kv in c["by_split"].items()), c["tracks"], c["arrivals"],
              c["departures"], ", ".join("%s: %d" % kv for kv in sorted(c["by_runway"].items())), args.out,
              minutes * 60.0, c["tracks"] / minutes, os.path.join(args.out, traffic_dataset.MANIFEST)))
    return 0


def _cmd_data_compare_real(args):
    from sorts import traffic_compare
    from sorts.paths import reference_dir

    real = args.real or (reference_dir() and os.path.join(reference_dir(), "trajair_paths"))
    if not real or not os.path.isdir(real):
        print("sorts: no real tracks found (give --real DIR holding arrival_from_<DIR>_to_<RWY>.csv)",
              file=sys.stderr)
        return 2
    result = traffic_compare.compare(args.generated, real)
    print(json.dumps(result) if args.json else traffic_compare.format_table(result))
    return 0


def _cmd_data_plot(args):
    from sorts import airport, plots, trajair

    scene = trajair.read_scene(args.scene)
    plots.plot_scene(airport.load(), scene, args.out)
    print("wrote", args.out)
    return 0


# ---- Reference paths and cost map (traffic-data issue: maps) ------------------------


def _print_groups(groups):
    labels = sorted(groups.labels.items(), key=lambda kv: tuple(str(v) for v in kv[0]))
    print("labelled %d tracks: %s" % (sum(groups.labels.values()), ", ".join(
        "%s %s %s: %d" % (k[0], k[1] or "-", k[2] or "-", n) for k, n in labels)))


def _cmd_refpaths_build(args):
    from sorts import airport, reference_paths, trajair

    model = airport.load(args.config)
    report = trajair.ReadReport()
    paths, groups = reference_paths.build_from_folder(model, args.tracks, report=report, step=args.step)
    print("read", report.summary())
    _print_groups(groups)
    if not paths:
        print("sorts: no arrival or departure tracks with a direction in %s" % args.tracks, file=sys.stderr)
        return 1
    reference_paths.write_csv(paths, args.out, model, source=args.tracks)
    reference_paths.load(args.out, model)  # what we wrote must load in C++
    missing = [(k, r.name, d.name) for k in reference_paths.KINDS for r in model.runways
               for d in model.entry_directions
               if (k, r.name, d.name) not in paths]
    print("wrote %d reference paths to %s%s" % (len(paths), args.out, (" (missing: %s)" % ", ".join(
        "%s %s %s" % m for m in missing)) if missing else ""))
    if args.plot:
        _plot_refpaths(model, paths, args.plot)
    return 0


def _plot_refpaths(model, paths, png):
    from sorts import reference_paths

    reference_paths.plot(model, paths, png)
    print("wrote", png)


def _cmd_refpaths_show(args):
    from sorts import airport, reference_paths

    model = airport.load(args.config)
    loaded = reference_paths.load(args.paths, model)
    _plot_refpaths(model, reference_paths.as_dict(loaded, model), args.out)
    return 0


def _cmd_costmap_build(args):
    from sorts import airport, costmap, trajair

    model = airport.load(args.config)
    report = trajair.ReadReport()
    kwargs = dict(cell_size=args.cell_size, half_extent=args.half_extent)
    if args.band_edges:
        kwargs["band_edges_agl"] = [float(v) for v in args.band_edges.split(",")]
    cm, builder = costmap.build_from_folder(model, args.tracks, report=report, clip_percentile=args.clip_percentile,
                                            **kwargs)
    print("read", report.summary())
    costmap.write(cm, args.out)
    costmap.load(args.out)  # what we wrote must load in C++
    n_wind, n_heading, n_alt, ny, nx = cm.values.shape
    print("counted %d samples; %d x %d cells of %.0f m, %d altitude bands, %d heading sectors, %d wind signs; "
          "clipped at %.0f visits; %d non-empty cells -> %s (%.1f MB)"
          % (builder.samples, nx, ny, cm.cell_size, n_alt, n_heading, n_wind, cm.clip_count,
             int((cm.values > 0).sum()), args.out, os.path.getsize(args.out) / 1e6))
    return 0


def _cmd_costmap_show(args):
    from sorts import airport, costmap

    written = costmap.show(costmap.read(args.map), args.out, airport.load(args.config))
    print("wrote %d PNGs to %s" % (len(written), args.out))
    return 0


def _add_maps_commands(sub):
    """`sorts refpaths ...` and `sorts costmap ...`."""
    ref = sub.add_parser("refpaths", help="reference paths (tau_R) from traffic data")
    ref_sub = ref.add_subparsers(dest="action", metavar="ACTION")
    ref_sub.required = True
    build = ref_sub.add_parser("build", help="build the reference-path CSV from a TrajAir folder")
    build.add_argument("--tracks", required=True, help="folder of TrajAir scene files (*.txt)")
    build.add_argument("--out", required=True, type=_output_file, help="reference-path CSV to write")
    build.add_argument("--step", type=float, default=50.0, help="arc-length spacing of the paths [m] (default 50)")
    build.add_argument("--plot", type=_output_file, help="also draw the paths into this PNG")
    build.add_argument("--config", help="airport YAML (default: the package's config/airport.yaml)")
    build.set_defaults(func=_cmd_refpaths_build)
    show = ref_sub.add_parser("show", help="draw a reference-path CSV")
    show.add_argument("--paths", required=True, help="reference-path CSV")
    show.add_argument("--out", required=True, type=_output_file, help="PNG to write")
    show.add_argument("--config", help="airport YAML")
    show.set_defaults(func=_cmd_refpaths_show)

    cmap = sub.add_parser("costmap", help="the traffic cost map v(s) from traffic data")
    cmap_sub = cmap.add_subparsers(dest="action", metavar="ACTION")
    cmap_sub.required = True
    build = cmap_sub.add_parser("build", help="build the binary cost map from a TrajAir folder")
    build.add_argument("--tracks", required=True, help="folder of TrajAir scene files (*.txt)")
    build.add_argument("--out", required=True, type=_output_file, help="cost-map file to write")
    build.add_argument("--cell-size", type=float, default=100.0, help="cell size [m] (default 100)")
    build.add_argument("--half-extent", type=float, default=12000.0,
                       help="half the side of the square grid around the reference point [m] (default 12000)")
    build.add_argument("--band-edges", help="altitude band edges above field elevation [m], comma-separated"
                       " written --band-edges=E0,E1,... (default -200,50,150,250,350,450,600,800,1100,1500)")
    build.add_argument("--clip-percentile", type=float, default=99.0,
                       help="visit counts are clipped at this percentile of non-empty cells (default 99)")
    build.add_argument("--config", help="airport YAML")
    build.set_defaults(func=_cmd_costmap_build)
    show = cmap_sub.add_parser("show", help="draw a cost map: one PNG per altitude band and heading sector")
    show.add_argument("--map", required=True, help="cost-map file")
    show.add_argument("--out", required=True, help="folder for the PNGs")
    show.add_argument("--config", help="airport YAML")
    show.set_defaults(func=_cmd_costmap_show)

# ---- end of reference paths and cost map ----------------------------------------------


def _add_data_parser(sub):
    data = sub.add_parser("data", help="generated TrajAir-format traffic")
    data_sub = data.add_subparsers(dest="action", metavar="ACTION")
    data_sub.required = True
    gen = data_sub.add_parser("generate", help="generate scenes of pattern traffic (TrajAir format)")
    gen.add_argument("--out", required=True, help="output folder (train/, val/, test/, manifest.json)")
    gen.add_argument("--scenes", type=_positive_int_arg, required=True, help="number of scenes")
    gen.add_argument("--seed", type=_non_negative_int_arg, default=0, help="master seed (default 0)")
    gen.add_argument("--aircraft-per-scene", type=_range_arg, default=(2, 5), metavar="MIN-MAX",
                     help="aircraft per scene (default 2-5)")
    gen.add_argument("--close-fraction", type=_fraction_arg, default=0.05,
                     help="fraction of scenes whose pilots accept closer than 0.5 km / 150 m (default 0.05)")
    gen.add_argument("--arrival-fraction", type=_fraction_arg, default=0.6,
                     help="fraction of aircraft that arrive (default 0.6)")
    gen.add_argument("--go-around-fraction", type=_fraction_arg, default=0.04,
                     help="fraction of arrivals that go around once (default 0.04)")
    gen.add_argument("--workers", type=_positive_int_arg, default=min(2, os.cpu_count() or 1),
                     help="worker processes (default: 2, or 1 on one core); results do not depend on it")
    gen.add_argument("--overwrite", action="store_true",
                     help="replace a data set already in --out (its scene files are deleted)")
    gen.add_argument("--quiet", action="store_true", help="no progress bar")
    gen.set_defaults(func=_cmd_data_generate)
    comp = data_sub.add_parser("compare-real", help="distance of generated arrivals to the real ones")
    comp.add_argument("--generated", required=True, help="folder written by `sorts data generate`")
    comp.add_argument("--real", help="folder of real tracks (default: ../shared/reference/trajair_paths)")
    comp.add_argument("--json", action="store_true", help="print one JSON object")
    comp.set_defaults(func=_cmd_data_compare_real)
    plot = data_sub.add_parser("plot", help="draw the tracks of one scene over the airport")
    plot.add_argument("--scene", required=True, help="TrajAir scene file")
    plot.add_argument("--out", required=True, type=_output_file, help="PNG file to write")
    plot.set_defaults(func=_cmd_data_plot)

# ---- end of data ----


def _cmd_replay(args):
    from sorts import airport, event_log, replay

    log = event_log.read(args.log)
    print("%s: %s" % (args.log, replay.summary(log)))
    if args.rviz:
        replay.to_rviz(log, args.speed)
    else:
        out = args.out or (os.path.splitext(args.log)[0] + ".png")
        replay.plot(log, airport.load(), _output_file(out), title=os.path.basename(args.log))
        print("wrote", out)
    return 0


def _cmd_report(args):
    from sorts import report

    text, png = report.write(args.dirs, args.out)
    print(text)
    print("wrote %s and %s" % (args.out, png))
    return 0


def _cmd_experiments_run(args):
    from sorts import experiments

    todo = experiments.jobs(args.planners, args.agents, args.episodes, args.chunk)
    if args.shard:
        todo = experiments.shard(todo, *experiments.parse_shard(args.shard))
    print("%d jobs (%s) on %d workers -> %s" % (len(todo), ", ".join(j.name for j in todo), args.workers, args.out))
    codes = experiments.run(todo, args.out, seed=args.seed, workers=args.workers, launch_args=args.launch_arg)
    failed = [name for name, code in codes.items() if code != 0]
    if not args.shard:
        merged = experiments.merge([args.out], os.path.join(args.out, "merged"))
        print("merged into %s" % ", ".join(merged))
    if failed:
        print("sorts: %d jobs failed: %s (see their roslaunch.log)" % (len(failed), ", ".join(failed)), file=sys.stderr)
        return 1
    return 0


def _cmd_experiments_merge(args):
    from sorts import experiments

    for folder in experiments.merge(args.dirs, args.out):
        print("merged", folder)
    return 0




# ---- sorts intent: the social module (intent model p_theta) -----------------------------
def _cmd_intent_train(args):
    from sorts.intent import config as intent_config
    from sorts.intent import train

    cfg = intent_config.load(args.config)
    if args.data:
        cfg.data.folder = args.data
    for key in ("epochs", "steps_per_epoch", "threads"):
        if getattr(args, key) is not None:
            setattr(cfg.train, key, getattr(args, key))
    summary = train.train(cfg, args.out, export=args.export, restart=args.restart, quiet=args.quiet)
    print(json.dumps(summary))
    return 0


def _cmd_intent_eval(args):
    import glob

    import torch

    from sorts import airport
    from sorts.intent import evaluate, predictors, windows

    torch.set_num_threads(max(1, args.threads))
    predictor = predictors.make_predictor(args.predictor, {"checkpoint": args.checkpoint})
    model = airport.load()
    h, k = max(predictor.history_length, 3), predictor.neighbours
    if not os.path.isdir(args.tracks):
        raise ValueError("%s is not a folder" % args.tracks)
    if glob.glob(os.path.join(args.tracks, "*.csv")):
        win, _ = windows.csv_windows(model, args.tracks, h, predictor.horizon, k, args.stride)
    else:
        win = windows.folder_windows(model, args.tracks, h, predictor.horizon, k, args.stride)
    if len(win) == 0:
        raise ValueError("%s: no track is long enough for a window (%d s history + %d s future)"
                         % (args.tracks, h, predictor.horizon))
    result = evaluate.evaluate(predictor, win, seed=args.seed)
    if args.json:
        print(json.dumps(result))
    else:
        print("%d windows from %s" % (result["windows"], args.tracks))
        for name in ("model", "constant_velocity"):
            print("  %-17s " % name + "  ".join("%s %.1f m" % kv for kv in result[name].items()))
    return 0


def _cmd_intent_bench(args):
    from sorts.intent import bench

    result = bench.run(batch_sizes=args.batch, aircraft=args.aircraft, calls=args.calls,
                       predictor=args.predictor, threads=args.threads)
    print(json.dumps(result))
    return 0


def _add_intent_commands(sub):
    intent = sub.add_parser("intent", help="the social module: the intent model p_theta")
    intent_sub = intent.add_subparsers(dest="action", metavar="ACTION")
    intent_sub.required = True
    tr = intent_sub.add_parser("train", help="train the intent model (seeded, resumable, early stopping)")
    tr.add_argument("--config", help="training config (default: config/intent_model.yaml)")
    tr.add_argument("--data", help="generated data folder (default: the config's data.folder)")
    tr.add_argument("--out", default="out/intent", help="checkpoints, window cache, summary (default out/intent)")
    tr.add_argument("--export", type=_output_file, help="write the best model here at the end"
                    " (the committed one is config/intent_model.pt)")
    tr.add_argument("--restart", action="store_true", help="ignore OUT/last.pt instead of resuming from it")
    tr.add_argument("--epochs", type=_positive_int_arg, help="override train.epochs")
    tr.add_argument("--steps-per-epoch", type=_positive_int_arg, help="override train.steps_per_epoch")
    tr.add_argument("--threads", type=_positive_int_arg, help="override train.threads")
    tr.add_argument("--quiet", action="store_true", help="no progress output")
    tr.set_defaults(func=_cmd_intent_train)
    ev = intent_sub.add_parser("eval", help="minADE/minFDE (K = 5, 20) of the model and of constant velocity")
    ev.add_argument("--tracks", required=True, help="a TrajAir folder (scene *.txt) or a folder of x_km,y_km,z_km CSV tracks")
    ev.add_argument("--checkpoint", help="model checkpoint (default: config/intent_model.pt)")
    ev.add_argument("--predictor", default="learned", help="learned, constant_velocity or package.module:Class")
    ev.add_argument("--stride", type=_positive_int_arg, default=5, help="seconds between windows (default 5)")
    ev.add_argument("--seed", type=int, default=0, help="seed of the sampled futures (default 0)")
    ev.add_argument("--threads", type=_positive_int_arg, default=2, help="torch threads (default 2)")
    ev.add_argument("--json", action="store_true", help="print one JSON object")
    ev.set_defaults(func=_cmd_intent_eval)
    be = intent_sub.add_parser("bench", help="calls/s and time per tree node through the real ROS service")
    be.add_argument("--batch", type=_positive_int_arg, nargs="+", default=[1, 16, 64, 256], help="batch sizes")
    be.add_argument("--aircraft", type=_positive_int_arg, nargs="+", default=[2, 4], help="aircraft per node")
    be.add_argument("--calls", type=_positive_int_arg, default=30, help="timed calls per case (default 30)")
    be.add_argument("--predictor", default="learned", help="the service's predictor (default learned)")
    be.add_argument("--threads", type=_positive_int_arg, default=2, help="the service's torch threads (default 2)")
    be.set_defaults(func=_cmd_intent_bench)


def build_parser():
    parser = argparse.ArgumentParser(prog="sorts", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    prim = sub.add_parser("primitives", help="the motion-primitive library")
    prim_sub = prim.add_subparsers(dest="action", metavar="ACTION")
    prim_sub.required = True
    export = prim_sub.add_parser("export", help="write the library in the published text format")
    export.add_argument("file", type=_output_file, help="library file (four lines per primitive)")
    export.add_argument("--index", type=_output_file, help="also write the index file (one line per primitive)")
    export.add_argument("--config", help="primitives YAML (default: the package's config/primitives.yaml)")
    export.set_defaults(func=_cmd_primitives_export)
    compare = prim_sub.add_parser("compare", help="compare with a published library, sample by sample")
    compare.add_argument("--reference", help="folder holding primitives/traj_{lib,index}_0SI.txt"
                         " (default: ../shared/reference beside the repository)")
    compare.add_argument("--config", help="primitives YAML")
    compare.add_argument("--json", action="store_true", help="print one JSON object")
    compare.set_defaults(func=_cmd_primitives_compare)

    apt = sub.add_parser("airport", help="the airport model")
    apt_sub = apt.add_subparsers(dest="action", metavar="ACTION")
    apt_sub.required = True
    plot = apt_sub.add_parser("plot", help="draw the airport model as a PNG")
    plot.add_argument("--out", required=True, type=_output_file, help="PNG file to write")
    plot.add_argument("--config", help="airport YAML (default: the package's config/airport.yaml)")
    plot.set_defaults(func=_cmd_airport_plot)

    sim = sub.add_parser("sim", help="the flight simulator")
    sim_sub = sim.add_subparsers(dest="action", metavar="ACTION")
    sim_sub.required = True
    bench = sim_sub.add_parser("bench", help="how much faster than real time it runs, without a planner")
    bench.add_argument("--aircraft", type=int, nargs="+", default=[2, 4, 16], help="fleet sizes (default 2 4 16)")
    bench.add_argument("--seconds", type=float, default=300.0, help="sim seconds per run (default 300)")
    bench.add_argument("--json", action="store_true", help="print one JSON object")
    bench.set_defaults(func=_cmd_sim_bench)

    shot = sub.add_parser("screenshot", help="render rviz headless (Xvfb) into a PNG; needs a running ROS master")
    shot.add_argument("--out", required=True, type=_output_file, help="PNG file to write")
    shot.add_argument("--config", help="rviz config (default: the package's rviz/sorts.rviz)")
    shot.add_argument("--settle", type=float, default=6.0, help="seconds to let markers arrive (default 6)")
    shot.set_defaults(func=_cmd_screenshot)
    _add_maps_commands(sub)  # refpaths, costmap

    rep = sub.add_parser("replay", help="re-draw a run from its LCM event log")
    rep.add_argument("log", help="LCM log file written by the event_logger node")
    rep.add_argument("--out", help="PNG of the tracks (default: LOG with .png)")
    rep.add_argument("--rviz", action="store_true", help="re-publish the traffic on /traffic for rviz instead")
    rep.add_argument("--speed", type=float, default=1.0, help="--rviz playback speed (default 1)")
    rep.set_defaults(func=_cmd_replay)

    rpt = sub.add_parser("report", help="the paper's self-play table and bar charts from experiment folders")
    rpt.add_argument("dirs", nargs="+", help="folders holding metrics.json (or folders of such folders)")
    rpt.add_argument("--out", type=_output_file, default="out/report.md", help="markdown file (a PNG goes beside it)")
    rpt.set_defaults(func=_cmd_report)

    exp = sub.add_parser("experiments", help="the self-play sweep (planners x aircraft counts)")
    exp_sub = exp.add_subparsers(dest="action", metavar="ACTION")
    exp_sub.required = True
    run = exp_sub.add_parser("run", help="run the sweep as roslaunch jobs, --workers at a time")
    run.add_argument("--out", required=True, help="sweep folder: <planner>_<agents>/chunk_<first>/ per job")
    run.add_argument("--planners", nargs="+", default=["sorts", "baseline"])
    run.add_argument("--agents", nargs="+", type=int, default=[2, 3, 4])
    run.add_argument("--episodes", type=int, default=100, help="episodes per (planner, agents) (default 100)")
    run.add_argument("--chunk", type=int, default=25, help="episodes per job (default 25)")
    run.add_argument("--seed", type=int, default=1)
    run.add_argument("--workers", type=int, default=2, help="jobs at once, each with its own ROS master")
    run.add_argument("--shard", help="i/n: run only every n-th job starting at i (cluster job arrays)")
    run.add_argument("--launch-arg", action="append", default=[], metavar="NAME:=VALUE",
                     help="extra self_play.launch argument, repeatable")
    run.set_defaults(func=_cmd_experiments_run)
    mrg = exp_sub.add_parser("merge", help="join shard / chunk folders into one folder per (planner, agents)")
    mrg.add_argument("dirs", nargs="+")
    mrg.add_argument("--out", required=True)
    mrg.set_defaults(func=_cmd_experiments_merge)

    demo = sub.add_parser("demo", help="the package's main job with defaults (run by make demo)")
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.add_argument("--episodes", type=int, default=3, help="episodes per planner (default 3)")
    demo.add_argument("--seed", type=int, default=1)
    demo.set_defaults(func=_cmd_demo)

    _add_data_parser(sub)
    _add_intent_commands(sub)  # train, eval, bench
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (OSError, ValueError, RuntimeError) as e:
        print("sorts: error: %s" % e, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
