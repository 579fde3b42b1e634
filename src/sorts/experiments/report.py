"""`sorts report DIR... [--real DIR]`: the paper's self-play table (agents x
algorithm: success, loss of separation, timeout, reference error) from
experiment folders, beside the paper's published figures, with how the
landings were flown (sorts.experiments.pattern_conformance) and, given the
real pilots' arrivals, how far the landings lie from them and the same
figures for the real arrivals as a reference row; plus bar charts with 95 %
intervals (PNG) and every figure as JSON beside the markdown."""

import json
import os

from sorts import paths
from sorts.experiments import metrics
from sorts.experiments import results as results_store
from sorts.sim import simulator

# Published self-play figures (Navarro, Patrikar et al., Table III) that this
# project quotes: SoRTS success rate [%] by number of aircraft. Others: n/a.
PAPER = {("sorts", 2): {"success": 96.5}, ("sorts", 3): {"success": 89.7}, ("sorts", 4): {"success": 71.0}}

COLUMNS = ("agents", "algorithm", "episodes", "success %", "LS %", "runway conflict %", "timeout %", "off-track %",
           "RE km (closest)",
           "RE km (index-aligned)", "to real arrival km (median / p90)", "flew downwind % (pattern entries)",
           "established final km (median)", "final < 0.5 km %", "downwind alt. dev. m (median)",
           "crossed field low %", "went around %", "paper success %")


CALM = "calm, true state"
CALM_RUNWAY = "26"   # self_play.launch's default runway:=


def condition(m):
    """The operating condition of a run, from its config (#16): its wind (or,
    in calm air, a runway other than the default), its share of departures,
    whether the planners saw traffic through ADS-B, the flight dynamics and
    the planners' constants file when not the package's; CALM for the default."""
    parts = []
    if m.get("random_wind"):
        parts.append("random wind")
    elif m.get("wind_kt") or m.get("gust_kt"):
        gust = m.get("gust_kt") or 0.0
        parts.append("wind %03.0f/%.0f%s" % (m.get("wind_from_deg") or 0.0, m.get("wind_kt") or 0.0,
                                             " gusts %.0f" % gust if gust else ""))
    elif str(m.get("runway") or CALM_RUNWAY) != CALM_RUNWAY:
        # In calm air the runway is the run's own choice (runway:=); in a
        # wind it is the one most nearly into it, which the wind names.
        parts.append("calm, runway %s" % m["runway"])
    if m.get("departures"):
        parts.append("%.0f %% depart" % (100.0 * m["departures"]))
    adsb = m.get("adsb")
    if adsb:
        parts.append("ADS-B %.0f m, %.0f %% lost" % (adsb.get("horizontal_sigma_m", 0.0),
                                                     100.0 * adsb.get("drop_probability", 0.0)))
    if m.get("dynamics", "point_mass") != "point_mass":
        parts.append("%s dynamics" % simulator.DYNAMICS_LABELS.get(m["dynamics"], m["dynamics"]))
    tuned = results_store.planner_config_name(m.get("planner_config") or "", paths.config_path("planner.yaml"))
    if tuned:
        # Another constants file than the package's (planner_config:=): the
        # same condition flown by a planner tuned otherwise, e.g. a paired run.
        parts.append("planner %s" % os.path.basename(tuned))
    return ", ".join(parts) or CALM


def load(dirs):
    """metrics.json of each folder (recursing one level for sweep folders)."""
    found = []
    for d in dirs:
        candidates = [d] + sorted(os.path.join(d, e) for e in os.listdir(d)) if os.path.isdir(d) else [d]
        for c in candidates:
            path = os.path.join(c, "metrics.json")
            if os.path.isfile(path):
                with open(path) as f:
                    m = json.load(f)
                m["_dir"] = c
                found.append(m)
    if not found:
        raise FileNotFoundError("no metrics.json in %s" % ", ".join(dirs))
    return sorted(found, key=lambda m: (m.get("humans", 0), m["agents"], condition(m) != CALM, condition(m),
                                        m["planner"]))


