"""How much faster than real time the simulator runs (no planner): N
aircraft flying primitives, re-commanded every 10 s like a planner would.
A benchmark, not a test: it prints figures."""

import time

import numpy as np

from sorts.maps import airport, primitives
from sorts.sim import simulator
from sorts.sim.flight_dynamics import KT


def run(num_aircraft, sim_seconds=300.0, seed=0):
    library, model = primitives.load_library(), airport.load()
    sim = simulator.Simulator(library, model)
    rng = np.random.default_rng(seed)
    for i in range(num_aircraft):
        bearing = 2 * np.pi * i / num_aircraft
        p = model.spawn_point(bearing)
        sim.spawn(i, simulator.AUTONOMOUS, [p[0], p[1], model.pattern_altitude_msl()], bearing + np.pi, 80 * KT)
    start = time.perf_counter()
    while sim.time < sim_seconds:
        for i in range(num_aircraft):
            sim.command_primitive(i, int(rng.integers(library.size)))
        sim.advance(10.0)
    wall = time.perf_counter() - start
    return {"aircraft": num_aircraft, "sim_seconds": sim.time, "wall_seconds": wall,
            "real_time_factor": sim.time / wall, "step_hz": 1.0 / sim.dt}


def bench(counts=(2, 4, 16), sim_seconds=300.0):
    return {"benchmark": "simulator core, no planner", "results": [run(n, sim_seconds) for n in counts]}
