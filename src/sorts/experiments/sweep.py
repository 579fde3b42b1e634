"""The paper's self-play sweep: every (planner, number of aircraft), split
into chunks of episodes, run as independent `roslaunch sorts
self_play.launch` jobs, several at once, each with its own ROS master port.

`--shard i/n` keeps every n-th job starting at i, so a cluster job array
(Slurm, Ray) can run the sweep in pieces; `merge` then joins the chunk
folders into one folder per (planner, aircraft), which `sorts report` reads.
Each chunk folder resumes on its own, so a re-run continues where it stopped.

To stop a sweep cleanly, interrupt the runner itself (Ctrl-C, or SIGTERM to
the `sorts experiments run` process): it starts no further job and passes the
interrupt on to the roslaunch jobs it is running. Or create the file
OUT/STOP: running jobs finish their chunk and no new job starts (every runner
sharing OUT, shards included, stops between jobs). The file stays: a run
refuses to start while it exists, so remove it to go on.

Two runs must not share a job: a job whose folder another process is running
(its lock file, ``.running``, is held) or whose ROS master port already has a
listener (another sweep on the same --base-port would join that master, and
the two episode managers and simulators would end each other's episodes)
fails at once with the reason (exit codes BUSY_FOLDER and BUSY_PORT), and its
folder is left as it was.
"""

import csv
import dataclasses
import fcntl
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import threading
import time

from sorts.experiments import results

BASE_PORT = 11411
STOP_FILE = "STOP"
EPISODE_FILE = re.compile(r"ep_(\d+)")  # episodes/ep_NNNN.png, ep_NNNN_tracks.csv, ...
# Exit code of a job the runner did not start because it was told to stop.
NOT_STARTED = None
BUSY_FOLDER = 75   # another process runs this job's folder (EX_TEMPFAIL)
BUSY_PORT = 98     # the job's ROS master port is taken (EADDRINUSE)
LOCK_FILE = ".running"


def port_in_use(port, host="127.0.0.1"):
    """Does something listen on `port` (a ROS master of another run)?"""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.settimeout(0.5)
        return s.connect_ex((host, port)) == 0


@dataclasses.dataclass(frozen=True)
class Job:
    planner: str
    agents: int
    first: int
    count: int

    @property
    def name(self):
        return "%s_%d/chunk_%04d" % (self.planner, self.agents, self.first)


def jobs(planners, agents, episodes, chunk):
    """Every (planner, agents) cell split into chunks, ordered chunk by chunk
    (the first chunk of every cell, then the second, ...), so that a sweep
    stopped part-way, or a shard, still covers every cell of the table."""
    out = []
    for first in range(0, episodes, chunk):
        for planner in planners:
            for n in agents:
                out.append(Job(planner, n, first, min(chunk, episodes - first)))
    return out


def parse_shard(text):
    """'i/n' -> (i, n) with 0 <= i < n."""
    try:
        i, n = (int(v) for v in text.split("/"))
    except ValueError:
        raise ValueError("--shard must look like i/n, e.g. 0/4") from None
    if not 0 <= i < n:
        raise ValueError("--shard i/n needs 0 <= i < n, got %s" % text)
    return i, n


def shard(all_jobs, i, n):
    return all_jobs[i::n]


def _episodes_done(folder):
    path = os.path.join(folder, "episodes.csv")
    if not os.path.isfile(path):
        return 0
    with open(path, newline="") as f:
        return len({row["episode"] for row in csv.DictReader(f)})


def roslaunch_command(job, folder, port, seed, launch_args):
    return ["roslaunch", "-p", str(port), "sorts", "self_play.launch", "planner:=%s" % job.planner,
            "agents:=%d" % job.agents, "episodes:=%d" % job.count, "first_episode:=%d" % job.first,
            "seed:=%d" % seed, "out:=%s" % folder] + list(launch_args)


