<!-- Self-play: every aircraft flown by the planner under test (one planner
     instance per aircraft), in the lockstep flight simulator, episodes run and
     judged by the episode manager, results written into `out`. Ends when the
     episodes are done. With humans:=K, K reactive pilot-model aircraft (sorts.pilot) fly with them
     and the episode manager reports how much they were disturbed (humans.csv).
       roslaunch sorts self_play.launch agents:=3 planner:=sorts episodes:=100 seed:=1 out:=DIR -->
<launch>
  <arg name="agents" default="2" doc="autonomous aircraft per episode (1-8)"/>
  <arg name="humans" default="0" doc="reactive pilot-model aircraft flying with them (ids agents .. agents + humans - 1)"/>
  <arg name="human_profile" default="average" doc="their pilot profile (config/pilot_profiles.yaml)"/>
  <arg name="planner" default="sorts" doc="sorts | baseline"/>
  <arg name="episodes" default="10"/>
  <arg name="first_episode" default="0" doc="run episodes [first_episode, first_episode + episodes)"/>
  <arg name="seed" default="1" doc="episode scenarios are drawn from (seed, episode index)"/>
  <arg name="out" default="out/self_play" doc="results folder (resumes when it holds a run with the same arguments)"/>
  <arg name="separation" default="500.0" doc="loss of separation below this horizontal distance [m] (paper code: 300)"/>
  <arg name="separation_margin" default="100.0" doc="planners keep separation + this [m] (judged: separation)"/>
  <arg name="budget" default="1000" doc="planner searches per decision"/>
  <arg name="planner_config" default="$(find sorts)/config/planner.yaml" doc="the planners' constants (~config/planner, ~config/baseline)"/>
  <arg name="scenario" default="" doc="scenario YAML (empty: random scenarios from the seed)"/>
  <arg name="runway" default="26" doc="calm-wind runway of random scenarios (from calm_wind_kt on, config/airport.yaml, they land on the runway most nearly into the wind)"/>
  <arg name="wind_kt" default="0.0" doc="steady wind of random scenarios [kt] (0: calm)"/>
  <arg name="wind_from_deg" default="0.0" doc="... blowing from this compass direction [deg] (map x east, y north)"/>
  <arg name="gust_kt" default="0.0" doc="gust strength [kt]: std of each horizontal gust component (0: steady air)"/>
  <arg name="random_wind" default="false" doc="each random scenario draws its own wind (config/random_wind.yaml; not with wind_kt / gust_kt)"/>
  <arg name="adsb" default="false" doc="planners see the other aircraft through the ADS-B layer (config/adsb.yaml); the judge sees true state"/>
  <arg name="adsb_config" default="$(find sorts)/config/adsb.yaml" doc="the ADS-B layer's noise, latency and losses"/>
  <arg name="departures" default="0.0" doc="share of the autonomous aircraft of random scenarios that depart (round(departures * agents), the highest ids): from the runway in use towards a random exit, ready to roll 60-420 s in"/>
  <arg name="dynamics" default="point_mass" doc="point_mass | jsbsim: the flight dynamics (recorded in config.json)"/>
  <arg name="runway_margin" default="$(eval 10.0 if dynamics == 'jsbsim' else 0.0)" doc="planners keep a runway occupied this many seconds beyond the occupancy time (JSBSim lands 1-2 s off the plan; recorded in config.json)"/>
  <arg name="threshold_height" default="$(eval '15.0' if dynamics == 'jsbsim' else '')" doc="planners plan no descent to cross the threshold lower than this [m] (terrain_threshold_height_m; JSBSim: 15, which took its ground contacts out; '': planner_config's; recorded in config.json)"/>
  <arg name="compass" default="false" doc="random scenarios spawn at the 8 compass directions only"/>
  <arg name="max_episode_s" default="1200.0" doc="timeout per episode [sim s]"/>
  <arg name="decision_deadline" default="10.0" doc="wall seconds the simulator waits for each planner"/>
  <arg name="decision_period" default="10.0" doc="sim seconds between decisions (planners re-plan; each flies this much of its primitive)"/>
  <!-- Lockstep: the planner waits for the intent service as long as the simulator waits for the planner,
       so machine load never turns p_theta uniform (fallback only when the service is gone or refuses). -->
  <arg name="intent_deadline_ms" default="$(eval 1000.0 * decision_deadline)" doc="longest wait for one intent call [ms]"/>
  <arg name="intent" default="true" doc="start the intent service (false: planners fall back to uniform p_theta)"/>
  <arg name="viz" default="false" doc="open rviz"/>
  <arg name="required" default="true" doc="the launch ends when the episode manager is done"/>

  <include file="$(find sorts)/launch/flight_sim.launch">
    <arg name="clock_mode" value="lockstep"/>
    <arg name="respawn" value="true"/>
    <arg name="decision_deadline" value="$(arg decision_deadline)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="wait_for_judge" value="true"/>
    <arg name="paced_humans" value="true"/>
    <arg name="dynamics" value="$(arg dynamics)"/>
  </include>

  <!-- Flies every human aircraft: the random ones of humans:=K and those of a scenario YAML. -->
  <node pkg="sorts" type="pilot_model" name="pilot_model" output="screen" required="true">
    <param name="profile" value="$(arg human_profile)"/>
    <param name="runway" type="str" value="$(arg runway)"/>
  </node>

  <!-- What the planners see with adsb:=true: one picture per autonomous aircraft, itself exact, the others as
       ADS-B reports them; re-seeded every episode by the episode manager (~episode_seed). -->
  <node if="$(arg adsb)" pkg="sorts" type="adsb_layer" name="adsb_layer" output="screen" required="true">
    <param name="config_file" value="$(arg adsb_config)"/>
    <param name="viewers" value="$(arg agents)"/>
  </node>

  <!-- Not required: should the service die, planners go on with uniform p_theta and count fallbacks. -->
  <include if="$(arg intent)" file="$(find sorts)/launch/intent_service.launch">
    <arg name="required" value="false"/>
  </include>

  <include if="$(eval agents > 0)" file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="0"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="separation_margin" value="$(arg separation_margin)"/>
    <arg name="intent_deadline_ms" value="$(arg intent_deadline_ms)"/>
    <arg name="planner_config" value="$(arg planner_config)"/>
    <arg name="adsb" value="$(arg adsb)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
  </include>
  <include if="$(eval agents > 1)" file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="1"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="separation_margin" value="$(arg separation_margin)"/>
    <arg name="intent_deadline_ms" value="$(arg intent_deadline_ms)"/>
    <arg name="planner_config" value="$(arg planner_config)"/>
    <arg name="adsb" value="$(arg adsb)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
  </include>
  <include if="$(eval agents > 2)" file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="2"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="separation_margin" value="$(arg separation_margin)"/>
    <arg name="intent_deadline_ms" value="$(arg intent_deadline_ms)"/>
    <arg name="planner_config" value="$(arg planner_config)"/>
    <arg name="adsb" value="$(arg adsb)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
  </include>
  <include if="$(eval agents > 3)" file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="3"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="separation_margin" value="$(arg separation_margin)"/>
    <arg name="intent_deadline_ms" value="$(arg intent_deadline_ms)"/>
    <arg name="planner_config" value="$(arg planner_config)"/>
    <arg name="adsb" value="$(arg adsb)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
  </include>
  <include if="$(eval agents > 4)" file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="4"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="separation_margin" value="$(arg separation_margin)"/>
    <arg name="intent_deadline_ms" value="$(arg intent_deadline_ms)"/>
    <arg name="planner_config" value="$(arg planner_config)"/>
    <arg name="adsb" value="$(arg adsb)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
  </include>
  <include if="$(eval agents > 5)" file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="5"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="separation_margin" value="$(arg separation_margin)"/>
    <arg name="intent_deadline_ms" value="$(arg intent_deadline_ms)"/>
    <arg name="planner_config" value="$(arg planner_config)"/>
    <arg name="adsb" value="$(arg adsb)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
  </include>
  <include if="$(eval agents > 6)" file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="6"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="separation_margin" value="$(arg separation_margin)"/>
    <arg name="intent_deadline_ms" value="$(arg intent_deadline_ms)"/>
    <arg name="planner_config" value="$(arg planner_config)"/>
    <arg name="adsb" value="$(arg adsb)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
  </include>
  <include if="$(eval agents > 7)" file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="7"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="budget" value="$(arg budget)"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="separation_margin" value="$(arg separation_margin)"/>
    <arg name="intent_deadline_ms" value="$(arg intent_deadline_ms)"/>
    <arg name="planner_config" value="$(arg planner_config)"/>
    <arg name="adsb" value="$(arg adsb)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
  </include>

  <node pkg="sorts" type="episode_manager" name="episode_manager" output="screen" required="$(arg required)">
    <param name="agents" value="$(arg agents)"/>
    <param name="humans" value="$(arg humans)"/>
    <param name="human_profile" value="$(arg human_profile)"/>
    <param name="wait_for_planners" value="$(eval agents + 1)"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="first_episode" value="$(arg first_episode)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="out" value="$(arg out)"/>
    <param name="separation_m" value="$(arg separation)"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="runway" type="str" value="$(arg runway)"/>
    <param name="wind_kt" value="$(arg wind_kt)"/>
    <param name="wind_from_deg" value="$(arg wind_from_deg)"/>
    <param name="gust_kt" value="$(arg gust_kt)"/>
    <param name="random_wind" value="$(arg random_wind)"/>
    <param name="departures" type="double" value="$(arg departures)"/>
    <param name="adsb" value="$(arg adsb)"/>
    <param name="adsb_config" value="$(arg adsb_config)"/>
    <param name="compass" value="$(arg compass)"/>
    <param name="max_episode_s" value="$(arg max_episode_s)"/>
    <param name="planner_config" value="$(arg planner_config)"/>
    <param name="wait_for_intent" value="$(arg intent)"/>
  </node>

  <include if="$(arg viz)" file="$(find sorts)/launch/view.launch">
    <arg name="separation_m" value="$(arg separation)"/>
  </include>
</launch>
