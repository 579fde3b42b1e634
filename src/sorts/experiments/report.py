"""`sorts report DIR...`: the paper's self-play table (agents x algorithm:
success, loss of separation, timeout, reference error) from experiment
folders, beside the paper's published figures, plus bar charts with 95 %
intervals."""

import json
import os

# Published self-play figures (Navarro, Patrikar et al., Table III) that this
# project quotes: SoRTS success rate [%] by number of aircraft. Others: n/a.
PAPER = {("sorts", 2): {"success": 96.5}, ("sorts", 3): {"success": 89.7}, ("sorts", 4): {"success": 71.0}}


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
    return sorted(found, key=lambda m: (m["agents"], m["planner"]))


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


def table(results):
    """The paper's layout plus how the landings were flown (sorts.experiments.pattern_conformance;
    n/a for folders without tracks)."""
    lines = ["| agents | algorithm | episodes | success % | LS % | timeout % | off-track % | RE km (closest) "
             "| RE km (index-aligned) | flew downwind % | final km (median) | paper success % |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in results:
        paper = PAPER.get((m["planner"], m["agents"]), {}).get("success")
        approach = m.get("_approach") or {}
        median = approach.get("final_km_median")
        lines.append("| %d | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            m["agents"], m["planner"], m["episodes"], _pct(m["success_rate"]), _pct(m["los_rate"]),
            _pct(m["timeout_rate"]), _pct(m["offtrack_rate"]), _km(m.get("reference_error_km")),
            _km(m.get("reference_error_aligned_km")), _pct(approach.get("flew_downwind")),
            "%.2f" % median if median is not None else "n/a", "%.1f" % paper if paper is not None else "n/a"))
    return "\n".join(lines)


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


def write(dirs, out_md):
    from sorts.maps import airport
    from sorts.experiments import pattern_conformance

    results = load(dirs)
    model = airport.load()
    for m in results:
        m["_approach"] = pattern_conformance.summarise(model, m["_dir"])
    text = "# Self-play results\n\n" + table(results) + "\n\nLS: loss of separation; RE: reference error of " \
           "successful aircraft; flew downwind: successful aircraft with 20 s or more on a downwind leg; final: " \
           "how far before the threshold they were established on final for good (README, \"Metrics\"). " \
           "Intervals are 95 % (Wilson for rates, t for means).\n"
    os.makedirs(os.path.dirname(os.path.abspath(out_md)), exist_ok=True)
    with open(out_md, "w") as f:
        f.write(text)
    png = os.path.splitext(out_md)[0] + ".png"
    bars(results, png)
    return text, png