def _pct(entry):
    if entry is None or entry.get("value") is None:
        return "n/a"
    lo, hi = entry["ci95"]
    return "%.1f [%.1f, %.1f]" % (100 * entry["value"], 100 * lo, 100 * hi)


def _km(entry):
    if entry is None or entry.get("value") is None:
        return "n/a"
    lo, hi = entry["ci95"]
    return "%.2f [%.2f, %.2f]" % (entry["value"], lo, hi)


def _median(entry, fmt):
    if entry is None or entry.get("median") is None:
        return "n/a"
    return fmt % entry["median"]


def _median_and(entry, upper="p90", fmt="%.2f"):
    """"median / upper" of a summary entry ({"median", "p90" or "p95", ...}); n/a without one."""
    if entry is None or entry.get("median") is None:
        return "n/a"
    return (fmt + " / " + fmt) % (entry["median"], entry[upper])


def _approach_cells(approach, distance):
    """The landing columns of one row; `distance` the distance cell."""
    return [distance, _pct(approach.get("flew_downwind")), _median(approach.get("established_final_km"), "%.2f"),
            _pct(approach.get("established_final_short")), _median(approach.get("downwind_altitude_dev_m"), "%.0f"),
            _pct(approach.get("crossed_field_low")), _pct(approach.get("went_around"))]


def _row(cells):
    return "| " + " | ".join(cells) + " |"


def table(results, reference=None):
    """The paper's layout plus how the landings were flown and their distance
    to the real arrivals (`m["_approach"]`, pattern_conformance.summarise;
    n/a for folders without tracks), then the real pilots' row when
    `reference` (pattern_conformance.reference_row) is given."""
    # A condition column only when the folders differ from calm air and true state.
    conditions = any(condition(m) != CALM for m in results)
    columns = COLUMNS[:2] + ("condition",) + COLUMNS[2:] if conditions else COLUMNS
    lines = [_row(columns), _row(["---"] * len(columns))]
    for m in results:
        paper = PAPER.get((m["planner"], m["agents"]), {}).get("success")
        approach = m.get("_approach") or {}
        lines.append(_row(
            ["%d" % m["agents"], m["planner"]] + ([condition(m)] if conditions else [])
            + ["%d" % m["episodes"], _pct(m["success_rate"]), _pct(m["los_rate"]),
             # Runs from before landed aircraft occupied the runway have no such outcome.
             _pct(m.get("runway_conflict_rate")), _pct(m["timeout_rate"]), _pct(m["offtrack_rate"]), _km(m.get("reference_error_km")),
             _km(m.get("reference_error_aligned_km"))]
            + _approach_cells(approach, _median_and(approach.get("real_distance_km")))
            + ["%.1f" % paper if paper is not None else "n/a"]))
    if reference is not None:
        # Not an experiment: no outcomes, no reference path. Its distance to
        # itself would be 0: the cell is the pilots' spread (to the other
        # runway's arrival of the same picture), "-" without such pairs.
        spread = reference.get("real_distance_km") or {}
        lines.append(_row(["-", "real pilots (TrajAir, %d arrival%s)" % (reference["landed"], "" if reference["landed"] == 1 else "s")]
                          + ["-"] * (9 if conditions else 8)
                          + _approach_cells(reference, _median_and(spread) if spread.get("n") else "-") + ["-"]))
    return "\n".join(lines)


