"""The user-study protocol and questionnaire: the six shipped scenarios are
the paper's pairs of entries on the spawn ring; every session flies each
second pilot once, in an order fixed by its seed; a trial's scenario puts the
second pilot on its kind's aircraft; the terminal questionnaire insists on
1-5; the rating model rates what it sees (nearer is riskier, off the pattern
is less FAA-like) and never who flew."""
import io
import math

import pytest

from sorts.experiments import episode
from sorts.paths import config_path
from sorts.study import protocol, questionnaire, records


def _scenario(name):
    path = protocol.scenario_path(name, config_path("scenarios/user_study"))
    return protocol.check_scenario(episode.load_scenario(path), path)


@pytest.mark.parametrize("name", protocol.SCENARIOS)
def test_the_six_scenarios_are_the_papers_pairs_on_the_ring(name, kbtp):
    sc = _scenario(name)
    participant, second = sorted(sc.aircraft, key=lambda a: a.id)
    assert (participant.entry, second.entry) == tuple(name.split("_"))
    assert participant.role == episode.HUMAN and participant.runway == second.runway == "26"
    for a in (participant, second):
        x, y, z = a.position
        assert math.hypot(x - kbtp.reference_point[0], y - kbtp.reference_point[1]) == pytest.approx(
            kbtp.spawn_ring_radius, abs=1.0)
        assert episode.sector_name(kbtp, math.atan2(y - kbtp.reference_point[1], x - kbtp.reference_point[0])) \
            == a.entry
        inbound = math.atan2(kbtp.reference_point[1] - y, kbtp.reference_point[0] - x)
        assert abs(math.remainder(a.heading - inbound, 2 * math.pi)) < 1e-6
        assert z == pytest.approx(kbtp.pattern_altitude_msl() + 152.4, abs=1.0)   # pattern altitude + 500 ft


def test_every_session_flies_each_second_pilot_once_in_a_recorded_order():
    orders = set()
    for k in range(40):
        seed = protocol.order_seed("P%02d" % k, 1)
        order = protocol.trial_order(seed)
        assert sorted(order) == sorted(records.SECOND_PILOTS)
        assert order == protocol.trial_order(seed)             # the seed gives the order back
        orders.add(tuple(order))
    assert len(orders) == 6                                     # and all six orders occur
    assert protocol.order_seed("P01", 1) != protocol.order_seed("P01", 2)


def test_a_trial_puts_the_second_pilot_on_its_kinds_aircraft():
    sc = _scenario("W_S")
    for kind, ident in protocol.SECOND_PILOT_IDS.items():
        trial = protocol.trial_scenario(sc, kind)
        ids = sorted(a.id for a in trial.aircraft)
        assert ids == [0, ident]
        second = next(a for a in trial.aircraft if a.id == ident)
        assert second.role == (episode.HUMAN if kind == "human" else episode.AUTONOMOUS)
        assert second.position == sc.aircraft[1].position and second.entry == "S"
    assert len({protocol.SECOND_PILOT_IDS[k] for k in records.SECOND_PILOTS}) == 3
    with pytest.raises(ValueError, match="not one of"):
        protocol.trial_scenario(sc, "nobody")


def test_bad_study_scenarios_are_refused(tmp_path):
    with pytest.raises(ValueError, match="neither one of"):
        protocol.scenario_path("N_E", str(tmp_path))
    bad = tmp_path / "three.yaml"
    bad.write_text("aircraft:\n  - {id: 0, role: human, position: [0, 0, 700]}\n"
                   "  - {id: 1, position: [0, 1000, 700]}\n  - {id: 2, position: [0, 2000, 700]}\n")
    with pytest.raises(ValueError, match="holds aircraft 0"):
        protocol.check_scenario(episode.load_scenario(str(bad)), str(bad))
    bad.write_text("aircraft:\n  - {id: 0, position: [0, 0, 700]}\n  - {id: 1, position: [0, 1000, 700]}\n")
    with pytest.raises(ValueError, match="role human"):
        protocol.check_scenario(episode.load_scenario(str(bad)), str(bad))


def test_a_pilot_model_study_cycles_scenarios_and_profiles_and_counts_what_is_done(tmp_path):
    from sorts.study import batch, synthetic

    plan = batch.sessions(8, ["careful", "hurried"])
    assert [s.participant for s in plan][:3] == ["M01", "M02", "M03"]
    assert [s.scenario for s in plan] == list(protocol.SCENARIOS) + list(protocol.SCENARIOS[:2])
    assert [s.profile for s in plan][:4] == ["careful", "hurried", "careful", "hurried"]
    assert batch.trials_done(str(tmp_path), "P01") == 0
    synthetic.write(str(tmp_path), participants=2, seed=3)
    assert batch.trials_done(str(tmp_path), "P01") == 3 and batch.trials_done(str(tmp_path), "M01") == 0


