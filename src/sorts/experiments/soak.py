"""The soak: one long self-play run watched from outside, for leaks and drift.

``run`` starts ``roslaunch sorts self_play.launch`` on its own ROS master
port (the episodes in OUT/run, an ordinary self-play folder) and, as each
episode ends (a new episode in OUT/run/episodes.csv), records

- every node's resident memory (VmRSS of the process behind each node the
  master knows, its pid asked over the node's own XML-RPC API), in
  OUT/memory.csv (MEMORY_COLUMNS); a node whose pid changes was restarted;
- the episode's decision times, intent fallbacks and outcomes (from its
  rows) and the simulator's last /flight_sim/status of that episode
  (lockstep deadline misses, late answers, judge misses, real-time factor),
  in OUT/episodes.csv (EPISODE_COLUMNS);

prints one line per episode, and keeps OUT/soak.json (``summarise``) up to
date. Growth is measured from the end of the warm-up episodes (caches,
torch's allocator and the planners' node pools fill during the first ones)
to the last episode.
"""

import csv
import json
import os
import signal
import statistics
import subprocess
import threading
import time

MEMORY_COLUMNS = ["episode", "wall_s", "node", "pid", "rss_mb"]
EPISODE_COLUMNS = ["episode", "wall_s", "sim_s", "real_time_factor", "decision_ms_median", "decision_ms_p95",
                   "deadline_misses", "late_answers", "judge_misses", "intent_fallbacks", "outcomes"]
CALLER = "/sorts_soak"


