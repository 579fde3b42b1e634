"""The self-play experiments and what reads them: `sorts experiments run | merge`,
`sorts report`, `sorts replay`, `sorts soak`, `sorts demo`, and `sorts pilot pairs` (the
reactive pilot model with traffic of its own kind)."""

import json
import os
import sys

import numpy as np

from sorts.commands import arguments
from sorts.commands.models import reference_files


def _cmd_experiments_run(args):
    from sorts.experiments import sweep

    todo = sweep.jobs(args.planners, args.agents, args.episodes, args.chunk)
    if args.shard:
        todo = sweep.shard(todo, *sweep.parse_shard(args.shard))
    print("%d jobs (%s) on %d workers -> %s" % (len(todo), ", ".join(j.name for j in todo), args.workers, args.out))
    codes = sweep.run(todo, args.out, seed=args.seed, workers=args.workers, launch_args=args.launch_arg,
                      base_port=args.base_port)
    failed = [name for name, code in codes.items() if code not in (0, sweep.NOT_STARTED)]
    left = [name for name, code in codes.items() if code is sweep.NOT_STARTED]
    if not args.shard:
        merged = sweep.merge([args.out], os.path.join(args.out, "merged"))
        print("merged into %s" % ", ".join(merged))
    if left:
        print("sorts: stopped with %d jobs not started; run the same command again to continue" % len(left),
              file=sys.stderr)
    if failed:
        print("sorts: %d jobs failed: %s (see their roslaunch.log)" % (len(failed), ", ".join(failed)), file=sys.stderr)
    return 1 if failed or left else 0


def _fmt(value, digits=0):
    return "-" if value is None else "%.*f" % (digits, value)


def _cmd_soak(args):
    from sorts.experiments import soak

    bad = [a for a in args.launch_arg if ":=" not in a]
    if bad:
        raise ValueError("--launch-arg takes NAME:=VALUE, not %s" % bad[0])
    summary = soak.run(args.out, args.episodes, args.agents, planner=args.planner, seed=args.seed, port=args.port,
                       launch_args=args.launch_arg, warmup=args.warmup)
    print("soak: %d episodes; resident memory from episode %d to the last:" % (summary["episodes"],
                                                                               summary["warmup_episodes"]))
    for name, n in summary["nodes"].items():
        print("  %-36s %8.1f -> %8.1f MB  %+6.1f %%  restarts %d" % (
            name, n["rss_mb_after_warmup"], n["rss_mb_last"], n["growth_pct"], n["restarts"]))
    print("  decision median %s -> %s ms; deadline misses %d, late answers %d, judge misses %d, intent fallbacks %d;"
          " real-time factor %s" % (_fmt(summary["decision_ms_median_first"]), _fmt(summary["decision_ms_median_last"]),
                                     summary["deadline_misses"], summary["late_answers"], summary["judge_misses"],
                                     summary["intent_fallbacks"], _fmt(summary["real_time_factor_median"], 1)))
    print("wrote %s/soak.json, memory.csv, episodes.csv" % args.out)
    return 0


def _cmd_experiments_merge(args):
    from sorts.experiments import sweep

    for folder in sweep.merge(args.dirs, args.out):
        print("merged", folder)
    return 0


def _cmd_report(args):
    from sorts.experiments import report

    text, png = report.write(args.dirs, args.out, real=args.real)
    print(text)
    print("wrote %s, %s and %s" % (args.out, png, report.json_path(args.out)))
    return 0


def _cmd_replay(args):
    from sorts.maps import airport
    from sorts.viz import event_log, replay

    log = event_log.read(args.log)
    print("%s: %s" % (args.log, replay.summary(log)))
    if args.rviz:
        replay.to_rviz(log, args.speed)
    else:
        out = args.out or (os.path.splitext(args.log)[0] + ".png")
        replay.plot(log, airport.load(), arguments.output_file(out), title=os.path.basename(args.log))
        print("wrote", out)
    return 0


