"""The social module: `sorts intent train | eval | bench` (the intent model p_theta)."""

import json
import os

from sorts.commands import arguments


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

    from sorts.maps import airport, primitives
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
    result = evaluate.evaluate(predictor, win, seed=args.seed, library=primitives.load_library())
    if args.json:
        print(json.dumps(result))
    else:
        print("%d windows from %s" % (result["windows"], args.tracks))
        for name in ("model", "constant_velocity"):
            print("  %-17s " % name + "  ".join("%s %.1f m" % kv for kv in result[name].items()))
        print("  p_theta of the flown primitive (nll nats, top-1 / top-5 share):")
        for name, r in result["p_theta"].items():
            print("  %-17s nll %.2f  top1 %.3f  top5 %.3f" % (name, r["nll"], r["top1"], r["top5"]))
    return 0


def _cmd_intent_bench(args):
    from sorts.intent import bench

    result = bench.run(batch_sizes=args.batch, aircraft=args.aircraft, calls=args.calls,
                       predictor=args.predictor, threads=args.threads)
    print(json.dumps(result))
    return 0


def add_commands(sub):
    """`sorts intent train | eval | bench`."""
    intent_sub = arguments.command_group(sub, "intent", "the social module: the intent model p_theta")
    tr = intent_sub.add_parser("train", help="train the intent model (seeded, resumable, early stopping)")
    tr.add_argument("--config", help="training config (default: config/intent_model.yaml)")
    tr.add_argument("--data", help="generated data folder (default: the config's data.folder)")
    tr.add_argument("--out", default="out/intent", help="checkpoints, window cache, summary (default out/intent)")
    tr.add_argument("--export", type=arguments.output_file, help="write the best model here at the end"
                    " (the committed one is config/intent_model.pt)")
    tr.add_argument("--restart", action="store_true", help="ignore OUT/last.pt instead of resuming from it")
    tr.add_argument("--epochs", type=arguments.positive_int, help="override train.epochs")
    tr.add_argument("--steps-per-epoch", type=arguments.positive_int, help="override train.steps_per_epoch")
    tr.add_argument("--threads", type=arguments.positive_int, help="override train.threads")
    tr.add_argument("--quiet", action="store_true", help="no progress output")
    tr.set_defaults(func=_cmd_intent_train)
    ev = intent_sub.add_parser("eval", help="minADE/minFDE (K = 5, 20) and p_theta of the flown primitive (NLL,"
                              " top-1/5) of the model, constant velocity and uniform")
    ev.add_argument("--tracks", required=True, help="a TrajAir folder (scene *.txt) or a folder of x_km,y_km,z_km CSV tracks")
    ev.add_argument("--checkpoint", help="model checkpoint (default: config/intent_model.pt)")
    ev.add_argument("--predictor", default="learned", help="learned, constant_velocity or package.module:Class")
    ev.add_argument("--stride", type=arguments.positive_int, default=5, help="seconds between windows (default 5)")
    ev.add_argument("--seed", type=int, default=0, help="seed of the sampled futures (default 0)")
    ev.add_argument("--threads", type=arguments.positive_int, default=2, help="torch threads (default 2)")
    ev.add_argument("--json", action="store_true", help="print one JSON object")
    ev.set_defaults(func=_cmd_intent_eval)
    be = intent_sub.add_parser("bench", help="calls/s and time per tree node through the real ROS service")
    be.add_argument("--batch", type=arguments.positive_int, nargs="+", default=[1, 16, 64, 256], help="batch sizes")
    be.add_argument("--aircraft", type=arguments.positive_int, nargs="+", default=[2, 4], help="aircraft per node")
    be.add_argument("--calls", type=arguments.positive_int, default=30, help="timed calls per case (default 30)")
    be.add_argument("--predictor", default="learned", help="the service's predictor (default learned)")
    be.add_argument("--threads", type=arguments.positive_int, default=2, help="the service's torch threads (default 2)")
    be.set_defaults(func=_cmd_intent_bench)
