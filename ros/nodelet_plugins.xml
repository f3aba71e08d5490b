<library path="handseg_nodelet">
  <class name="handseg/SegmentationNodelet" type="handseg::ros1::SegmentationNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Segments the hand in a registered RGB-D stream: mask, votes and RoI.</description>
  </class>
</library>