def _cmd_demo(args):
    """The package's main job with defaults, in a few minutes: a short
    self-play experiment (2 aircraft, a few episodes of SoRTS and of the
    baseline, headless, lockstep), its table and plots; plus the primitive
    library checked against the published one and the airport model drawn."""
    from sorts.maps import airport, primitives
    from sorts.experiments import sweep, report
    from sorts.viz import plots

    os.makedirs(args.out, exist_ok=True)
    library = primitives.load_library()
    files = reference_files(None)
    if files:
        result = primitives.compare(library, *files)
        print("[demo] primitive library: %d primitives; against the paper's library: largest difference %.3f m"
              % (library.size, result["max_difference_m"]))
    plots.plot_airport(airport.load(), library, os.path.join(args.out, "airport.png"))

    sweep_dir = os.path.join(args.out, "self_play")
    todo = sweep.jobs(["sorts", "baseline"], [2], args.episodes, args.episodes)
    print("[demo] self-play: %d episodes with 2 aircraft for each of sorts and baseline (logs: %s/*/chunk_*/roslaunch.log)"
          % (args.episodes, sweep_dir), flush=True)
    codes = sweep.run(todo, sweep_dir, seed=args.seed, workers=2)
    merged = sweep.merge([sweep_dir], os.path.join(sweep_dir, "merged"))
    if not merged:
        print("sorts: the self-play runs wrote no results (see the roslaunch.log files)", file=sys.stderr)
        return 1
    text, png = report.write(merged, os.path.join(args.out, "report.md"))
    print(text)
    print("[demo] table %s, bar chart %s, episode plots %s/merged/*/episodes/ep_*.png"
          % (os.path.join(args.out, "report.md"), png, sweep_dir))
    return 0 if all(code == 0 for code in codes.values()) else 1


def _cmd_pilot_pairs(args):
    from sorts.experiments import disturbance
    from sorts.maps import airport as airport_model
    from sorts.pilot import profiles

    airport = airport_model.load(args.airport)
    results = {}
    for name in args.profiles:
        profile = profiles.get(name, args.profiles_file)
        r = disturbance.pair_trials(airport, profile, args.pairs, args.seed, args.runway)
        closest = np.array(r.pop("closest_m"))
        r["closest_m_median"] = float(np.median(closest)) if len(closest) else None
        results[name] = r
        if not args.json:
            print("%-8s %d pairs: both landed %d, loss of separation %d, timeout %d, other %d; closest approach "
                  "median %.0f m; %d go-arounds" % (name, r["pairs"], r["both_landed"], r["loss_of_separation"],
                                                   r["timeout"], r["other"], r["closest_m_median"], r["go_arounds"]),
                  flush=True)
    if args.json:
        print(json.dumps(results, indent=2, sort_keys=True))
    return 0


