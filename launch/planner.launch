<!-- One planner (sorts_planner) for one autonomous aircraft, in namespace
     planner_<aircraft_id>. Include it once per autonomous aircraft. It reads
     /airport (airport.launch), subscribes to /traffic and answers decision
     pictures on /aircraft_command; telemetry on /planner_decision. The wind
     comes with each picture (Traffic.wind); the cost map's slice is that of
     the runway in use (traffic_runway, else the goal runway). -->
<launch>
  <arg name="aircraft_id" doc="AircraftState.id of the aircraft this planner flies"/>
  <arg name="planner" default="sorts" doc="sorts | baseline"/>
  <arg name="runway" default="08" doc="goal runway (config/airport.yaml name)"/>
  <arg name="entry" default="W" doc="entry direction name: picks the arrival reference path"/>
  <arg name="traffic_runway" default="" doc="runway the other aircraft are assumed to land on ('' = ours)"/>
  <arg name="task" default="arrival" doc="arrival (land on runway via entry) or departure (take off from runway, leave towards exit)"/>
  <arg name="exit" default="" doc="a departure's exit direction name (N, NE, ... NW): picks the departure reference path"/>
  <arg name="budget" default="1000" doc="simulations per decision (~config/planner/max_iterations; 0: wall time only)"/>
  <arg name="budget_ms" default="0.0" doc="anytime wall-time limit per search [ms] (0: none)"/>
  <arg name="separation" default="500.0" doc="loss of separation below this horizontal distance [m]"/>
  <arg name="runway_margin" default="0.0" doc="the tree keeps a runway occupied this many seconds beyond airport.yaml's occupancy (what is flown lands a little sooner or later than planned)"/>
  <arg name="threshold_height" default="" doc="the final approach floor's height over the threshold [m] (~config/planner/terrain_threshold_height_m); '': planner_config's"/>
  <arg name="separation_margin" default="100.0" doc="the planner keeps separation + this [m]: what it flies differs from the primitive it checked (tracking error, the others re-planning)"/>
  <arg name="intent_service" default="/intent/query"/>
  <arg name="intent_deadline_ms" default="500.0" doc="longest wait for one batched intent call"/>
  <arg name="intent_wait_s" default="30.0" doc="at start-up, wait this long for the intent service (0: do not wait)"/>
  <arg name="reference_temperature" default="100.0" doc="p_r kernel temperature [m]"/>
  <arg name="reference_vertical_weight" default="4.0"
       doc="how much more an altitude error counts than a horizontal one in p_r's distance"/>
  <arg name="reference_circuit_temperature" default="50.0"
       doc="p_r kernel temperature while the pattern circuit guides (base, final, after a missed landing) [m]"/>
  <arg name="decision_period" default="10.0"
       doc="sim seconds the simulator flies each decision (flight_sim.launch decision_period): overrides decision_interval_s of the planner constants, which root_move: as_flown rolls out after"/>
  <arg name="reference_circuit_rollout" default="10.0"
       doc="while the circuit guides, p_r scores each primitive flown this long, then rolled out wings level: the decision period [s]; 0: whole primitives (the paper)"/>
  <arg name="reference_final_temperature" default="25.0"
       doc="p_r kernel temperature on final (within 250 m of the circuit's straight final or the runway) [m]"/>
  <arg name="reference_circuit_zone" default="2500.0"
       doc="the last metres of the arrival path (and after its end) guided by the runway's pattern circuit [m]; 0: never"/>
  <arg name="tree_markers" default="false" doc="publish the ego's explored futures on /planner_tree_markers"/>
  <arg name="adsb" default="false" doc="see the other aircraft through the ADS-B layer (/adsb/traffic_ID, scripts/adsb_layer) instead of /traffic"/>
  <arg name="coast_s" default="15.0" doc="with adsb: predict an aircraft missing from the pictures on for this long [s]"/>
  <arg name="planner_config" default="$(find sorts)/config/planner.yaml"/>
  <arg name="output" default="screen"/>
  <arg name="respawn" default="false" doc="restart the node when it dies (self-play: its aircraft fails that episode, the next one has it back)"/>

  <group ns="planner_$(arg aircraft_id)">
    <node pkg="sorts" type="sorts_planner" name="sorts_planner" output="$(arg output)" respawn="$(arg respawn)"
          respawn_delay="1">
      <!-- ~config/planner/* and ~config/baseline/*: every search constant -->
      <rosparam command="load" file="$(arg planner_config)" ns="config"/>
      <param name="config/planner/max_iterations" value="$(arg budget)"/>
      <param name="config/planner/max_wall_ms" value="$(arg budget_ms)"/>
      <param name="config/planner/separation_horizontal_m" value="$(eval separation + separation_margin)"/>
      <param name="config/planner/runway_margin_s" value="$(arg runway_margin)"/>
      <param if="$(eval threshold_height != '')" name="config/planner/terrain_threshold_height_m"
             value="$(arg threshold_height)"/>
      <param name="config/baseline/separation_horizontal_m" value="$(eval separation + separation_margin)"/>
      <param name="aircraft_id" value="$(arg aircraft_id)"/>
      <param name="planner" value="$(arg planner)"/>
      <param name="runway" type="str" value="$(arg runway)"/>
      <param name="entry" type="str" value="$(arg entry)"/>
      <param name="traffic_runway" type="str" value="$(arg traffic_runway)"/>
      <param name="task" type="str" value="$(arg task)"/>
      <param name="exit" type="str" value="$(arg exit)"/>
      <param name="intent/service" value="$(arg intent_service)"/>
      <param name="intent/deadline_ms" value="$(arg intent_deadline_ms)"/>
      <param name="intent/wait_s" value="$(arg intent_wait_s)"/>
      <param name="reference/temperature_m" value="$(arg reference_temperature)"/>
      <param name="reference/circuit_zone_m" value="$(arg reference_circuit_zone)"/>
      <param name="reference/vertical_weight" value="$(arg reference_vertical_weight)"/>
      <param name="reference/circuit_temperature_m" value="$(arg reference_circuit_temperature)"/>
      <param name="reference/circuit_rollout_s" value="$(arg reference_circuit_rollout)"/>
      <param name="decision_period_s" value="$(arg decision_period)"/>
      <param name="reference/final_temperature_m" value="$(arg reference_final_temperature)"/>
      <param name="tree_markers" value="$(arg tree_markers)"/>
      <param name="traffic_topic" value="$(eval '/adsb/traffic_%d' % int(aircraft_id) if adsb else '/traffic')"/>
      <param name="coast_s" value="$(eval coast_s if adsb else 0.0)"/>
    </node>
  </group>
</launch>
