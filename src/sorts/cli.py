"""The ``sorts`` command line (installed as .venv/bin/sorts by ``make setup``).

    sorts primitives export FILE [--index FILE] [--config YAML]
    sorts primitives compare [--reference DIR] [--json]
    sorts airport plot --out PNG
    sorts demo [--out DIR]
    sorts data generate --out DIR --scenes N --seed S [--aircraft-per-scene MIN-MAX] [--close-fraction F] ...
    sorts data compare-real --generated DIR [--real DIR] [--json]
    sorts data plot --scene FILE --out PNG
"""

import argparse
import json
import os
import sys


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
    """The most end-to-end job the package has so far: build the primitive
    library, check it against the published one, and draw the airport model
    with the successor fan of an aircraft entering from each direction."""
    from sorts import airport, plots, primitives

    os.makedirs(args.out, exist_ok=True)
    library = primitives.load_library()
    model = airport.load()
    lib_path = os.path.join(args.out, "primitives_lib.txt")
    primitives.write_library_text(library, lib_path, os.path.join(args.out, "primitives_index.txt"))
    print("[demo] primitive library: %d primitives x %d samples over %.0f s -> %s"
          % (library.size, library.samples, library.duration, lib_path))
    files = _reference_files(None)
    if files:
        result = primitives.compare(library, *files)
        print("[demo] against the paper's library: largest difference %.3f m, mean %.3f m"
              % (result["max_difference_m"], result["mean_difference_m"]))
    else:
        print("[demo] paper's library not found; comparison skipped")
    png = os.path.join(args.out, "airport.png")
    plots.plot_airport(model, library, png)
    print("[demo] %s: %d runways, pattern altitude %.0f m MSL, spawn ring %.0f km -> %s"
          % (model.name, len(model.runways), model.pattern_altitude_msl(), model.spawn_ring_radius / 1000.0, png))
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
    plot.add_argument("--out", required=True, help="PNG file to write")
    plot.set_defaults(func=_cmd_data_plot)

# ---- end of data ----


def build_parser():
    parser = argparse.ArgumentParser(prog="sorts", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    prim = sub.add_parser("primitives", help="the motion-primitive library")
    prim_sub = prim.add_subparsers(dest="action", metavar="ACTION")
    prim_sub.required = True
    export = prim_sub.add_parser("export", help="write the library in the published text format")
    export.add_argument("file", help="library file (four lines per primitive)")
    export.add_argument("--index", help="also write the index file (one line per primitive)")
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
    plot.add_argument("--out", required=True, help="PNG file to write")
    plot.add_argument("--config", help="airport YAML (default: the package's config/airport.yaml)")
    plot.set_defaults(func=_cmd_airport_plot)

    demo = sub.add_parser("demo", help="the package's main job with defaults (run by make demo)")
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.set_defaults(func=_cmd_demo)

    _add_data_parser(sub)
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
