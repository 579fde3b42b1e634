"""The ``sorts`` command line (installed as .venv/bin/sorts by ``make setup``).

    sorts primitives export FILE [--index FILE] [--config YAML]
    sorts primitives compare [--reference DIR] [--json]
    sorts airport plot --out PNG
    sorts sim bench [--aircraft N ...] [--json]
    sorts screenshot --out PNG [--config RVIZ] [--settle S]
    sorts demo [--out DIR]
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

    sim = sub.add_parser("sim", help="the flight simulator")
    sim_sub = sim.add_subparsers(dest="action", metavar="ACTION")
    sim_sub.required = True
    bench = sim_sub.add_parser("bench", help="how much faster than real time it runs, without a planner")
    bench.add_argument("--aircraft", type=int, nargs="+", default=[2, 4, 16], help="fleet sizes (default 2 4 16)")
    bench.add_argument("--seconds", type=float, default=300.0, help="sim seconds per run (default 300)")
    bench.add_argument("--json", action="store_true", help="print one JSON object")
    bench.set_defaults(func=_cmd_sim_bench)

    shot = sub.add_parser("screenshot", help="render rviz headless (Xvfb) into a PNG; needs a running ROS master")
    shot.add_argument("--out", required=True, help="PNG file to write")
    shot.add_argument("--config", help="rviz config (default: the package's rviz/sorts.rviz)")
    shot.add_argument("--settle", type=float, default=6.0, help="seconds to let markers arrive (default 6)")
    shot.set_defaults(func=_cmd_screenshot)

    demo = sub.add_parser("demo", help="the package's main job with defaults (run by make demo)")
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.set_defaults(func=_cmd_demo)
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
