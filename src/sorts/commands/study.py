"""`sorts study analyze | synthesize`: the user study's statistics, and a
synthetic study folder with known effects."""

from sorts.commands import arguments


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
    """`sorts study analyze`, `sorts study synthesize`."""
    study = arguments.command_group(sub, "study", "the user study")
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
