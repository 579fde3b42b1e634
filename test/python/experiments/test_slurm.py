"""The sweep on a real SLURM cluster: a one-node cluster (munged, slurmctld,
slurmd) started here, tools/slurm/submit_sweep.sh submits two shards and the
merge job, and the merged table must equal the one a single run gives.
Skipped, with the reason, where the SLURM daemons cannot run (not root, or
slurm-wlm / munge not installed)."""

import csv
import os
import shutil
import socket
import subprocess
import time

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SUBMIT = os.path.join(ROOT, "tools", "slurm", "submit_sweep.sh")
DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scancel")
# A sweep small enough for a test: 2 jobs of one baseline episode, 2 aircraft each.
SWEEP = ["--planners", "baseline", "--agents", "2", "--episodes", "2", "--chunk", "1"]
TIMING_COLUMNS = {"decision_ms_median", "decision_ms_p95"}


def _why_not():
    if os.geteuid() != 0:
        return "the SLURM daemons need root here"
    missing = [d for d in DAEMONS if shutil.which(d) is None and not os.path.exists("/usr/sbin/" + d)]
    if missing:
        return "not installed: %s (Debian: slurm-wlm, munge)" % ", ".join(missing)
    return None


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.5)
    raise AssertionError("timed out waiting for " + what)


@pytest.fixture
def slurm_cluster(tmp_path):
    why = _why_not()
    if why:
        pytest.skip("no one-node SLURM cluster: " + why)
    base = tmp_path / "slurm"
    for d in ("state", "spool", "log", "munge"):
        (base / d).mkdir(parents=True)
    key = base / "munge" / "munge.key"
    key.write_bytes(os.urandom(1024))
    key.chmod(0o400)
    sock = base / "munge" / "munge.sock"
    host = socket.gethostname().split(".")[0]
    conf = base / "slurm.conf"
    conf.write_text("\n".join([
        "ClusterName=sortstest",
        "SlurmctldHost=%s(127.0.0.1)" % host,
        "SlurmctldPort=%d" % _free_port(), "SlurmdPort=%d" % _free_port(),
        "AuthType=auth/munge", "CredType=cred/munge", "AuthInfo=socket=%s" % sock,
        "SlurmUser=root", "SlurmdUser=root",
        "StateSaveLocation=%s" % (base / "state"), "SlurmdSpoolDir=%s" % (base / "spool"),
        "SlurmctldPidFile=%s" % (base / "slurmctld.pid"), "SlurmdPidFile=%s" % (base / "slurmd.pid"),
        "SlurmctldLogFile=%s" % (base / "log" / "slurmctld.log"),
        "SlurmdLogFile=%s" % (base / "log" / "slurmd.log"),
        "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none", "MpiDefault=none",
        "SchedulerType=sched/builtin", "SelectType=select/cons_tres", "SelectTypeParameters=CR_Core",
        "ReturnToService=2", "JobAcctGatherType=jobacct_gather/none",
        "AccountingStorageType=accounting_storage/none",
        "NodeName=%s NodeAddr=127.0.0.1 CPUs=%d RealMemory=1000 State=UNKNOWN" % (host, os.cpu_count() or 2),
        "PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP", ""]))
    # The daemons live in /usr/sbin, which a user's PATH need not hold (_why_not accepts them there).
    env = dict(os.environ, SLURM_CONF=str(conf), PATH=os.environ.get("PATH", "") + ":/usr/sbin:/sbin")
    procs = [subprocess.Popen(["munged", "-F", "-f", "--key-file=%s" % key, "--socket=%s" % sock,
                               "--pid-file=%s" % (base / "munge" / "munged.pid"),
                               "--log-file=%s" % (base / "munge" / "munged.log"),
                               "--seed-file=%s" % (base / "munge" / "seed")], env=env)]
    try:
        _wait(sock.exists, 20, "munged's socket")
        procs.append(subprocess.Popen(["slurmctld", "-D", "-f", str(conf)], env=env))
        procs.append(subprocess.Popen(["slurmd", "-D", "-f", str(conf)], env=env))

        def idle():
            run = subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True, text=True)
            return run.returncode == 0 and run.stdout.strip() == "idle"
        _wait(idle, 60, "the SLURM node to be idle (logs in %s)" % (base / "log"))
        yield env
    finally:
        # Job steps outlive slurmd: cancel every job and wait for the queue to empty first.
        subprocess.run(["scancel", "--full", "--user=root"], env=env, capture_output=True)
        try:
            _wait(lambda: not subprocess.run(["squeue", "-h"], env=env, capture_output=True,
                                             text=True).stdout.strip(), 60, "cancelled jobs to end")
        except AssertionError:
            pass
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def _rows(path):
    with open(path, newline="") as f:
        rows = [{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in csv.DictReader(f)]
    return sorted(rows, key=lambda r: (int(r["episode"]), int(r["aircraft"])))


def _table(report):
    with open(report) as f:
        return [line for line in f if line.startswith("|")]


def test_a_sharded_sweep_on_slurm_gives_the_table_of_one_run(slurm_cluster, tmp_path):
    env = slurm_cluster
    out = tmp_path / "on_slurm"
    # ROS masters away from the default 11311 / 11411 of other runs on this machine.
    submit = subprocess.run([SUBMIT, str(out), "2"] + SWEEP, env=dict(env, SORTS_BASE_PORT="31000"),
                            capture_output=True, text=True)
    assert submit.returncode == 0, submit.stdout + submit.stderr
    assert "merge: job" in submit.stdout
    report = out / "report.md"

    def finished():
        queue = subprocess.run(["squeue", "-h"], env=env, capture_output=True, text=True).stdout.strip()
        return report.exists() or not queue
    _wait(finished, 600, "the shards and the merge job")
    logs = "".join(p.read_text() for p in sorted(out.glob("slurm-*.out")))
    assert report.exists(), "no report from the merge job:\n" + logs
    # Each array task ran one shard of its own.
    shards = sorted(p.name for p in out.glob("shard_*"))
    assert shards == ["shard_0", "shard_1"], shards
    assert (out / "shard_0" / "baseline_2" / "chunk_0000").is_dir()
    assert (out / "shard_1" / "baseline_2" / "chunk_0001").is_dir()

    # The same sweep in one run, on one machine.
    single = tmp_path / "one_run"
    run = subprocess.run(["sorts", "experiments", "run", "--out", str(single), "--workers", "1",
                          "--base-port", "31500"] + SWEEP,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    subprocess.run(["sorts", "report", str(single / "merged"), "--out", str(single / "report.md")], check=True,
                   capture_output=True)
    merged = _rows(out / "merged" / "baseline_2" / "episodes.csv")
    assert len(merged) == 4  # 2 episodes x 2 aircraft
    assert merged == _rows(single / "merged" / "baseline_2" / "episodes.csv")
    assert _table(report) == _table(single / "report.md")


def test_the_submit_script_refuses_bad_arguments(tmp_path):
    for args, message in (([], "usage"), ([str(tmp_path), "0"], "positive integer"),
                          ([str(tmp_path), "2", "--shard", "0/2"], "set per shard"),
                          ([str(tmp_path), "2", "--out=/elsewhere"], "set per shard")):
        run = subprocess.run([SUBMIT] + args, capture_output=True, text=True)
        assert run.returncode == 2 and message in run.stderr, (args, run.stderr)