def run(job_list, out, seed=1, workers=2, launch_args=(), log=print, command=roslaunch_command, base_port=BASE_PORT,
        finished=None, unit="episodes"):
    """Run the jobs, `workers` at a time; returns {job name: exit code}, with
    NOT_STARTED for the jobs left out after a stop (see the module text).
    `command(job, folder, port, seed, launch_args)` gives a job's argv;
    `finished(job, folder)` how many of its job.count `unit` are done
    (default: the episodes in the folder's episodes.csv; other launch jobs,
    e.g. user-study sessions, count their own).
    Worker k's ROS master listens on base_port + 10 k (runs that share a
    machine, e.g. cluster array tasks on one node, need other base ports)."""
    stop_file = os.path.join(out, STOP_FILE)
    if os.path.exists(stop_file):
        raise RuntimeError("%s exists (a sweep was told to stop there): remove it to run" % stop_file)
    pending = list(job_list)
    codes = {}
    running = {}
    lock = threading.Lock()
    stopping = threading.Event()     # no new job starts
    interrupted = threading.Event()  # and the running ones are interrupted
    start = time.monotonic()

    def should_stop():
        if not stopping.is_set() and os.path.exists(stop_file):
            log("%s exists: running jobs finish, no new job starts" % stop_file)
            stopping.set()
        return stopping.is_set()

    def run_job(job, port):
        folder = os.path.abspath(os.path.join(out, job.name))
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, LOCK_FILE), "w") as lockf:
            try:
                fcntl.flock(lockf, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                log("%s: another process is running %s; not starting it twice" % (job.name, folder))
                return BUSY_FOLDER
            if port_in_use(port):
                log("%s: port %d already has a listener (another sweep's ROS master?); give this run another "
                    "--base-port" % (job.name, port))
                return BUSY_PORT
            return launch_job(job, folder, port)   # the lock is held until the job ends

    def launch_job(job, folder, port):
        env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port)
        with open(os.path.join(folder, "roslaunch.log"), "a") as logf:
            proc = subprocess.Popen(command(job, folder, port, seed, launch_args), env=env,
                                    stdout=logf, stderr=subprocess.STDOUT)
            with lock:
                running[job.name] = proc
                if interrupted.is_set():  # the interrupt came while this job was starting
                    proc.send_signal(signal.SIGINT)
            code = proc.wait()
            with lock:
                del running[job.name]
        # roslaunch exits 0 even when a required node died: count what was done.
        done = finished(job, folder) if finished is not None else _episodes_done(folder)
        if code == 0 and done < job.count:
            code = 1
            log("%s: only %d of %d %s finished (see %s/roslaunch.log); re-run to continue"
                % (job.name, done, job.count, unit, folder))
        return code

    def worker(slot):
        port = base_port + 10 * slot
        while True:
            with lock:
                if not pending or should_stop():
                    return
                job = pending.pop(0)
            try:
                code = run_job(job, port)
            except Exception as e:  # e.g. roslaunch not on PATH: the job failed, the others go on
                code = 127
                log("%s: could not run: %s" % (job.name, e))
            with lock:
                codes[job.name] = code
                log("[%s] %s: exit %d (%d/%d jobs, %.0f min)" % (
                    time.strftime("%H:%M:%S"), job.name, code, len(codes), len(job_list),
                    (time.monotonic() - start) / 60.0))

    received = []

    def on_signal(signum, _frame):
        # Only flags here: a handler that took the lock could deadlock when a
        # second signal arrives while the first one holds it.
        received.append(signum)
        stopping.set()
        interrupted.set()

    # Signal handlers can only be set from the main thread (tests may call run elsewhere).
    handlers = {}
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            handlers[sig] = signal.signal(sig, on_signal)
    try:
        threads = [threading.Thread(target=worker, args=(k,), daemon=True) for k in range(max(1, workers))]
        for t in threads:
            t.start()
        forwarded = False
        while any(t.is_alive() for t in threads):
            time.sleep(0.2)
            if interrupted.is_set() and not forwarded:
                forwarded = True
                log("sorts: %s, stopping: no new job starts, running jobs are interrupted "
                    "(re-run the same command to continue)" % signal.Signals(received[0]).name)
                with lock:
                    for proc in running.values():
                        if proc.poll() is None:
                            proc.send_signal(signal.SIGINT)
    finally:
        for sig, handler in handlers.items():
            signal.signal(sig, handler)
    for job in job_list:
        codes.setdefault(job.name, NOT_STARTED)
    return codes


def merge(dirs, out):
    """Join chunk folders (any depth below dirs) into out/<planner>_<agents>/
    (episodes.csv, humans.csv when the chunks have pilot-model aircraft,
    interrupted.csv when any episode was, the episode files, metrics.json)."""
    groups = {}
    target_root = os.path.realpath(out)
    for d in dirs:
        for root, _, files in os.walk(d):
            # The merged folders may sit inside the sweep folder (DIR/merged):
            # they are this merge's output, never one of its parts.
            real = os.path.realpath(root)
            if real == target_root or real.startswith(target_root + os.sep):
                continue
            if "episodes.csv" in files and "config.json" in files:
                with open(os.path.join(root, "config.json")) as f:
                    cfg = json.load(f)
                groups.setdefault((cfg["planner"], cfg["agents"]), []).append((root, cfg))
    merged = []
    for (planner, agents), parts in sorted(groups.items()):
        target = os.path.join(out, "%s_%d" % (planner, agents))
        config = dict(parts[0][1], first_episode=0)
        if os.path.isdir(target):
            shutil.rmtree(target)
        rows, humans, interruptions, seen = [], [], [], set()
        for folder, cfg in sorted(parts):
            with open(os.path.join(folder, "episodes.csv"), newline="") as f:
                mine = [results._parse(r) for r in csv.DictReader(f)]
            # Chunks cover disjoint episodes; should two folders hold the same
            # episode, the first one's rows count, and its files with them.
            taken = {r["episode"] for r in mine} - seen
            rows.extend(r for r in mine if r["episode"] in taken)
            seen |= taken
            pilots = os.path.join(folder, "humans.csv")
            if os.path.isfile(pilots):
                humans.extend(r for r in results.read_rows(pilots, results.HUMAN_COLUMNS, results.HUMAN_NUMERIC,
                                                           results.HUMAN_INTEGER) if r["episode"] in taken)
            interruptions.extend(r for r in results.read_interruptions(folder) if r["episode"] in taken)
            for name in os.listdir(os.path.join(folder, "episodes")):
                match = EPISODE_FILE.match(name)
                if match and int(match.group(1)) not in taken:
                    continue
                os.makedirs(os.path.join(target, "episodes"), exist_ok=True)
                shutil.copy2(os.path.join(folder, "episodes", name), os.path.join(target, "episodes", name))
        config["episodes"] = len({r["episode"] for r in rows})
        store = results.ResultStore(target, config)
        store.add_episode(rows, humans)
        for r in interruptions:
            store.add_interruption(r["episode"], r["attempt"], r["reason"], r["wall_time"])
        store.metrics()
        merged.append(target)
    return merged
