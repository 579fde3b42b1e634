<!-- The social module: sorts/IntentQuery at /intent/query (batched p_theta).
     predictor: learned | constant_velocity | package.module:ClassName -->
<launch>
  <arg name="predictor" default="learned"/>
  <arg name="checkpoint" default="$(find sorts)/config/intent_model.pt"/>
  <arg name="threads" default="1" doc="torch threads; 1: small batches gain nothing from a second, and its spinning takes a core from the planners"/>
  <arg name="samples" default="20"/>
  <arg name="temperature" default="25.0"/>
  <arg name="seed" default="0"/>
  <arg name="required" default="true" doc="the launch ends if the service dies (self-play passes false: planners fall back)"/>
  <node name="intent_service" pkg="sorts" type="intent_service" output="screen" required="$(arg required)">
    <param name="predictor" value="$(arg predictor)"/>
    <param name="checkpoint" value="$(arg checkpoint)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="samples" value="$(arg samples)"/>
    <param name="temperature" value="$(arg temperature)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
</launch>
