<!-- The airport model as rosparams (/airport) and its rviz markers (/airport_markers).
     Other launch files include this one so every node reads the same numbers. -->
<launch>
  <arg name="airport_config" default="$(find sorts)/config/airport.yaml"
       doc="YAML file of the airport model"/>
  <arg name="markers" default="true" doc="publish the airport as a latched MarkerArray"/>

  <rosparam command="load" file="$(arg airport_config)" subst_value="false"/>
  <node if="$(arg markers)" pkg="sorts" type="airport_markers" name="airport_markers" output="screen"/>
</launch>
