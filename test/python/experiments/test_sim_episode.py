"""What the episode manager reads from the ROS graph (no master needed)."""
from sorts.experiments import sim_episode


def test_planners_behind_the_adsb_layer_count_as_listening():
    pubs = [("/traffic", ["/flight_sim"]), ("/aircraft_command", ["/planner_0/sorts_planner",
                                                                    "/planner_1/sorts_planner", "/pilot_model"]),
            ("/adsb/traffic_0", ["/adsb_layer"]), ("/adsb/traffic_1", ["/adsb_layer"]),
            ("/adsb/stray", ["/someone_else"])]
    subs = [("/traffic", ["/adsb_layer", "/pilot_model", "/episode_manager"]),
            ("/adsb/traffic_0", ["/planner_0/sorts_planner"]), ("/adsb/stray", ["/planner_1/sorts_planner"])]
    got = sim_episode.traffic_listeners(pubs, subs)
    assert "/planner_0/sorts_planner" in got and "/pilot_model" in got
    # /adsb/stray's publisher does not listen to /traffic: not a relay of the pictures.
    assert "/planner_1/sorts_planner" not in got
    # Without the layer up (not subscribed to /traffic yet) its viewers wait.
    subs_early = [("/traffic", ["/pilot_model"]), ("/adsb/traffic_0", ["/planner_0/sorts_planner"])]
    assert "/planner_0/sorts_planner" not in sim_episode.traffic_listeners(pubs, subs_early)
