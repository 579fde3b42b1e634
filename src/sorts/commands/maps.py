"""The maps built from traffic data: `sorts refpaths ...` (tau_R) and `sorts costmap ...` (v(s))."""

import os
import sys

from sorts.commands import arguments


def _print_groups(groups):
    labels = sorted(groups.labels.items(), key=lambda kv: tuple(str(v) for v in kv[0]))
    print("labelled %d tracks: %s" % (sum(groups.labels.values()), ", ".join(
        "%s %s %s: %d" % (k[0], k[1] or "-", k[2] or "-", n) for k, n in labels)))


def _cmd_refpaths_build(args):
    from sorts.maps import airport, reference_paths
    from sorts.traffic import trajair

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
    from sorts.viz import plots

    plots.plot_reference_paths(model, paths, png)
    print("wrote", png)


def _cmd_refpaths_show(args):
    from sorts.maps import airport, reference_paths

    model = airport.load(args.config)
    loaded = reference_paths.load(args.paths, model)
    _plot_refpaths(model, reference_paths.as_dict(loaded, model), args.out)
    return 0


def _cmd_costmap_build(args):
    from sorts.maps import airport, cost_map
    from sorts.traffic import trajair

    model = airport.load(args.config)
    report = trajair.ReadReport()
    kwargs = dict(cell_size=args.cell_size, half_extent=args.half_extent)
    if args.band_edges:
        kwargs["band_edges_agl"] = [float(v) for v in args.band_edges.split(",")]
    cm, builder = cost_map.build_from_folder(model, args.tracks, report=report, clip_percentile=args.clip_percentile,
                                            **kwargs)
    print("read", report.summary())
    cost_map.write(cm, args.out)
    cost_map.load(args.out)  # what we wrote must load in C++
    n_wind, n_heading, n_alt, ny, nx = cm.values.shape
    print("counted %d samples; %d x %d cells of %.0f m, %d altitude bands, %d heading sectors, %d wind signs; "
          "clipped at %.0f visits; %d non-empty cells -> %s (%.1f MB)"
          % (builder.samples, nx, ny, cm.cell_size, n_alt, n_heading, n_wind, cm.clip_count,
             int((cm.values > 0).sum()), args.out, os.path.getsize(args.out) / 1e6))
    return 0


def _cmd_costmap_show(args):
    from sorts.maps import airport, cost_map
    from sorts.viz import plots

    written = plots.plot_cost_map(cost_map.read(args.map), args.out, airport.load(args.config))
    print("wrote %d PNGs to %s" % (len(written), args.out))
    return 0


def add_commands(sub):
    """`sorts refpaths ...` and `sorts costmap ...`."""
    ref_sub = arguments.command_group(sub, "refpaths", "reference paths (tau_R) from traffic data")
    build = ref_sub.add_parser("build", help="build the reference-path CSV from a TrajAir folder")
    build.add_argument("--tracks", required=True, help="folder of TrajAir scene files (*.txt)")
    build.add_argument("--out", required=True, type=arguments.output_file, help="reference-path CSV to write")
    build.add_argument("--step", type=float, default=50.0, help="arc-length spacing of the paths [m] (default 50)")
    build.add_argument("--plot", type=arguments.output_file, help="also draw the paths into this PNG")
    build.add_argument("--config", help="airport YAML (default: the package's config/airport.yaml)")
    build.set_defaults(func=_cmd_refpaths_build)
    show = ref_sub.add_parser("show", help="draw a reference-path CSV")
    show.add_argument("--paths", required=True, help="reference-path CSV")
    show.add_argument("--out", required=True, type=arguments.output_file, help="PNG to write")
    show.add_argument("--config", help="airport YAML")
    show.set_defaults(func=_cmd_refpaths_show)

    cmap_sub = arguments.command_group(sub, "costmap", "the traffic cost map v(s) from traffic data")
    build = cmap_sub.add_parser("build", help="build the binary cost map from a TrajAir folder")
    build.add_argument("--tracks", required=True, help="folder of TrajAir scene files (*.txt)")
    build.add_argument("--out", required=True, type=arguments.output_file, help="cost-map file to write")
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