def notes(results, reference=None, real_dir=None):
    """The lines under the table: what the columns mean, why a column is n/a."""
    out = ["LS: loss of separation; runway conflict: landed while another aircraft was on the runway; RE: reference error of successful aircraft. The landing columns are over "
           "successful aircraft (README, \"Metrics\"): to real arrival: mean horizontal distance, within 4 km of "
           "the field, to the real pilots' arrival from the same entry direction to the same runway (median / "
           "p90 over aircraft); flew downwind: 20 s or more on a downwind leg, over entries that are not "
           "straight-ins; established final: the stabilised-approach landing's established run before the "
           "threshold; downwind alt. dev.: mean |altitude - pattern altitude| on the downwind; crossed field "
           "low: crossed the runway's centreline (more than 45 deg to it, within 500 m of the runway's ends) "
           "below pattern altitude + 500 ft before the final; went around: passed low over the threshold "
           "(within 300 m of the centreline, below pattern altitude) one or more times before the landing. "
           "Intervals are 95 % (Wilson for rates, t for means)."]
    if real_dir is None:
        out.append("To real arrival: n/a, no real tracks given (`sorts report ... --real DIR`, DIR holding "
                   "arrival_from_<DIR>_to_<RWY>.csv).")
    else:
        out.append("Real arrivals: %s%s." % (real_dir, "" if reference is None else
                                             "; their row is each real arrival judged like the landings "
                                             "(tracks that end before the threshold continued to it)"))
        spread = (reference or {}).get("real_distance_km") or {}
        if spread.get("n"):
            out.append("The real pilots' to real arrival is their own spread: each real arrival's distance to "
                       "the other runway's real arrival of the same picture (its entry direction and track turned "
                       "onto this runway's final; %d of %d have one), i.e. what two pilots flying the same approach "
                       "keep between them." % (spread["n"], reference["landed"]))
    for m in results:
        if m.get("departing_aircraft"):
            dep, wrong = m["departure_success_rate"], (m.get("wrong_exit_rate") or {}).get("count", 0)
            out.append("%s: departures left through their exit sector in %s %% (%d of %d; %d wrong exit); success "
                       "and the other rates count arrivals and departures together, the landing columns arrivals "
                       "only." % (m["_dir"], _pct(dep), dep["count"], m["departing_aircraft"], wrong))
        failed = (m.get("planner_failed_rate") or {}).get("count", 0)
        if failed:
            out.append("%s: %d aircraft planner_failed (the node flying it died or stopped answering; counted in "
                       "every rate's denominator, not in the table's columns)." % (m["_dir"], failed))
        ended = ["%d %s" % (n, outcome.replace("_", " ")) for outcome, n in
                 ((o, (m.get(metrics.OUTCOME_KEYS[o]) or {}).get("count", 0)) for o in metrics.FDM_OUTCOMES) if n]
        if ended:
            out.append("%s: the flight dynamics ended %s (counted in every rate's denominator, not in the table's "
                       "columns)." % (m["_dir"], ", ".join(ended)))
        a = m.get("_approach")
        if a is None:
            out.append("%s: no tracks of successful aircraft, landing columns n/a." % m["_dir"])
        elif a["lands_by_definition"] < a["landed"]:
            out.append("%s: %d of %d successful tracks do not land by the stabilised-approach definition "
                       "(runs judged by the older goal region end before the threshold): no established final "
                       "for them." % (
                           m["_dir"], a["landed"] - a["lands_by_definition"], a["landed"]))
        if a is not None and real_dir is not None and a["real_distance_km"]["n"] < a["landed"]:
            out.append("%s: %d of %d successful aircraft without a distance to the real arrival (no real arrival "
                       "for their entry and runway, or no sample within 4 km)." % (
                           m["_dir"], a["landed"] - a["real_distance_km"]["n"], a["landed"]))
    return out


