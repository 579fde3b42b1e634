"""The sweep's jobs, shards and merge, and the report table (no ROS needed)."""
import json

import pytest

from sorts import experiments, report, results
from test_results import CONFIG, rows


def test_jobs_and_shards_cover_the_sweep_once():
    all_jobs = experiments.jobs(["sorts", "baseline"], [2, 3, 4], episodes=100, chunk=25)
    assert len(all_jobs) == 2 * 3 * 4
    parts = [experiments.shard(all_jobs, i, 5) for i in range(5)]
    assert sorted(j.name for p in parts for j in p) == sorted(j.name for j in all_jobs)
    assert sum(j.count for j in all_jobs if j.planner == "sorts" and j.agents == 3) == 100
    # Chunk by chunk: the first six jobs are the first chunk of every cell.
    assert {(j.planner, j.agents, j.first) for j in all_jobs[:6]} == {
        (p, n, 0) for p in ("sorts", "baseline") for n in (2, 3, 4)}
    assert experiments.parse_shard("1/4") == (1, 4)
    with pytest.raises(ValueError):
        experiments.parse_shard("4/4")


def test_merge_joins_chunks_and_report_reads_them(tmp_path):
    for first in (0, 2):
        store = results.ResultStore(str(tmp_path / "sweep" / "sorts_2" / ("chunk_%04d" % first)),
                                    dict(CONFIG, first_episode=first, episodes=2))
        for e in (first, first + 1):
            store.add_episode(rows(e, ["success", "success" if e != 3 else "loss_of_separation"]))
        store.metrics()
    (merged,) = experiments.merge([str(tmp_path / "sweep")], str(tmp_path / "merged"))
    m = json.loads((tmp_path / "merged" / "sorts_2" / "metrics.json").read_text())
    assert m["episodes"] == 4 and m["success_rate"]["value"] == pytest.approx(7 / 8)
    text, png = report.write([str(tmp_path / "merged")], str(tmp_path / "report.md"))
    assert "| 2 | sorts | 4 | 87.5 [" in text and "| 96.5 |" in text
    assert (tmp_path / "report.png").stat().st_size > 5000
