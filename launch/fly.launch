<!-- Fly an aircraft yourself (#15): you fly aircraft 0 (a human aircraft) in
     the real-time simulator, seen from behind in rviz (rviz/pilot.rviz: HUD,
     range rings, traffic labels, the pattern); a second pilot may fly
     aircraft 1 to the same runway.
       roslaunch sorts fly.launch input:=keyboard second_pilot:=sorts
     Keyboard: the keys go to a terminal, so run the teleop node in one
     (`rosrun sorts teleop_keyboard _aircraft_id:=0`), or give terminal:=
     a prefix that opens one (e.g. terminal:="xterm -e"). Joystick: any node
     publishing sensor_msgs/Joy on /joy: teleop_gamepad (started here) or,
     with gamepad:=false, e.g. the `joy` package's joy_node. -->
<launch>
  <arg name="input" default="keyboard" doc="keyboard | joystick"/>
  <arg name="second_pilot" default="none" doc="none | sorts | baseline | pilot_model"/>
  <arg name="scenario" doc="scenario YAML: aircraft 0 role human; aircraft 1 autonomous with a planner as second pilot, human with pilot_model"
       default="$(eval find('sorts') + '/config/scenarios/fly/' + {'none': 'alone.yaml', 'pilot_model': 'with_pilot_model.yaml'}.get(second_pilot, 'with_second_pilot.yaml'))"/>
  <arg name="pilot_profile" default="average" doc="second_pilot:=pilot_model: its profile (config/pilot_profiles.yaml)"/>
  <arg name="runway" default="26" doc="the second pilot's runway"/>
  <arg name="second_pilot_entry" default="W" doc="the second pilot's entry direction (its arrival reference path)"/>
  <arg name="real_time_factor" default="1.0" doc="sim seconds per wall second"/>
  <arg name="dynamics" default="point_mass" doc="point_mass | jsbsim: what you fly (jsbsim: JSBSim's Cessna 172P)"/>
  <arg name="runway_margin" default="$(eval 10.0 if dynamics == 'jsbsim' else 0.0)" doc="a planner second pilot keeps the runway occupied this many seconds beyond the occupancy time"/>
  <arg name="threshold_height" default="$(eval '15.0' if dynamics == 'jsbsim' else '')" doc="a planner second pilot plans no descent to cross the threshold lower than this [m] ('': planner_config's)"/>
  <arg name="terminal" default="" doc="launch-prefix opening a terminal for the keyboard node (empty: run it yourself)"/>
  <arg name="gamepad" default="true" doc="input:=joystick: read a gamepad with teleop_gamepad (false: another node publishes /joy)"/>
  <arg name="gamepad_device" default="" doc="its evdev device (empty: the first with X and Y axes)"/>
  <arg name="viz" default="true" doc="open rviz with the pilot's view"/>

  <node if="$(eval input not in ('keyboard', 'joystick'))" pkg="sorts" type="launch_message" name="bad_input"
        required="true" output="screen">
    <param name="level" value="fatal"/>
    <param name="text" value="fly.launch: input:=$(arg input) is not one of keyboard, joystick"/>
  </node>
  <node if="$(eval second_pilot not in ('none', 'sorts', 'baseline', 'pilot_model'))" pkg="sorts" type="launch_message"
        name="bad_second_pilot" required="true" output="screen">
    <param name="level" value="fatal"/>
    <param name="text" value="fly.launch: second_pilot:=$(arg second_pilot) is not one of none, sorts, baseline, pilot_model"/>
  </node>

  <include file="$(find sorts)/launch/flight_sim.launch">
    <arg name="clock_mode" value="realtime"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="rate" value="5.0"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="dynamics" value="$(arg dynamics)"/>
  </include>

  <group if="$(eval input == 'keyboard')">
    <node if="$(eval terminal != '')" pkg="sorts" type="teleop_keyboard" name="teleop_keyboard"
          launch-prefix="$(arg terminal)" output="screen">
      <param name="aircraft_id" value="0"/>
    </node>
    <node if="$(eval terminal == '')" pkg="sorts" type="launch_message" name="keyboard_hint" output="screen">
      <param name="text" value="fly.launch: fly aircraft 0 from a terminal: rosrun sorts teleop_keyboard _aircraft_id:=0"/>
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

  <group if="$(eval second_pilot in ('sorts', 'baseline'))">
    <include file="$(find sorts)/launch/intent_service.launch">
      <arg name="required" value="false"/>
    </include>
    <include file="$(find sorts)/launch/planner.launch">
      <arg name="aircraft_id" value="1"/>
      <arg name="planner" value="$(arg second_pilot)"/>
      <arg name="runway" value="$(arg runway)"/>
      <arg name="entry" value="$(arg second_pilot_entry)"/>
      <arg name="runway_margin" value="$(arg runway_margin)"/>
      <arg name="threshold_height" value="$(arg threshold_height)"/>
    </include>
  </group>

  <!-- The reactive pilot model flies aircraft 1 (only: aircraft 0 is yours). -->
  <node if="$(eval second_pilot == 'pilot_model')" pkg="sorts" type="pilot_model" name="pilot_model" output="screen">
    <rosparam param="aircraft_ids">[1]</rosparam>
    <param name="runway" type="str" value="$(arg runway)"/>
    <param name="profile" value="$(arg pilot_profile)"/>
  </node>

  <node pkg="sorts" type="pilot_view" name="pilot_view">
    <param name="aircraft_id" value="0"/>
  </node>
  <!-- Seen from behind, not from 32 km up: aircraft and labels at their own scale. -->
  <include if="$(arg viz)" file="$(find sorts)/launch/view.launch">
    <arg name="config" value="$(find sorts)/rviz/pilot.rviz"/>
    <arg name="aircraft_size_m" value="60.0"/>
    <arg name="label_size_m" value="60.0"/>
  </include>
</launch>
