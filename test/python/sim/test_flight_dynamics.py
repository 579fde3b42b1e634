"""Fixed-wing point-mass dynamics and the primitive-tracking autopilot."""
import numpy as np
import pytest

from sorts.sim.autopilot import PrimitiveReference, track
from sorts.sim.flight_dynamics import KT, AircraftParams, FlightDynamics, FleetState, Wind

DT = 0.05  # 20 Hz


def fly(dynamics, state, commands, seconds):
    for _ in range(int(round(seconds / DT))):
        dynamics.step(state, *[np.full(len(state), c) for c in commands], DT)
    return state


def one(airspeed=80 * KT, heading=0.0, z=1000.0):
    state = FleetState.empty()
    state.append([0.0, 0.0, z], heading, airspeed)
    return state


def test_coordinated_turn_rate():
    dyn = FlightDynamics()
    state = fly(dyn, one(), (80 * KT, np.radians(30), 0.0), 10.0)
    h0 = state.heading[0]
    fly(dyn, state, (80 * KT, np.radians(30), 0.0), 1.0)
    rate = (state.heading[0] - h0) / 1.0
    assert rate == pytest.approx(9.81 * np.tan(np.radians(30)) / (80 * KT), rel=0.01)
    assert rate > 0  # positive bank turns left (counter-clockwise)


def test_roll_is_rate_limited_and_first_order():
    dyn = FlightDynamics()
    state = one()
    fly(dyn, state, (80 * KT, np.radians(30), 0.0), 0.5)
    assert state.bank[0] <= np.radians(25) * 0.5 + 1e-9       # roll-rate limit
    fly(dyn, state, (80 * KT, np.radians(30), 0.0), 4.0)
    assert state.bank[0] == pytest.approx(np.radians(30), abs=np.radians(0.5))


def test_speed_envelope_and_commands_clamped():
    dyn = FlightDynamics()
    p = dyn.params
    fast = fly(dyn, one(), (300 * KT, 0.0, 0.0), 120.0)
    assert fast.airspeed[0] == pytest.approx(p.max_speed, abs=0.5)
    slow = fly(dyn, one(), (10 * KT, np.radians(80), -50.0), 120.0)
    assert slow.airspeed[0] >= p.stall_speed
    assert slow.airspeed[0] == pytest.approx(p.min_speed, abs=0.5)
    assert abs(slow.bank[0]) <= p.max_bank + 1e-9
    assert slow.vertical_rate[0] >= -p.max_descent_rate - 1e-9
    # Acceleration is finite: 60 -> 120 kt takes tens of seconds, not one step.
    accel = fly(dyn, one(60 * KT), (120 * KT, 0.0, 0.0), 5.0)
    assert accel.airspeed[0] == pytest.approx(60 * KT + p.max_acceleration * 5.0, abs=0.2)


def test_wind_makes_ground_track_differ_from_heading():
    dyn = FlightDynamics(wind=Wind(steady=[0.0, 10.0, 0.0]))
    state = fly(dyn, one(), (80 * KT, 0.0, 0.0), 20.0)
    assert state.heading[0] == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(state.position[0, :2], [80 * KT * 20.0, 10.0 * 20.0], atol=1e-6)
    np.testing.assert_allclose(state.ground_velocity[0], [80 * KT, 10.0, 0.0], atol=1e-9)


def test_climb_and_floor_at_field_elevation():
    dyn = FlightDynamics(floor=380.0)
    state = one(z=500.0)
    fly(dyn, state, (70 * KT, 0.0, 500 * 0.3048 / 60), 30.0)
    assert state.position[0, 2] > 500.0 + 60.0
    fly(dyn, state, (70 * KT, 0.0, -7.0), 120.0)
    assert state.position[0, 2] == 380.0 and state.on_ground[0]


def test_gusts_are_deterministic_for_a_seed():
    def run(seed):
        dyn = FlightDynamics(wind=Wind(steady=[3.0, 0.0, 0.0], gust_std=2.0, seed=seed))
        return fly(dyn, one(), (80 * KT, 0.1, 0.0), 30.0).position.copy()
    np.testing.assert_array_equal(run(4), run(4))
    assert np.abs(run(4) - run(5)).max() > 1.0


def test_fleet_add_remove():
    state = FleetState.empty()
    for i in range(3):
        state.append([i * 100.0, 0.0, 700.0], 0.0, 80 * KT)
    state.remove(1)
    assert len(state) == 2 and state.position[1, 0] == 200.0


def fly_primitive(library, primitive_id, wind=(0.0, 0.0, 0.0), track_ground_path=True, heading=0.3):
    spec = library.spec(primitive_id)
    dyn = FlightDynamics(wind=Wind(steady=wind))
    state = one(spec.airspeed, heading=heading)
    ref = PrimitiveReference.from_library(library, primitive_id, state.position[0], heading, 0.0,
                                          track_ground_path)
    worst_cross, t = 0.0, 0.0
    for _ in range(int(round(ref.duration / DT))):
        commands = track(ref, state.position[0], state.ground_velocity[0], t)
        dyn.step(state, *[np.array([c]) for c in commands], DT)
        t += DT
        worst_cross = max(worst_cross, ref.cross_track_error(state.position[0, :2]))
    return np.linalg.norm(state.position[0] - ref.path[:, -1]), worst_cross


def test_autopilot_follows_primitives_within_50m_without_wind(library):
    errors = [fly_primitive(library, i)[0] for i in range(0, library.size, 5)]
    print("largest 20 s position error without wind: %.1f m" % max(errors))
    assert max(errors) < 50.0


def test_autopilot_compensates_crosswind_drift(library):
    ids = [i for i in range(0, library.size, 3) if abs(library.spec(i).bank) <= np.radians(15)]
    worst = max(fly_primitive(library, i, wind=(0.0, 10.0, 0.0))[1] for i in ids)
    print("largest cross-track error in a 10 m/s crosswind: %.1f m" % worst)
    assert worst < 50.0
    # Straight and level: with ground-path tracking it ends on the primitive's
    # end point; flying the set-points only, it drifts 10 m/s x 20 s sideways.
    straight = library.id(1, 4, 3)
    tracked, _ = fly_primitive(library, straight, wind=(0.0, 10.0, 0.0))
    drifted, _ = fly_primitive(library, straight, wind=(0.0, 10.0, 0.0), track_ground_path=False)
    assert tracked < 50.0
    assert drifted > 150.0