def add_commands(sub):
    """`sorts experiments run | merge`, `sorts report`, `sorts replay`, `sorts demo`, `sorts pilot pairs`."""
    pilot_sub = arguments.command_group(sub, "pilot", "the reactive pilot model")
    pairs = pilot_sub.add_parser("pairs", help="two pilot-model aircraft from one sector of the ring, N times: "
                                               "how often both land, lose separation or time out")
    pairs.add_argument("--profiles", nargs="+", default=["careful", "average", "hurried"], help="profiles to fly")
    pairs.add_argument("--pairs", type=arguments.positive_int, default=60, help="pairs per profile (default 60)")
    pairs.add_argument("--seed", type=int, default=0, help="spawns and pilots are drawn from it (default 0)")
    pairs.add_argument("--runway", default="26", help="their runway (default 26)")
    pairs.add_argument("--profiles-file", help="pilot profiles YAML (default config/pilot_profiles.yaml)")
    pairs.add_argument("--airport", help="airport YAML (default config/airport.yaml)")
    pairs.add_argument("--json", action="store_true", help="print one JSON object")
    pairs.set_defaults(func=_cmd_pilot_pairs)

    rep = sub.add_parser("replay", help="re-draw a run from its LCM event log")
    rep.add_argument("log", help="LCM log file written by the event_logger node")
    rep.add_argument("--out", help="PNG of the tracks (default: LOG with .png)")
    rep.add_argument("--rviz", action="store_true", help="re-publish the traffic on /traffic for rviz instead")
    rep.add_argument("--speed", type=float, default=1.0, help="--rviz playback speed (default 1)")
    rep.set_defaults(func=_cmd_replay)

    rpt = sub.add_parser("report", help="the paper's self-play table and bar charts from experiment folders")
    rpt.add_argument("dirs", nargs="+", help="folders holding metrics.json (or folders of such folders)")
    rpt.add_argument("--out", type=arguments.output_file, default="out/report.md",
                     help="markdown file (a PNG and a JSON file of every figure go beside it)")
    rpt.add_argument("--real", metavar="DIR",
                     help="folder of real arrivals arrival_from_<DIR>_to_<RWY>.csv (x_km,y_km,z_km, 1 Hz): adds "
                          "the distance to them and their own figures as a reference row")
    rpt.set_defaults(func=_cmd_report)

    exp_sub = arguments.command_group(sub, "experiments", "the self-play sweep (planners x aircraft counts)")
    run = exp_sub.add_parser("run", help="run the sweep as roslaunch jobs, --workers at a time")
    run.add_argument("--out", required=True, help="sweep folder: <planner>_<agents>/chunk_<first>/ per job")
    run.add_argument("--planners", nargs="+", default=["sorts", "baseline"])
    run.add_argument("--agents", nargs="+", type=arguments.positive_int, default=[2, 3, 4])
    run.add_argument("--episodes", type=arguments.positive_int, default=100, help="episodes per (planner, agents) (default 100)")
    run.add_argument("--chunk", type=arguments.positive_int, default=25, help="episodes per job (default 25)")
    run.add_argument("--seed", type=int, default=1)
    run.add_argument("--workers", type=arguments.positive_int, default=2, help="jobs at once, each with its own ROS master")
    run.add_argument("--shard", help="i/n: run only every n-th job starting at i (cluster job arrays)")
    run.add_argument("--base-port", type=arguments.port, default=11411,
                     help="ROS master port of the first worker; worker k uses BASE + 10 k (default 11411)")
    run.add_argument("--launch-arg", action="append", default=[], metavar="NAME:=VALUE",
                     help="extra self_play.launch argument, repeatable")
    run.set_defaults(func=_cmd_experiments_run)
    mrg = exp_sub.add_parser("merge", help="join shard / chunk folders into one folder per (planner, agents)")
    mrg.add_argument("dirs", nargs="+")
    mrg.add_argument("--out", required=True)
    mrg.set_defaults(func=_cmd_experiments_merge)

    soak_p = sub.add_parser("soak", help="one long self-play run: each node's memory and the decision times per "
                                         "episode, and their growth")
    soak_p.add_argument("--out", required=True, help="new folder: soak.json, memory.csv, episodes.csv, run/")
    soak_p.add_argument("--episodes", type=arguments.positive_int, default=200, help="episodes (default 200)")
    soak_p.add_argument("--agents", type=arguments.positive_int, default=4, help="autonomous aircraft (default 4)")
    soak_p.add_argument("--planner", default="sorts", choices=("sorts", "baseline"))
    soak_p.add_argument("--seed", type=int, default=1)
    soak_p.add_argument("--warmup", type=int, default=20,
                        help="growth is measured from this episode on (default 20)")
    soak_p.add_argument("--port", type=arguments.port, default=11511, help="the run's ROS master port (default 11511)")
    soak_p.add_argument("--launch-arg", action="append", default=[], metavar="NAME:=VALUE",
                        help="extra self_play.launch argument, repeatable")
    soak_p.set_defaults(func=_cmd_soak)

    demo = sub.add_parser("demo", help="the package's main job with defaults (run by make demo)")
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.add_argument("--episodes", type=arguments.positive_int, default=3, help="episodes per planner (default 3)")
    demo.add_argument("--seed", type=int, default=1)
    demo.set_defaults(func=_cmd_demo)
