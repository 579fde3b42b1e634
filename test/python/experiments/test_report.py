"""`sorts report` end to end on a small experiment folder in the real format:
with real arrivals (distance column and the real pilots' row), without them
(what the configuration alone gives), and with bad real folders (an error
message and exit status 1, nothing written)."""
import json

import pytest

from sorts import cli
from test_pattern_conformance import write_folder, write_real


def cells(text, first):
    """The cells of the table row whose second cell is `first`."""
    for line in text.splitlines():
        parts = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and len(parts) > 1 and parts[1] == first:
            return parts
    raise AssertionError("no row %r in\n%s" % (first, text))


def header(text):
    return [c.strip() for c in text.splitlines()[2].strip().strip("|").split("|")]


def column(text, row, name):
    return cells(text, row)[header(text).index(name)]


@pytest.fixture
def run(tmp_path, kbtp):
    write_folder(tmp_path / "sweep" / "sorts_2", kbtp)
    return tmp_path / "sweep"


def test_report_with_real_arrivals_adds_the_distance_and_the_real_pilots_row(tmp_path, run, capsys):
    real = write_real(tmp_path / "real")
    out = tmp_path / "out" / "report.md"
    assert cli.main(["report", str(run), "--out", str(out), "--real", real]) == 0
    text = out.read_text()
    assert text in capsys.readouterr().out  # the table goes to the console as well
    distance = "to real arrival km (median / p90)"
    # One of the two landings has a real arrival for its pair, 300 m off.
    assert column(text, "sorts", distance) == "0.30 / 0.30"
    assert column(text, "sorts", "flew downwind % (pattern entries)").startswith("100.0 [")
    assert column(text, "sorts", "crossed field low %").startswith("0.0 [")
    assert column(text, "sorts", "went around %").startswith("0.0 [")
    assert column(text, "sorts", "success %").startswith("66.7 [")  # the table's own columns stay
    # The real pilots' row: no distance to itself, its own figures (the fake
    # real arrival flies 300 m beside the centreline, so it does not land).
    assert column(text, "real pilots (TrajAir, 1 arrival)", distance) == "-"
    assert column(text, "real pilots (TrajAir, 1 arrival)", "established final km (median)") == "n/a"
    assert "1 of 2 successful aircraft without a distance to the real arrival" in text
    figures = json.loads((tmp_path / "out" / "report.json").read_text())
    (folder,) = figures["folders"]
    assert folder["planner"] == "sorts" and folder["agents"] == 2
    assert folder["approach"]["real_distance_km"]["median"] == pytest.approx(0.30, abs=1e-3)
    assert folder["approach"]["established_final_km"]["n"] == 2
    assert figures["real_pilots"]["landed"] == 1 and figures["real_dir"] == real
    assert (tmp_path / "out" / "report.png").stat().st_size > 5000


def test_report_without_real_arrivals_fills_what_needs_none(tmp_path, run):
    out = tmp_path / "report.md"
    assert cli.main(["report", str(run), "--out", str(out)]) == 0
    text = out.read_text()
    assert column(text, "sorts", "to real arrival km (median / p90)") == "n/a"
    assert "no real tracks given" in text
    assert "real pilots (TrajAir" not in text  # no reference row
    assert column(text, "sorts", "flew downwind % (pattern entries)").startswith("100.0 [")
    assert float(column(text, "sorts", "established final km (median)")) == pytest.approx(3.2, abs=0.1)
    assert column(text, "sorts", "downwind alt. dev. m (median)") == "0"
    assert json.loads((tmp_path / "report.json").read_text())["real_pilots"] is None


