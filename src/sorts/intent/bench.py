"""``sorts intent bench``: calls per second and amortised time per tree node
through the real ROS service (serialisation, transport and the model).

A roscore and the intent_service node are started when none are running and
stopped afterwards; a service that is already up is measured as it is. Each
case (batch size x aircraft per node) sends the same kind of request a
planner does: nodes with every aircraft's 1 Hz track (10 samples) around the
pattern, movers cycling over the aircraft. The client keeps one persistent
connection, as the planner node does.
"""

import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

from sorts.intent.service_node import SERVICE_NAME

WARM_UP_CALLS = 3


def _request_nodes(batch, aircraft, steps=10):
    from sorts.msg import IntentNode

    nodes = []
    for i in range(batch):
        positions, goals = [], []
        for a in range(aircraft):
            # Spread the aircraft (and the nodes) over a ring around the field.
            bearing = 2 * math.pi * (a + 0.37 * i) / aircraft
            heading = bearing + math.pi / 2
            x0, y0 = 735.0 + 4000.0 * math.cos(bearing), 4000.0 * math.sin(bearing)
            for k in range(steps):
                back = (steps - 1 - k) * 45.0
                positions += [x0 - back * math.cos(heading), y0 - back * math.sin(heading), 700.0 + 3.0 * a]
            goals.append(a % 2)
        nodes.append(IntentNode(ego_index=i % aircraft, num_agents=aircraft, num_steps=steps, dt=1.0,
                                positions=positions, goals=goals, wind=[-2.0, 1.0]))
    return nodes


def _wait_master(timeout):
    import rosgraph

    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if rosgraph.is_master_online():
            return True
        time.sleep(0.2)
    return False


def _stop(proc):
    if proc and proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def run(batch_sizes=(1, 16, 64, 256), aircraft=(2, 4), calls=30, predictor="learned", threads=2, progress=True):
    """The benchmark; returns the JSON-able result."""
    import rosgraph
    import rospy

    from sorts.srv import IntentQuery

    started = []
    log = open(os.devnull, "w")
    try:
        if not rosgraph.is_master_online():
            if not shutil.which("roscore"):
                raise RuntimeError("no ROS master running and no roscore on PATH (source install/setup.bash)")
            started.append(subprocess.Popen(["roscore"], stdout=log, stderr=log))
            if not _wait_master(30.0):
                raise RuntimeError("roscore did not come up within 30 s")
        rospy.init_node("intent_bench", anonymous=True, disable_signals=True)
        own_service = False
        try:
            rospy.wait_for_service(SERVICE_NAME, timeout=0.5)
        except rospy.ROSException:
            own_service = True
            if not shutil.which("rosrun"):
                raise RuntimeError("rosrun is not on PATH (source install/setup.bash)")
            node_log = tempfile.NamedTemporaryFile("w+", prefix="intent_bench_service_", suffix=".log", delete=False)
            started.append(subprocess.Popen(["rosrun", "sorts", "intent_service", "__name:=intent_service_bench",
                                             "_predictor:=%s" % predictor, "_threads:=%d" % threads],
                                            stdout=node_log, stderr=subprocess.STDOUT))
            try:
                rospy.wait_for_service(SERVICE_NAME, timeout=60.0)
            except rospy.ROSException:
                raise RuntimeError("the intent service did not come up within 60 s (its output: %s)"
                                   % node_log.name) from None
        proxy = rospy.ServiceProxy(SERVICE_NAME, IntentQuery, persistent=True)
        cases = []
        for a in aircraft:
            for b in batch_sizes:
                nodes = _request_nodes(b, a)
                for _ in range(WARM_UP_CALLS):
                    res = proxy(nodes=nodes)
                    if not res.ok:
                        raise RuntimeError("the service refused the benchmark request: %s" % res.message)
                start = time.perf_counter()
                for _ in range(calls):
                    proxy(nodes=nodes)
                wall = time.perf_counter() - start
                case = {"aircraft": a, "batch": b, "calls": calls, "calls_per_s": round(calls / wall, 2),
                        "ms_per_call": round(1e3 * wall / calls, 3), "ms_per_node": round(1e3 * wall / (calls * b), 4)}
                cases.append(case)
                if progress:
                    print("[intent bench] %d aircraft, batch %3d: %.1f calls/s, %.3f ms/node"
                          % (a, b, case["calls_per_s"], case["ms_per_node"]), file=sys.stderr, flush=True)
        proxy.close()
        return {"service": SERVICE_NAME, "predictor": predictor if own_service else "(already running)",
                "threads": threads if own_service else None, "cases": cases}
    finally:
        for proc in reversed(started):
            _stop(proc)
        log.close()
