"""The user study's statistics, as the paper reports them (with pingouin).

* Repeated-measures correlation (Bakdash & Marusich; ``pingouin.rm_corr``,
  subject = participant) of every questionnaire factor with *trustworthy*
  and with *a human*: R and p, the paper's table.
* Per participant and second pilot: the navigation score (mean of *follows
  FAA* and *smoothness*) and the safety score (mean of *predictable* and
  *comfort*), averaged over that participant's trials with that second
  pilot.
* A one-way repeated-measures ANOVA across the three second pilots
  (``pingouin.rm_anova``, sphericity-corrected p where needed) for each
  score and for the objective measures (reference error, seconds of lost
  separation), with pairwise post-hoc paired t-tests, Bonferroni-corrected
  (``pingouin.pairwise_tests``).
* Box plots per second pilot of both scores, the reference error and the LS
  duration.

Participants who did not fly with all three second pilots are left out of
the ANOVA (a within-subject design needs every cell) and said so.
"""

import json
import math
import os
import warnings

from sorts.study import records

CORRELATED = [r for r in records.RATINGS if r not in records.JUDGEMENTS]
MEASURES = {"navigation_score": "navigation score", "safety_score": "safety score",
            "reference_error_km": "reference error km", "ls_duration_s": "LS duration s"}


def _frame(rows):
    import pandas as pd

    df = pd.DataFrame(rows)
    df["navigation_score"] = (df["follows_faa"] + df["smoothness"]) / 2.0
    df["safety_score"] = (df["predictable"] + df["comfort"]) / 2.0
    return df


def _clean(value):
    try:
        value = float(value)
    except (TypeError, ValueError):
        return None
    return None if not math.isfinite(value) else value


def correlations(df):
    """{judgement: {factor: {"r", "p", "dof"}}} by repeated-measures correlation."""
    import pingouin as pg

    out = {}
    for target in records.JUDGEMENTS:
        out[target] = {}
        for factor in CORRELATED + [j for j in records.JUDGEMENTS if j != target]:
            if df[factor].nunique() < 2 or df[target].nunique() < 2:
                out[target][factor] = {"r": None, "p": None, "dof": None}
                continue
            res = pg.rm_corr(data=df, x=factor, y=target, subject="participant")
            out[target][factor] = {"r": _clean(res["r"].iloc[0]), "p": _clean(res["pval"].iloc[0]),
                                   "dof": int(res["dof"].iloc[0])}
    return out


def anova(df):
    """Per measure: the repeated-measures ANOVA across second pilots and the
    pairwise post-hoc tests, on per-participant means. Returns
    (figures, the participants left out)."""
    import pingouin as pg

    cells = df.groupby(["participant", "second_pilot"], as_index=False)[list(MEASURES)].mean()
    complete = cells.groupby("participant")["second_pilot"].nunique()
    keep = sorted(complete[complete == len(records.SECOND_PILOTS)].index)
    dropped = sorted(set(cells["participant"]) - set(keep))
    cells = cells[cells["participant"].isin(keep)]
    out = {}
    for measure in MEASURES:
        data = cells[["participant", "second_pilot", measure]].dropna()
        counts = data.groupby("participant")["second_pilot"].nunique()
        data = data[data["participant"].isin(counts[counts == len(records.SECOND_PILOTS)].index)]
        means = {p: _clean(data[data["second_pilot"] == p][measure].mean()) if len(data) else None
                 for p in records.SECOND_PILOTS}
        entry = {"participants": int(data["participant"].nunique()), "means": means, "anova": None, "posthoc": []}
        if entry["participants"] >= 3 and data[measure].nunique() > 1:
            a = pg.rm_anova(data=data, dv=measure, within="second_pilot", subject="participant", correction=True)
            row = a.iloc[0]
            # Greenhouse-Geisser when sphericity is violated (Mauchly's test), as pingouin decides.
            violated = "sphericity" in a.columns and not bool(row["sphericity"])
            p_gg = _clean(row["p_GG_corr"]) if "p_GG_corr" in a.columns else None
            entry["anova"] = {"F": _clean(row["F"]), "ddof1": _clean(row["ddof1"]), "ddof2": _clean(row["ddof2"]),
                              "p": _clean(row["p_unc"]), "p_corrected": p_gg if violated else _clean(row["p_unc"]),
                              "sphericity_violated": violated, "ng2": _clean(row["ng2"])}
            with warnings.catch_warnings():
                # Two second pilots alike in every participant (e.g. no LS for either): no t, said as n/a.
                warnings.simplefilter("ignore")
                post = pg.pairwise_tests(data=data, dv=measure, within="second_pilot", subject="participant",
                                         padjust="bonf")
            for _, r in post.iterrows():
                entry["posthoc"].append({"a": r["A"], "b": r["B"], "t": _clean(r["T"]), "p": _clean(r["p_unc"]),
                                         "p_bonferroni": _clean(r["p_corr"]), "hedges_g": _clean(r["hedges"])})
        out[measure] = entry
    return out, dropped


