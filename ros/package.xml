<?xml version="1.0"?>
<package format="2">
  <name>handseg</name>
  <version>0.1.0</version>
  <description>
    Hand segmentation on registered RGB-D images with a random forest: a node and a nodelet.
  </description>
  <maintainer email="handseg@localhost">handseg</maintainer>
  <license>Apache-2.0</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>message_filters</depend>
  <depend>nodelet</depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
