// The handseg node as a nodelet (handseg/SegmentationNodelet), for zero-copy use in a camera's
// nodelet manager.

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "segmentation_node.hpp"

namespace handseg::ros1 {

class SegmentationNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<SegmentationNode>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const Error& e) {
      NODELET_FATAL("handseg: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<SegmentationNode> node_;
};

}  // namespace handseg::ros1

PLUGINLIB_EXPORT_CLASS(handseg::ros1::SegmentationNodelet, nodelet::Nodelet)