def bars(results, png):
    from sorts.viz import plots

    plt = plots.plt
    planners = sorted({m["planner"] for m in results})
    agents = sorted({m["agents"] for m in results})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    width = 0.8 / max(len(planners), 1)
    for ax, key, label in ((axes[0], "success_rate", "success %"), (axes[1], "los_rate", "loss of separation %")):
        for k, planner in enumerate(planners):
            xs, ys, err = [], [], [[], []]
            for i, n in enumerate(agents):
                m = next((m for m in results if m["planner"] == planner and m["agents"] == n), None)
                if m is None or m[key]["value"] is None:
                    continue
                v, (lo, hi) = 100 * m[key]["value"], m[key]["ci95"]
                xs.append(i + (k - (len(planners) - 1) / 2) * width)
                ys.append(v)
                # Rounding can put an interval end a hair inside the value.
                err[0].append(max(0.0, v - 100 * lo))
                err[1].append(max(0.0, 100 * hi - v))
            ax.bar(xs, ys, width, yerr=err, capsize=3, label=planner)
        if key == "success_rate":
            # Over the SoRTS bar where there is one.
            shift = (planners.index("sorts") - (len(planners) - 1) / 2) * width if "sorts" in planners else 0.0
            paper = [(i + shift, PAPER[("sorts", n)]["success"]) for i, n in enumerate(agents)
                     if ("sorts", n) in PAPER]
            if paper:
                ax.plot([p[0] for p in paper], [p[1] for p in paper], "k*", ms=10, label="paper (SoRTS)")
        ax.set_xticks(range(len(agents)))
        ax.set_xticklabels(["%d aircraft" % n for n in agents])
        ax.set_ylabel(label)
        ax.set_ylim(0, 105)
        ax.grid(axis="y", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("self-play, 95 % intervals")
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)


PILOT_COLUMNS = ("agents", "pilots", "algorithm", "episodes", "success %", "LS %", "pilots landed %", "pilots LS %",
                 "pilots timeout %", "pilot delay s (median / p90)", "pilot extra distance km (median)",
                 "go-arounds caused per pilot")


def pilots_table(results):
    """Folders run with reactive pilot-model aircraft (self_play humans:=K):
    the autonomous aircraft's success and LS, how the pilots fared, and how
    much they were disturbed against flying alone; None when there are none."""
    rows = [m for m in results if m.get("humans") and m.get("pilots")]
    if not rows:
        return None
    lines = [_row(PILOT_COLUMNS), _row(["---"] * len(PILOT_COLUMNS))]
    for m in rows:
        h = m["pilots"]
        delay, extra = h.get("delay_s") or {}, h.get("extra_distance_m") or {}
        per = h.get("go_arounds_caused", {}).get("per_aircraft")
        lines.append(_row(
            ["%d" % m["agents"], "%d" % m["humans"], m["planner"], "%d" % m["episodes"], _pct(m["success_rate"]),
             _pct(m["los_rate"]), _pct(h.get("success_rate")), _pct(h.get("los_rate")), _pct(h.get("timeout_rate")),
             "n/a" if delay.get("median") is None else "%.0f / %.0f" % (delay["median"], delay["p90"]),
             "n/a" if extra.get("median") is None else "%.2f" % (extra["median"] / 1000.0),
             "n/a" if per is None else "%.2f" % per]))
    return "\n".join(lines)


TRACKING_COLUMNS = ("agents", "algorithm", "condition", "episodes", "commands",
                    "10 s prediction error m (median / p95)", "cross-track m (median / p95)",
                    "along-track m (median / p95)", "closest approach m (min)")


def tracking_table(results):
    """How the commanded primitives were flown (`m["_tracking"]`,
    primitive_tracking.summarise) and the closest two aircraft came, per
    folder; None when no folder has LCM logs."""
    if not any(m.get("_tracking") for m in results):
        return None
    lines = [_row(TRACKING_COLUMNS), _row(["---"] * len(TRACKING_COLUMNS))]
    for m in results:
        t = m.get("_tracking") or {}
        closest = m.get("_closest_m")
        lines.append(_row(["%d" % m["agents"], m["planner"], condition(m), "%d" % t.get("episodes", 0),
                           "%d" % t.get("commands", 0), _median_and(t.get("error_m"), "p95", "%.1f"),
                           _median_and(t.get("cross_track_m"), "p95", "%.1f"),
                           _median_and(t.get("along_track_m"), "p95", "%.1f"), "n/a" if closest is None else "%.0f" % closest]))
    return "\n".join(lines)