def rss_mb(pid):
    """Resident memory [MB] of a process (Linux /proc), None when it is gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def node_pids(master):
    """{node name: pid} of every node registered with `master` (a
    rosgraph.Master) that answers; roslaunch's own and this tool's left out."""
    from sorts.experiments.sim_episode import node_pid

    pubs, subs, srvs = master.getSystemState()
    names = {n for _, nodes in list(pubs) + list(subs) + list(srvs) for n in nodes}
    out = {}
    for name in sorted(names):
        if name.startswith("/roslaunch") or name.startswith(CALLER):
            continue
        try:
            out[name] = node_pid(master.lookupNode(name), CALLER)
        except Exception:  # a node that just died, is not up yet or does not answer: next time
            continue
    return out


class StatusWatch:
    """/flight_sim/status in blocks, one per simulator run between resets (a
    block ends when sim time drops); each block keeps its last message. The
    simulator is held (publishes nothing) between episodes, so an episode's
    final status is the last message of the block that reached its end time."""

    def __init__(self):
        self.lock = threading.Lock()
        self.blocks = []       # last message of each block, oldest first
        self.used = 0          # blocks before this one were taken or passed over

    def on_status(self, msg):
        with self.lock:
            if self.blocks and msg.sim_time >= self.blocks[-1].sim_time:
                self.blocks[-1] = msg
            else:
                self.blocks.append(msg)

    def take(self, end_time):
        """The final status of the episode that ended at sim time `end_time`:
        the first block not yet taken whose last message reached it (None:
        none, e.g. the status was lost)."""
        with self.lock:
            for k in range(self.used, len(self.blocks)):
                if self.blocks[k].sim_time >= end_time - 1.5:
                    self.used = k + 1
                    return self.blocks[k]
        return None


def summarise(memory, episodes, warmup):
    """soak.json's content from memory.csv and episodes.csv rows (dicts with
    numbers): per node the resident memory after the warm-up and at the end,
    and its growth; restarts; decision times early and late; faults."""
    nodes = {}
    for row in memory:
        nodes.setdefault(row["node"], []).append(row)
    per_node = {}
    for name, rows in sorted(nodes.items()):
        rows.sort(key=lambda r: r["episode"])
        settled = [r for r in rows if r["episode"] >= warmup] or rows[-1:]
        first, last = settled[0], rows[-1]
        per_node[name] = {"rss_mb_after_warmup": first["rss_mb"], "rss_mb_last": last["rss_mb"],
                          "growth_pct": 100.0 * (last["rss_mb"] - first["rss_mb"]) / max(first["rss_mb"], 1e-9),
                          "from_episode": first["episode"], "to_episode": last["episode"],
                          "restarts": len({r["pid"] for r in rows}) - 1}
    latency = [e["decision_ms_median"] for e in episodes if e["decision_ms_median"] is not None]
    rtf = [e["real_time_factor"] for e in episodes if e["real_time_factor"] is not None]
    window = max(1, min(20, len(latency) // 2))
    out = {"episodes": len(episodes), "warmup_episodes": warmup, "nodes": per_node,
           "max_growth_pct": max((n["growth_pct"] for n in per_node.values()), default=None),
           "restarts": sum(n["restarts"] for n in per_node.values()),
           "deadline_misses": sum(e["deadline_misses"] for e in episodes),
           "late_answers": sum(e["late_answers"] for e in episodes),
           "judge_misses": sum(e["judge_misses"] for e in episodes),
           "intent_fallbacks": sum(e["intent_fallbacks"] for e in episodes),
           "real_time_factor_median": (statistics.median(rtf) if rtf else None),
           "decision_ms_median_first": statistics.median(latency[:window]) if latency else None,
           "decision_ms_median_last": statistics.median(latency[-window:]) if latency else None}
    return out


def _episode_rows(path):
    """{episode: [rows]} of a self-play episodes.csv (an absent file: {});
    a last line still being written is left for the next read."""
    if not os.path.isfile(path):
        return {}
    with open(path, newline="") as f:
        text = f.read()
    complete = text[:text.rfind("\n") + 1]
    out = {}
    for row in csv.DictReader(complete.splitlines()):
        out.setdefault(int(row["episode"]), []).append(row)
    return out


def _number(text):
    return None if text in ("", None) else float(text)


def _append(path, columns, rows):
    new = not os.path.isfile(path)
    with open(path, "a", newline="") as f:
        writer = csv.DictWriter(f, columns)
        if new:
            writer.writeheader()
        writer.writerows(rows)


def _stop(proc):
    """One SIGINT to the launch's process group (roslaunch shuts its nodes
    down in order), then SIGKILL to the group if it has not ended in 60 s."""
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=60)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    except ProcessLookupError:
        pass


def run(out, episodes, agents, planner="sorts", seed=1, port=11511, launch_args=(), warmup=20, log=print):
    """The soak (see the module text); returns soak.json's content."""
    import rosgraph
    import rospy

    from sorts.msg import SimStatus

    if os.path.exists(os.path.join(out, "memory.csv")):
        raise ValueError("%s holds a soak already (memory.csv): use another --out" % out)
    out = os.path.abspath(out)
    os.makedirs(out, exist_ok=True)
    folder = os.path.join(out, "run")
    uri = "http://localhost:%d" % port
    env = dict(os.environ, ROS_MASTER_URI=uri)
    argv = ["roslaunch", "-p", str(port), "sorts", "self_play.launch", "planner:=%s" % planner,
            "agents:=%d" % agents, "episodes:=%d" % episodes, "seed:=%d" % seed, "out:=%s" % folder]
    argv += list(launch_args)
    log("soak: %s (log: %s/roslaunch.log)" % (" ".join(argv), out))
    with open(os.path.join(out, "roslaunch.log"), "a") as logf:
        # Its own process group: roslaunch, the master and the nodes are stopped together.
        proc = subprocess.Popen(argv, env=env, stdout=logf, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        os.environ["ROS_MASTER_URI"] = uri          # this process's node talks to the run's master
        master = rosgraph.Master(CALLER, master_uri=uri)
        deadline = time.monotonic() + 120.0
        while not rosgraph.is_master_online(uri):
            if proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError("roslaunch did not bring up a ROS master on port %d (see %s/roslaunch.log)"
                                   % (port, out))
            time.sleep(0.5)
        rospy.init_node(CALLER.lstrip("/"), disable_signals=True)
        watch = StatusWatch()
        rospy.Subscriber("/flight_sim/status", SimStatus, watch.on_status, queue_size=100)
        start = time.monotonic()
        seen, memory, rows_out = set(), [], []
        while True:
            ended = proc.poll() is not None                 # read once more after roslaunch ends
            done = _episode_rows(os.path.join(folder, "episodes.csv"))
            for index in sorted(set(done) - seen):
                seen.add(index)
                wall = time.monotonic() - start
                pids = node_pids(master)
                for name, pid in pids.items():
                    rss = rss_mb(pid)
                    if rss is not None:
                        memory.append({"episode": index, "wall_s": round(wall, 1), "node": name, "pid": pid,
                                       "rss_mb": round(rss, 2)})
                rows = done[index]
                status = watch.take(max((_number(r["time_s"]) or 0.0) for r in rows))
                med = [v for v in (_number(r["decision_ms_median"]) for r in rows) if v is not None]
                p95 = [v for v in (_number(r["decision_ms_p95"]) for r in rows) if v is not None]
                row = {"episode": index, "wall_s": round(wall, 1),
                       "sim_s": status.sim_time if status else None,
                       "real_time_factor": round(status.real_time_factor, 2) if status else None,
                       "decision_ms_median": statistics.median(med) if med else None,
                       "decision_ms_p95": max(p95) if p95 else None,
                       "deadline_misses": sum(status.deadline_misses) if status else 0,
                       "late_answers": sum(status.late_answers) if status else 0,
                       "judge_misses": status.judge_misses if status else 0,
                       "intent_fallbacks": sum(int(r["intent_fallbacks"] or 0) for r in rows),
                       "outcomes": " ".join(r["outcome"] for r in rows)}
                rows_out.append(row)
                _append(os.path.join(out, "memory.csv"), MEMORY_COLUMNS,
                        [m for m in memory if m["episode"] == index])
                _append(os.path.join(out, "episodes.csv"), EPISODE_COLUMNS, [row])
                summary = summarise(memory, rows_out, warmup)
                tmp = os.path.join(out, "soak.json.tmp")
                with open(tmp, "w") as f:
                    json.dump(summary, f, indent=2, sort_keys=True)
                os.replace(tmp, os.path.join(out, "soak.json"))
                log("[soak %d/%d] %s | rss %s | decision %s ms | misses %d | rtf %s | growth so far %s" % (
                    index + 1, episodes, row["outcomes"],
                    ", ".join("%s %.0f MB" % (n.strip("/").split("/")[0], m["rss_mb"])
                              for n, m in sorted(((m["node"], m) for m in memory if m["episode"] == index))),
                    "-" if row["decision_ms_median"] is None else "%.0f" % row["decision_ms_median"],
                    row["deadline_misses"], row["real_time_factor"],
                    "-" if summary["max_growth_pct"] is None else "%.1f %%" % summary["max_growth_pct"]))
            if ended:
                break
            time.sleep(1.0)
    except KeyboardInterrupt:
        log("soak: interrupted; what was measured is in %s" % out)
        raise
    finally:
        _stop(proc)
        rospy.signal_shutdown("soak finished")
    if len(seen) < episodes:
        raise RuntimeError("the run ended after %d of %d episodes (see %s/roslaunch.log)" % (len(seen), episodes, out))
    with open(os.path.join(out, "soak.json")) as f:
        return json.load(f)
