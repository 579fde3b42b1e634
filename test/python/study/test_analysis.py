"""The user study's records and statistics: a synthetic study with known
effects is recovered (baseline rated lower, SoRTS and human alike,
trustworthy following predictability), a study without effects shows none,
records are append-only and checked."""
import csv
import json

import pytest

from sorts import cli
from sorts.study import analysis, records, synthetic


@pytest.fixture(scope="module")
def known(tmp_path_factory):
    folder = tmp_path_factory.mktemp("study")
    synthetic.write(str(folder), participants=26, seed=1)
    return folder, analysis.analyze(str(folder))


def _posthoc(entry, a, b):
    return next(x for x in entry["posthoc"] if {x["a"], x["b"]} == {a, b})


def test_the_analysis_recovers_the_planted_effects(known):
    folder, result = known
    assert result["participants"] == 26 and result["trials"] == 78 and result["left_out"] == []
    for measure in ("navigation_score", "safety_score", "reference_error_km"):
        e = result["anova"][measure]
        assert e["anova"]["p_corrected"] < 0.001, measure
        assert e["means"]["baseline"] < e["means"]["sorts"] if measure != "reference_error_km" else \
            e["means"]["baseline"] > e["means"]["sorts"]
        assert _posthoc(e, "baseline", "sorts")["p_bonferroni"] < 0.01
        assert _posthoc(e, "baseline", "human")["p_bonferroni"] < 0.01
        assert _posthoc(e, "human", "sorts")["p_bonferroni"] > 0.05        # alike: not told apart
    corr = result["correlations"]
    assert corr["trustworthy"]["predictable"]["r"] > 0.5 and corr["trustworthy"]["predictable"]["p"] < 0.001
    assert corr["human_like"]["smoothness"]["r"] > 0.5
    assert corr["trustworthy"]["abrupt"]["r"] < 0.0                        # worded negatively
    text = (folder / "analysis.md").read_text()
    assert "| navigation score |" in text and "human-sorts 1.000" in text
    assert json.loads((folder / "analysis.json").read_text())["trials"] == 78
    assert (folder / "boxplots.png").stat().st_size > 10000


def test_a_study_without_effects_shows_none(tmp_path):
    synthetic.write(str(tmp_path), participants=26, seed=3, quality={"baseline": 0.0})
    result = analysis.analyze(str(tmp_path))
    assert result["anova"]["navigation_score"]["anova"]["p_corrected"] > 0.05
    assert result["anova"]["safety_score"]["anova"]["p_corrected"] > 0.05


def test_participants_without_all_three_second_pilots_are_left_out_and_said_so(tmp_path):
    rows = synthetic.rows(participants=8, seed=2)
    rows = [r for r in rows if not (r["participant"] == "P03" and r["second_pilot"] == "sorts")]
    records.append(str(tmp_path), rows)
    result = analysis.analyze(str(tmp_path))
    assert result["left_out"] == ["P03"] and result["anova"]["navigation_score"]["participants"] == 7
    assert "Left out of the ANOVA" in (tmp_path / "analysis.md").read_text()


def test_records_are_appended_never_rewritten_and_checked(tmp_path):
    first = synthetic.rows(participants=2, seed=1)
    records.append(str(tmp_path), first)
    records.append(str(tmp_path), synthetic.rows(participants=1, seed=9))
    loaded = records.load(str(tmp_path))
    assert len(loaded) == 9 and [r["participant"] for r in loaded[:6]] == [r["participant"] for r in first]
    bad = dict(first[0], comfort=6)
    with pytest.raises(ValueError, match="rating comfort must be 1-5, not 6"):
        records.append(str(tmp_path), [bad])
    assert len(records.load(str(tmp_path))) == 9                              # nothing written
    path = tmp_path / "trials.csv"
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, records.TRIAL_COLUMNS)
        w.writerow({k: ("" if v is None else v) for k, v in dict(first[0], second_pilot="robot").items()})
    with pytest.raises(ValueError, match=r"trials.csv, row 11: second_pilot 'robot'"):
        records.load(str(tmp_path))


def test_cli_analyze_and_bad_folders(tmp_path, capsys):
    assert cli.main(["study", "synthesize", "--out", str(tmp_path / "s"), "--participants", "6"]) == 0
    assert cli.main(["study", "analyze", str(tmp_path / "s"), "--out", str(tmp_path / "a")]) == 0
    assert (tmp_path / "a" / "analysis.md").is_file()
    assert "navigation_score" in capsys.readouterr().out
    assert cli.main(["study", "analyze", str(tmp_path / "none")]) == 1
    assert "no such study file" in capsys.readouterr().err
