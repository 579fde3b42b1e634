<!-- The user study (#15): one participant's session. The participant flies
     aircraft 0 of a study scenario (config/scenarios/user_study/, the paper's
     six pairs of entries) three times, once with each second pilot - a
     human, SoRTS, the baseline - in an order drawn from a recorded seed,
     and after each trial rates it on the questionnaire; every trial is
     appended to <study>/trials.csv (sorts.study.session_node).
       roslaunch sorts user_study.launch participant:=P01 scenario:=N_S
     A person flies in real time (input:=keyboard | joystick, as fly.launch;
     the questionnaire is asked in this terminal, so run the keyboard node in
     another: rosrun sorts teleop_keyboard _aircraft_id:=0). The human second
     pilot is the reactive pilot model, or with second_human:=person a second
     person (rosrun sorts teleop_keyboard _aircraft_id:=3). With
     input:=pilot_model the pilot model is the participant and its rating
     model answers: the session runs headless in lockstep, as fast as the
     planners allow (sorts study run does that for a whole study). -->
<launch>
  <arg name="participant" doc="participant ID (letters, digits, - and _)"/>
  <arg name="scenario" default="N_S" doc="N_S | S_N | N_W | W_N | S_W | W_S, or a scenario YAML path"/>
  <arg name="study" default="out/user_study" doc="study folder: trials.csv and sessions/ (only ever appended to)"/>
  <arg name="seed" default="1" doc="the study's seed: with the participant ID it draws the order of second pilots"/>
  <arg name="input" default="keyboard" doc="keyboard | joystick (a person flies) | pilot_model (the pilot model flies)"/>
  <arg name="participant_profile" default="average" doc="input:=pilot_model: the participant's pilot profile"/>
  <arg name="second_human" default="pilot_model" doc="pilot_model | person: who flies the human second pilot"/>
  <arg name="human_profile" default="average" doc="the human second pilot's profile (second_human:=pilot_model)"/>
  <arg name="ratings" default="" doc="model | terminal (empty: model for input:=pilot_model, else terminal)"/>
  <arg name="max_trial_s" default="900.0" doc="a trial times out after this many sim seconds"/>
  <arg name="separation" default="500.0" doc="loss of separation below this horizontal distance [m]"/>
  <arg name="terminal" default="" doc="input:=keyboard: launch-prefix opening a terminal for the keyboard node (empty: run it yourself)"/>
  <arg name="gamepad" default="true" doc="input:=joystick: read a gamepad with teleop_gamepad"/>
  <arg name="gamepad_device" default="" doc="its evdev device (empty: the first with X and Y axes)"/>
  <arg name="viz" default="$(eval input != 'pilot_model')" doc="open rviz with the participant's view"/>
  <arg name="decision_period" default="10.0" doc="sim seconds between the planners' decisions"/>
  <arg name="dynamics" default="point_mass" doc="point_mass | jsbsim: the flight dynamics every aircraft flies"/>
  <arg name="runway_margin" default="$(eval 10.0 if dynamics == 'jsbsim' else 0.0)" doc="the planners keep a runway occupied this many seconds beyond the occupancy time"/>
  <arg name="threshold_height" default="$(eval '15.0' if dynamics == 'jsbsim' else '')" doc="the planners plan no descent to cross the threshold lower than this [m] ('': planner_config's)"/>
  <arg name="decision_deadline" default="10.0" doc="input:=pilot_model (lockstep): wall seconds to wait for each planner"/>
  <arg name="required" default="true" doc="the launch ends when the session is done"/>
  <arg name="person" value="$(eval input in ('keyboard', 'joystick'))"/>

  <node if="$(eval input not in ('keyboard', 'joystick', 'pilot_model'))" pkg="sorts" type="launch_message"
        name="bad_input" required="true" output="screen">
    <param name="level" value="fatal"/>
    <param name="text" value="user_study.launch: input:=$(arg input) is not one of keyboard, joystick, pilot_model"/>
  </node>
  <node if="$(eval second_human not in ('pilot_model', 'person'))" pkg="sorts" type="launch_message"
        name="bad_second_human" required="true" output="screen">
    <param name="level" value="fatal"/>
    <param name="text" value="user_study.launch: second_human:=$(arg second_human) is not one of pilot_model, person"/>
  </node>

  <!-- A person flies in real time; the pilot model in lockstep, every picture answered. -->
  <include file="$(find sorts)/launch/flight_sim.launch">
    <arg name="respawn" value="true"/>
    <arg name="clock_mode" value="$(eval 'realtime' if person or second_human == 'person' else 'lockstep')"/>
    <arg name="rate" value="$(eval 5.0 if person or second_human == 'person' else 1.0)"/>
    <arg name="decision_deadline" value="$(arg decision_deadline)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
    <arg name="wait_for_judge" value="$(eval not (person or second_human == 'person'))"/>
    <arg name="paced_humans" value="$(eval not (person or second_human == 'person'))"/>
    <arg name="dynamics" value="$(arg dynamics)"/>
  </include>

  <include file="$(find sorts)/launch/intent_service.launch">
    <arg name="required" value="false"/>
  </include>
  <!-- The autonomous second pilots, each on its own aircraft id (sorts.study.protocol). -->
  <include file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="1"/>
    <arg name="planner" value="sorts"/>
    <arg name="runway" value="26"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
    <arg name="intent_deadline_ms" value="$(eval 1000.0 * decision_deadline)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
  </include>
  <include file="$(find sorts)/launch/planner.launch">
    <arg name="aircraft_id" value="2"/>
    <arg name="planner" value="baseline"/>
    <arg name="runway" value="26"/>
    <arg name="separation" value="$(arg separation)"/>
    <arg name="runway_margin" value="$(arg runway_margin)"/>
    <arg name="threshold_height" value="$(arg threshold_height)"/>
    <arg name="intent_deadline_ms" value="$(eval 1000.0 * decision_deadline)"/>
    <arg name="respawn" value="true"/>
    <arg name="reference_circuit_rollout" value="$(arg decision_period)"/>
    <arg name="decision_period" value="$(arg decision_period)"/>
  </include>

  <!-- The pilot model flies the human second pilot (aircraft 3) and, with input:=pilot_model, the participant (0). -->
  <arg name="pilot_model" value="$(eval not person or second_human == 'pilot_model')"/>
  <node if="$(arg pilot_model)" pkg="sorts" type="pilot_model" name="pilot_model" output="screen" required="true">
    <rosparam param="aircraft_ids" subst_value="true">$(eval ([] if person else [0]) + ([3] if second_human == 'pilot_model' else []))</rosparam>
  </node>

  <group if="$(eval input == 'keyboard')">
    <node if="$(eval terminal != '')" pkg="sorts" type="teleop_keyboard" name="teleop_keyboard"
          launch-prefix="$(arg terminal)" output="screen">
      <param name="aircraft_id" value="0"/>
    </node>
    <node if="$(eval terminal == '')" pkg="sorts" type="launch_message" name="keyboard_hint" output="screen">
      <param name="text" value="user_study.launch: fly aircraft 0 from another terminal: rosrun sorts teleop_keyboard _aircraft_id:=0"/>
    </node>
  </group>
  <group if="$(eval input == 'joystick')">
    <node pkg="sorts" type="teleop_joystick" name="teleop_joystick" output="screen">
      <param name="aircraft_id" value="0"/>
      <remap from="~joy" to="/joy"/>
    </node>
    <node if="$(arg gamepad)" pkg="sorts" type="teleop_gamepad" name="teleop_gamepad" output="screen">
      <param name="device" value="$(arg gamepad_device)"/>
    </node>
  </group>

  <node pkg="sorts" type="user_study" name="user_study" output="screen" required="$(arg required)">
    <param name="participant" type="str" value="$(arg participant)"/>
    <param name="scenario" type="str" value="$(arg scenario)"/>
    <param name="study" value="$(arg study)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="participant_input" value="$(eval 'person' if person else 'pilot_model')"/>
    <param name="participant_profile" value="$(arg participant_profile)"/>
    <param name="second_human" value="$(arg second_human)"/>
    <param name="human_profile" value="$(arg human_profile)"/>
    <param name="ratings" value="$(arg ratings)"/>
    <param name="max_trial_s" value="$(arg max_trial_s)"/>
    <param name="separation_m" value="$(arg separation)"/>
    <!-- Both planners (and the pilot model) answer pictures before a trial starts. -->
    <param name="wait_for_commanders" value="$(eval 3 if pilot_model else 2)"/>
  </node>

  <group if="$(arg viz)">
    <node pkg="sorts" type="pilot_view" name="pilot_view">
      <param name="aircraft_id" value="0"/>
    </node>
    <include file="$(find sorts)/launch/view.launch">
      <arg name="config" value="$(find sorts)/rviz/pilot.rviz"/>
      <arg name="aircraft_size_m" value="60.0"/>
      <arg name="label_size_m" value="60.0"/>
    </include>
  </group>
</launch>