@pytest.mark.parametrize("make, message", [
    (lambda d: d / "missing", "is not a folder"),
    (lambda d: d.mkdir() or d, "holds no arrival_from"),
    (lambda d: d.mkdir() or (d / "arrival_from_E_to_26.csv").write_text("x_km,y_km,z_km\n1,2\n") and d,
     "arrival_from_E_to_26.csv"),
])
def test_a_bad_real_folder_is_an_error_message_not_a_traceback(tmp_path, run, capsys, make, message):
    real = make(tmp_path / "real")
    out = tmp_path / "bad" / "report.md"
    assert cli.main(["report", str(run), "--out", str(out), "--real", str(real)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("sorts: error: real tracks: ") and message in err and "Traceback" not in err
    assert not out.exists()


def test_report_adds_the_pilots_table_for_runs_with_pilot_models(tmp_path, run):
    from sorts.experiments import results
    from test_results import human_rows, rows

    config = {"agents": 1, "planner": "sorts", "seed": 1, "scenario": "", "separation_m": 500.0, "runway": "26",
              "compass": False, "max_episode_s": 1200.0, "episodes": 2, "humans": 2, "human_profile": "average"}
    store = results.ResultStore(str(run / "sorts_1_humans"), config)
    store.add_episode(rows(0, ["success"]), human_rows(0, ["success", "success"]))
    store.add_episode(rows(1, ["success"]), human_rows(1, ["success", "loss_of_separation"]))
    store.metrics()
    out = tmp_path / "report.md"
    assert cli.main(["report", str(run), "--out", str(out)]) == 0
    text = out.read_text()
    pilots = text[text.index("## Pilots in the loop"):]
    row = [c.strip() for c in pilots.splitlines()[4].strip().strip("|").split("|")]
    assert row[:4] == ["1", "2", "sorts", "2"]
    assert row[6].startswith("75.0 [") and row[7].startswith("25.0 [")      # 3 of 4 pilots landed, 1 lost it
    assert row[9] == "20 / 20" and row[10] == "1.00" and row[11] == "1.00"
    # The run without pilot models has no row there.
    assert pilots.count("| sorts |") == 1


def condition_sweep(tmp_path, kbtp, name, **metrics):
    """A copy of the fixture's M = 2 SoRTS episodes as the sweep `name`, its metrics.json updated with
    `metrics` (the keys that name a condition); returns the sweep folder."""
    write_folder(tmp_path / name / "sorts_2", kbtp)
    path = tmp_path / name / "sorts_2" / "metrics.json"
    path.write_text(json.dumps({**json.loads(path.read_text()), **metrics}))
    return tmp_path / name


def m2_rows(text):
    """The cells of the report's M = 2 rows."""
    return [[c.strip() for c in line.strip().strip("|").split("|")] for line in text.splitlines()
            if line.startswith("| 2 ")]


def test_runs_of_other_conditions_get_a_condition_column(tmp_path, run, kbtp):
    # The same episodes as if flown in a wind and through ADS-B (#16's conditions).
    sweep = condition_sweep(tmp_path, kbtp, "sweep_wind", wind_kt=10.0, wind_from_deg=80.0, gust_kt=5.0,
                            adsb={"horizontal_sigma_m": 30.0, "drop_probability": 0.05})
    out = tmp_path / "report.md"
    assert cli.main(["report", str(run), str(sweep), "--out", str(out)]) == 0
    text = out.read_text()
    assert header(text)[:3] == ["agents", "algorithm", "condition"]
    rows = m2_rows(text)
    assert [r[2] for r in rows] == ["calm, true state", "wind 080/10 gusts 5, ADS-B 30 m, 5 % lost"]
    figures = json.loads((tmp_path / "report.json").read_text())
    assert [f["condition"] for f in figures["folders"]] == [r[2] for r in rows]
    # Calm runs alone keep the paper's layout.
    assert cli.main(["report", str(run), "--out", str(out)]) == 0
    assert "condition" not in header(out.read_text())


def test_a_calm_run_on_the_other_runway_says_which(tmp_path, run, kbtp):
    # runway:=08 in calm air is a condition of its own; in a wind the wind names the runway.
    sweep = condition_sweep(tmp_path, kbtp, "sweep_08", runway="08")
    out = tmp_path / "report.md"
    assert cli.main(["report", str(run), str(sweep), "--out", str(out)]) == 0
    assert [r[2] for r in m2_rows(out.read_text())] == ["calm, true state", "calm, runway 08"]
    sweep = condition_sweep(tmp_path, kbtp, "sweep_08_wind", runway="08", wind_kt=10.0, wind_from_deg=80.0)
    assert cli.main(["report", str(run), str(sweep), "--out", str(out)]) == 0
    assert "| wind 080/10 |" in out.read_text()


def test_a_run_with_another_planner_constants_file_says_which(tmp_path, run, kbtp):
    # A paired run of the same episodes with planner_config:=FILE is not the default condition.
    sweep = condition_sweep(tmp_path, kbtp, "sweep_tuned", planner_config="/tmp/tuned/planner_speed.yaml")
    out = tmp_path / "report.md"
    assert cli.main(["report", str(run), str(sweep), "--out", str(out)]) == 0
    assert [r[2] for r in m2_rows(out.read_text())] == ["calm, true state", "planner planner_speed.yaml"]


def test_a_run_with_departures_says_so_and_how_they_left(tmp_path, run, kbtp):
    sweep = condition_sweep(tmp_path, kbtp, "sweep_dep", departures=0.34, departing_aircraft=4,
                            departure_success_rate={"value": 0.75, "ci95": [0.3, 0.95], "count": 3},
                            wrong_exit_rate={"value": 0.05, "ci95": [0.0, 0.2], "count": 1})
    out = tmp_path / "report.md"
    assert cli.main(["report", str(run), str(sweep), "--out", str(out)]) == 0
    text = out.read_text()
    assert [r[2] for r in m2_rows(text)] == ["calm, true state", "34 % depart"]
    assert "departures left through their exit sector in 75.0 [30.0, 95.0] % (3 of 4; 1 wrong exit)" in text


def test_report_says_how_the_primitives_were_flown_from_the_logs(tmp_path, run, library, kbtp):
    from test_primitive_tracking import fly_and_log

    out = tmp_path / "report.md"
    assert cli.main(["report", str(run), "--out", str(out)]) == 0
    assert "## Primitive tracking" not in out.read_text()          # no LCM logs: no section
    sequence = [library.id(1, b, r) for b, r in ((4, 3), (6, 2), (4, 2), (2, 3))]
    fly_and_log(library, kbtp, str(run / "sorts_2" / "episodes" / "ep_0000.lcm"), sequence)
    assert cli.main(["report", str(run), "--out", str(out)]) == 0
    text = out.read_text()
    section = text[text.index("## Primitive tracking"):]
    row = [c.strip() for c in section.splitlines()[4].strip().strip("|").split("|")]
    assert row[:5] == ["2", "sorts", "calm, true state", "1", "4"]
    median, p95 = (float(v) for v in row[5].split(" / "))
    assert 0.0 <= median <= p95 < 10.0
    assert float(row[8]) > 0.0                                       # the episodes' closest approach
    entry = json.loads((tmp_path / "report.json").read_text())["folders"][0]
    assert entry["primitive_tracking"]["commands"] == 4
    assert entry["closest_approach_min_m"] == pytest.approx(float(row[8]), abs=0.5)
    # A log without pictures (a truncated file) is skipped and named.
    (run / "sorts_2" / "episodes" / "ep_0001.lcm").write_bytes(b"")
    assert cli.main(["report", str(run), "--out", str(out)]) == 0
    text = out.read_text()
    assert "1 LCM log without pictures, skipped: ep_0001.lcm." in text
    assert cells(text[text.index("## Primitive tracking"):], "sorts")[3:5] == ["1", "4"]