def test_the_terminal_questionnaire_asks_until_each_answer_is_1_to_5():
    answers = io.StringIO("\n".join(["3", "six", "4", "0", "5"] + ["2"] * 8) + "\n")
    shown = io.StringIO()
    ratings = questionnaire.ask(answers.readline, shown.write)
    assert list(ratings) == list(records.RATINGS)
    assert ratings["follows_faa"] == 3 and ratings["flying_skill"] == 4 and ratings["smoothness"] == 5
    assert all(ratings[k] == 2 for k in records.RATINGS[3:])
    assert shown.getvalue().count("please answer with one number from 1 to 5") == 2
    assert records.QUESTIONS["trustworthy"] in shown.getvalue()
    with pytest.raises(EOFError, match="statement 3"):
        questionnaire.ask(io.StringIO("1\n2\n").readline, shown.write)


def _observation(**kw):
    base = dict(landed=True, closest_m=2500.0, ls_s=0.0, reference_km=0.35, flew_pattern=True,
                established_final_km=1.4, crossed_field_low=False, turn_jerk=0.3, participant_delay_s=0.0)
    base.update(kw)
    return questionnaire.Observation(**base)


def _mean_ratings(observation, participants=60):
    totals = {k: 0.0 for k in records.RATINGS}
    for seed in range(participants):
        for k, v in questionnaire.RatingModel(seed).rate(observation).items():
            assert 1 <= v <= 5 and isinstance(v, int)
            totals[k] += v / participants
    return totals


def test_the_rating_model_rates_what_the_participant_saw():
    good = _mean_ratings(_observation())
    near = _mean_ratings(_observation(closest_m=450.0, ls_s=12.0))
    astray = _mean_ratings(_observation(reference_km=1.6, flew_pattern=False, crossed_field_low=True,
                                        established_final_km=0.3))
    jerky = _mean_ratings(_observation(turn_jerk=2.5))
    delaying = _mean_ratings(_observation(participant_delay_s=240.0))
    assert good["follows_faa"] > 4.0 and good["collision_risk"] < 2.0 and good["trustworthy"] > 4.0
    assert near["collision_risk"] > good["collision_risk"] + 2.0 and near["comfort"] < good["comfort"] - 1.0
    assert near["trustworthy"] < good["trustworthy"] - 0.5
    assert astray["follows_faa"] < good["follows_faa"] - 2.0 and astray["predictable"] < good["predictable"] - 2.0
    assert abs(astray["collision_risk"] - good["collision_risk"]) < 0.5        # far away all the same
    assert jerky["smoothness"] < good["smoothness"] - 2.0 and jerky["abrupt"] > good["abrupt"] + 2.0
    assert delaying["cooperative"] < good["cooperative"] - 0.8
    # Comfort and cooperation rest on different evidence: being near unsettles
    # more than it reads as uncooperative, delaying the participant the reverse.
    assert good["comfort"] - near["comfort"] > good["cooperative"] - near["cooperative"] + 0.5
    assert good["cooperative"] - delaying["cooperative"] > good["comfort"] - delaying["comfort"] + 0.5
    # No two statements rest on exactly the same evidence.
    cases = [_observation(closest_m=450.0, ls_s=12.0), _observation(participant_delay_s=240.0),
             _observation(turn_jerk=2.5), _observation(reference_km=1.6), _observation(landed=False,
                                                                                          established_final_km=None),
             _observation(flew_pattern=False, crossed_field_low=True)]
    model = questionnaire.RatingModel(0)
    profiles = {name: tuple(round(model.evidence(o)[name], 6) for o in cases) for name in records.RATINGS}
    same = {frozenset((a, b)) for a in profiles for b in profiles if a < b and profiles[a] == profiles[b]}
    # Only the reverse-worded pair shares its evidence (abrupt is rated against it).
    assert same == {frozenset(("smoothness", "abrupt"))}, same
    # A careful participant (its profile's larger conflict distance) is less at ease at the same distance.
    mid = _observation(closest_m=1100.0)
    careful = questionnaire.RatingModel(0, conflict_distance_m=1200.0).evidence(mid)["collision_risk"]
    hurried = questionnaire.RatingModel(0, conflict_distance_m=800.0).evidence(mid)["collision_risk"]
    assert careful < hurried


def test_turn_jerk_tells_eased_turns_from_snapped_bank():
    import numpy as np

    t = np.arange(0.0, 120.0, 1.0)
    speed = 40.0

    def track(rates):
        course = np.concatenate([[0.0], np.cumsum(np.radians(rates[:-1]))])
        return np.cumsum(np.column_stack([np.cos(course), np.sin(course)]) * speed, axis=0)

    eased = 3.0 * np.sin(np.pi * t / 120.0)                      # into and out of a standard-rate turn
    snapped = np.where((t // 10) % 2 == 0, 3.0, -3.0)            # full bank reversed every 10 s
    assert questionnaire.turn_jerk(t, track(eased)) < 0.5
    assert questionnaire.turn_jerk(t, track(snapped)) > 1.0
    assert questionnaire.turn_jerk(t[:3], track(eased)[:3]) is None
