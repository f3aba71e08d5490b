<!-- The handseg node on a registered RGB-D camera (docs/ros.md). For an OpenNI camera
     (openni_launch / openni2_launch with depth_registration:=true) the defaults fit. -->
<launch>
  <arg name="color" default="/camera/rgb/image_rect_color"/>
  <arg name="depth" default="/camera/depth_registered/image_raw"/>
  <arg name="camera_info" default="/camera/rgb/camera_info"/>
  <arg name="model" default=""/>            <!-- empty: the installed default model -->
  <arg name="threshold" default="-1"/>      <!-- -1: the model's chosen threshold -->
  <arg name="post_filter" default="false"/>
  <arg name="track_roi" default="true"/>
  <arg name="threads" default="0"/>         <!-- 0: every core -->
  <node pkg="handseg" type="handseg_node" name="handseg" output="screen">
    <remap from="color" to="$(arg color)"/>
    <remap from="depth" to="$(arg depth)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
    <param name="model" value="$(arg model)"/>
    <param name="threshold" value="$(arg threshold)"/>
    <param name="post_filter" value="$(arg post_filter)"/>
    <param name="track_roi" value="$(arg track_roi)"/>
    <param name="threads" value="$(arg threads)"/>
  </node>
</launch>