def _p(value):
    return "n/a" if value is None else ("< 0.001" if value < 0.001 else "%.3f" % value)


def _num(value, fmt="%.2f"):
    return "n/a" if value is None else fmt % value


def markdown(result):
    lines = ["# User study analysis", "",
             "%d participants, %d trials (%s)." % (result["participants"], result["trials"], ", ".join(
                 "%s %d" % (p, n) for p, n in result["trials_per_second_pilot"].items())), ""]
    if result["left_out"]:
        lines += ["Left out of the ANOVA (not flown with all three second pilots): %s." % ", ".join(
            result["left_out"]), ""]
    lines += ["## Repeated-measures correlation with the judgements", "",
              "| factor | R (trustworthy) | p | R (a human) | p |", "|---|---|---|---|---|"]
    corr = result["correlations"]
    for factor in CORRELATED + list(records.JUDGEMENTS):
        t = corr["trustworthy"].get(factor)
        h = corr["human_like"].get(factor)
        lines.append("| %s | %s | %s | %s | %s |" % (
            factor, "-" if t is None else _num(t["r"]), "-" if t is None else _p(t["p"]),
            "-" if h is None else _num(h["r"]), "-" if h is None else _p(h["p"])))
    lines += ["", "## Second pilots compared (repeated-measures ANOVA, Bonferroni post-hoc)", "",
              "| measure | human | sorts | baseline | F | p (corrected) | post-hoc p (Bonferroni) |",
              "|---|---|---|---|---|---|---|"]
    for measure, label in MEASURES.items():
        e = result["anova"][measure]
        a = e["anova"]
        post = "; ".join("%s-%s %s" % (x["a"], x["b"], _p(x["p_bonferroni"])) for x in e["posthoc"]) or "n/a"
        lines.append("| %s | %s | %s | %s | %s | %s | %s |" % (
            label, _num(e["means"]["human"]), _num(e["means"]["sorts"]), _num(e["means"]["baseline"]),
            "n/a" if a is None else "%.2f (%g, %g)" % (a["F"], a["ddof1"], a["ddof2"]),
            "n/a" if a is None else _p(a["p_corrected"]), post))
    lines += ["", "Navigation score: mean of follows FAA and smoothness; safety score: mean of predictable and "
              "comfort (1-5), per participant and second pilot. p (corrected): Greenhouse-Geisser where "
              "sphericity is violated, else uncorrected.", "", "![Box plots per second pilot](boxplots.png)", ""]
    return "\n".join(lines)


def boxplots(df, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = df.groupby(["participant", "second_pilot"], as_index=False)[list(MEASURES)].mean()
    fig, axes = plt.subplots(1, len(MEASURES), figsize=(4 * len(MEASURES), 4))
    for ax, (measure, label) in zip(axes, MEASURES.items()):
        data = [cells[cells["second_pilot"] == p][measure].dropna().values for p in records.SECOND_PILOTS]
        ax.boxplot(data, showmeans=True)
        ax.set_xticks(range(1, len(records.SECOND_PILOTS) + 1), records.SECOND_PILOTS)
        ax.set_title(label)
        ax.grid(True, alpha=0.3)
    fig.suptitle("per participant and second pilot")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def analyze(folder, out=None):
    """Analyse a study folder; writes analysis.md, analysis.json and
    boxplots.png into `out` (default: the folder). Returns the figures."""
    with warnings.catch_warnings():
        # pingouin's own use of pandas keywords that pandas 3 deprecates: not the user's concern.
        warnings.filterwarnings("ignore", message="The inplace keyword")
        return _analyze(folder, out)


def _analyze(folder, out):
    rows = records.load(folder)
    df = _frame(rows)
    out = out or folder
    os.makedirs(out, exist_ok=True)
    figures, dropped = anova(df)
    result = {"participants": int(df["participant"].nunique()), "trials": len(df),
              "trials_per_second_pilot": {p: int((df["second_pilot"] == p).sum()) for p in records.SECOND_PILOTS},
              "left_out": [str(p) for p in dropped], "correlations": correlations(df), "anova": figures}
    with open(os.path.join(out, "analysis.json"), "w") as f:
        json.dump(result, f, indent=1, sort_keys=True)
    with open(os.path.join(out, "analysis.md"), "w") as f:
        f.write(markdown(result))
    boxplots(df, os.path.join(out, "boxplots.png"))
    return result
