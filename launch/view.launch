<!-- rviz with the SoRTS layout: airport, traffic, reference paths, search tree. -->
<launch>
  <arg name="config" default="$(find sorts)/rviz/sorts.rviz"/>
  <arg name="traffic_markers" default="true" doc="draw /traffic on /traffic_markers"/>
  <arg name="separation_m" default="500.0" doc="separation rings have radius separation_m / 2"/>
  <arg name="aircraft_size_m" default="600.0" doc="drawn wingspan (large, for the view from above)"/>
  <arg name="label_size_m" default="350.0" doc="height of the id labels"/>
  <node if="$(arg traffic_markers)" pkg="sorts" type="traffic_markers" name="traffic_markers">
    <param name="separation_m" value="$(arg separation_m)"/>
    <param name="aircraft_size_m" value="$(arg aircraft_size_m)"/>
    <param name="label_size_m" value="$(arg label_size_m)"/>
  </node>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)"/>
</launch>
