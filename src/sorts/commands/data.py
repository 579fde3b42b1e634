"""The traffic generator: `sorts data generate | compare-real | plot`."""

import json
import os
import sys

from sorts.commands import arguments


def _cmd_data_generate(args):
    import time

    from sorts.traffic import dataset
    from sorts.traffic.generator import GeneratorConfig

    config = GeneratorConfig(aircraft_per_scene=args.aircraft_per_scene, close_fraction=args.close_fraction,
                             arrival_fraction=args.arrival_fraction, go_around_fraction=args.go_around_fraction)
    start = time.time()
    manifest = dataset.generate_dataset(args.out, args.scenes, args.seed, config, workers=args.workers,
                                                progress=not args.quiet, overwrite=args.overwrite)
    c = manifest["counts"]
    minutes = max(time.time() - start, 1e-6) / 60.0
    print("wrote %d scenes (%s) with %d tracks (%d arrivals, %d departures; runway %s) to %s in %.1f s"
          " (%.0f tracks/min); manifest %s" % (
              c["scenes"], ", ".join("%s %d" % kv for kv in c["by_split"].items()), c["tracks"], c["arrivals"],
              c["departures"], ", ".join("%s: %d" % kv for kv in sorted(c["by_runway"].items())), args.out,
              minutes * 60.0, c["tracks"] / minutes, os.path.join(args.out, dataset.MANIFEST)))
    return 0


def _cmd_data_compare_real(args):
    from sorts.traffic import compare
    from sorts.paths import reference_dir

    real = args.real or (reference_dir() and os.path.join(reference_dir(), "trajair_paths"))
    if not real or not os.path.isdir(real):
        print("sorts: no real tracks found (give --real DIR holding arrival_from_<DIR>_to_<RWY>.csv)",
              file=sys.stderr)
        return 2
    result = compare.compare(args.generated, real)
    print(json.dumps(result) if args.json else compare.format_table(result))
    return 0


def _cmd_data_plot(args):
    from sorts.maps import airport
    from sorts.viz import plots
    from sorts.traffic import trajair

    scene = trajair.read_scene(args.scene)
    plots.plot_scene(airport.load(), scene, args.out)
    print("wrote", args.out)
    return 0


def add_commands(sub):
    """`sorts data generate | compare-real | plot`."""
    data_sub = arguments.command_group(sub, "data", "generated TrajAir-format traffic")
    gen = data_sub.add_parser("generate", help="generate scenes of pattern traffic (TrajAir format)")
    gen.add_argument("--out", required=True, help="output folder (train/, val/, test/, manifest.json)")
    gen.add_argument("--scenes", type=arguments.positive_int, required=True, help="number of scenes")
    gen.add_argument("--seed", type=arguments.non_negative_int, default=0, help="master seed (default 0)")
    gen.add_argument("--aircraft-per-scene", type=arguments.int_range, default=(2, 5), metavar="MIN-MAX",
                     help="aircraft per scene (default 2-5)")
    gen.add_argument("--close-fraction", type=arguments.fraction, default=0.05,
                     help="fraction of scenes whose pilots accept closer than 0.5 km / 150 m (default 0.05)")
    gen.add_argument("--arrival-fraction", type=arguments.fraction, default=0.6,
                     help="fraction of aircraft that arrive (default 0.6)")
    gen.add_argument("--go-around-fraction", type=arguments.fraction, default=0.04,
                     help="fraction of arrivals that go around once (default 0.04)")
    gen.add_argument("--workers", type=arguments.positive_int, default=min(2, os.cpu_count() or 1),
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
    plot.add_argument("--out", required=True, type=arguments.output_file, help="PNG file to write")
    plot.set_defaults(func=_cmd_data_plot)
