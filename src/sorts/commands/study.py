"""`sorts study run | analyze | synthesize`: a study flown by pilot-model
participants, the user study's statistics, and a synthetic study folder with
known effects."""

import sys

from sorts.commands import arguments


def _cmd_study_run(args):
    from sorts.experiments import sweep
    from sorts.pilot import profiles as pilot_profiles
    from sorts.study import batch

    known = pilot_profiles.load(pilot_profiles.default_path())
    unknown = [p for p in args.profiles if p not in known]
    if unknown:
        print("sorts: unknown pilot profile %s (known: %s)" % (", ".join(unknown), ", ".join(sorted(known))),
              file=sys.stderr)
        return 2
    codes = batch.run(args.out, args.participants, args.profiles, seed=args.seed, workers=args.workers,
                      launch_args=args.launch_arg, base_port=args.base_port)
    failed = [name for name, code in codes.items() if code not in (0, sweep.NOT_STARTED)]
    left = [name for name, code in codes.items() if code is sweep.NOT_STARTED]
    if failed or left:
        print("sorts: sessions %s%s; re-run the same command to continue" % (
            "failed: " + ", ".join(failed) if failed else "", ("; not started: " + ", ".join(left)) if left else ""),
            file=sys.stderr)
        return 1
    print("study done -> %s/trials.csv (sorts study analyze %s)" % (args.out, args.out))
    return 0


def _cmd_study_analyze(args):
    from sorts.study import analysis

    result = analysis.analyze(args.folder, args.out)
    out = args.out or args.folder
    print("%d participants, %d trials -> %s/analysis.md, analysis.json, boxplots.png" % (
        result["participants"], result["trials"], out))
    for measure, e in result["anova"].items():
        a = e["anova"]
        print("  %-20s %s" % (measure, "n/a" if a is None else "F(%g, %g) = %.2f, p = %.3g" % (
            a["ddof1"], a["ddof2"], a["F"], a["p_corrected"])))
    return 0


def _cmd_study_synthesize(args):
    from sorts.study import synthetic

    rows = synthetic.write(args.out, args.participants, args.seed)
    print("%d trials of %d synthetic participants appended to %s/trials.csv" % (len(rows), args.participants,
                                                                              args.out))
    return 0


def add_commands(sub):
    """`sorts study run`, `sorts study analyze`, `sorts study synthesize`."""
    study = arguments.command_group(sub, "study", "the user study")
    run = study.add_parser("run", help="fly the user study with pilot-model participants (user_study.launch "
                                       "input:=pilot_model per participant), --workers sessions at a time")
    run.add_argument("--out", required=True, help="study folder (trials.csv, sessions/, logs/); a re-run continues")
    run.add_argument("--participants", type=arguments.positive_int, default=24,
                     help="participants M01 ... (scenario and profile in turn); default 24, four per scenario")
    run.add_argument("--profiles", nargs="+", default=["careful", "average", "hurried"],
                     help="the participants' pilot profiles, in turn (config/pilot_profiles.yaml)")
    run.add_argument("--seed", type=int, default=1, help="the study's seed (orders of second pilots, pilots)")
    run.add_argument("--workers", type=arguments.positive_int, default=2, help="sessions at once")
    run.add_argument("--base-port", type=arguments.port, default=11611,
                     help="ROS master port of the first worker; worker k uses BASE + 10 k (default 11611)")
    run.add_argument("--launch-arg", action="append", default=[], metavar="NAME:=VALUE",
                     help="extra user_study.launch argument, repeatable")
    run.set_defaults(func=_cmd_study_run)
    an = study.add_parser("analyze", help="the paper's statistics of a study folder (trials.csv): repeated-measures "
                                          "correlations, ANOVA across second pilots, post-hoc tests, box plots")
    an.add_argument("folder", help="study folder holding trials.csv")
    an.add_argument("--out", help="where analysis.md, analysis.json and boxplots.png go (default: the folder)")
    an.set_defaults(func=_cmd_study_analyze)
    syn = study.add_parser("synthesize", help="append a synthetic study with known effects (baseline rated lower, "
                                              "SoRTS and human alike) to a folder")
    syn.add_argument("--out", required=True, help="study folder")
    syn.add_argument("--participants", type=arguments.positive_int, default=26, help="default 26 (the paper's)")
    syn.add_argument("--seed", type=int, default=1)
    syn.set_defaults(func=_cmd_study_synthesize)