TRACKING_NOTE = ("Primitive tracking (README, \"Metrics\"): at each decision an aircraft's commanded primitive is "
                 "placed at its pose in the decision picture; at its next decision picture the aircraft is compared "
                 "with where the primitive said it would be: the distance (the tree's prediction error over one "
                 "decision period), its part off the primitive's ground path (cross-track) and along it (ahead or "
                 "behind its schedule, mostly speed changes no aeroplane makes at once). Closest approach: the "
                 "smallest distance between two aircraft in any episode.")


def _closest(folder):
    """The smallest closest approach of any episode of a results folder (None without one)."""
    path = os.path.join(folder, "episodes.csv")
    try:
        rows = results_store.read_rows(path, results_store.COLUMNS, results_store.NUMERIC, results_store.INTEGER)
    except (OSError, ValueError):
        return None
    values = [r["closest_approach_m"] for r in rows if r.get("closest_approach_m") is not None]
    return min(values) if values else None


def json_path(out_md):
    """Where write() puts the figures as JSON: beside the markdown, .json."""
    return os.path.splitext(out_md)[0] + ".json"


def write(dirs, out_md, real=None):
    """The report of experiment folders `dirs` into `out_md` (markdown), a PNG
    and a JSON file beside it; `real`: a folder of real arrivals
    (arrival_from_<DIR>_to_<RWY>.csv) or None. A bad `real` folder raises
    (FileNotFoundError, ValueError) before anything is written. Returns
    (markdown text, PNG path)."""
    from sorts.maps import airport, primitives
    from sorts.experiments import pattern_conformance, primitive_tracking

    model = airport.load()
    library = primitives.load_library()
    arrivals = pattern_conformance.load_real_arrivals(model, real) if real is not None else None
    results = load(dirs)
    for m in results:
        m["_approach"] = pattern_conformance.summarise(model, m["_dir"], arrivals, per_aircraft=True)
        m["_tracking"] = primitive_tracking.summarise(library, m["_dir"])
        m["_closest_m"] = _closest(m["_dir"])
    reference = pattern_conformance.reference_row(model, arrivals, per_track=True) if arrivals else None
    text = ("# Self-play results\n\n" + table(results, reference) + "\n\n"
            + "\n".join(notes(results, reference, real)) + "\n")
    tracking = tracking_table(results)
    if tracking is not None:
        skipped = ["%s: %d LCM log%s without pictures, skipped: %s." % (
            m["_dir"], len(m["_tracking"]["unreadable"]), "" if len(m["_tracking"]["unreadable"]) == 1 else "s",
            ", ".join(m["_tracking"]["unreadable"])) for m in results if (m["_tracking"] or {}).get("unreadable")]
        text += "\n## Primitive tracking\n\n" + tracking + "\n\n" + "\n".join([TRACKING_NOTE] + skipped) + "\n"
    pilots = pilots_table(results)
    if pilots is not None:
        text += ("\n## Pilots in the loop\n\n" + pilots + "\n\nPilots: reactive pilot-model aircraft flying with the "
                 "autonomous ones (success and LS are the autonomous aircraft's). Delay and extra distance: against "
                 "the same pilot flying the same scenario alone, for pilots that landed both times; go-arounds "
                 "caused: with traffic less alone.\n")
    os.makedirs(os.path.dirname(os.path.abspath(out_md)), exist_ok=True)
    with open(out_md, "w") as f:
        f.write(text)
    folders = []
    for m in results:
        entry = {k: v for k, v in m.items() if not k.startswith("_")}
        entry.update({"dir": m["_dir"], "approach": m["_approach"], "condition": condition(m),
                      "primitive_tracking": m["_tracking"], "closest_approach_min_m": m["_closest_m"]})
        folders.append(entry)
    with open(json_path(out_md), "w") as f:
        json.dump({"folders": folders, "real_dir": real, "real_pilots": reference}, f, indent=1, sort_keys=True)
    png = os.path.splitext(out_md)[0] + ".png"
    bars(results, png)
    return text, png
