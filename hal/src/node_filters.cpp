#include "ilc/hal/node_filters.hpp"

#include "ilc/hal/dictionary.hpp"

namespace ilc::hal {

namespace {
// Adds filters until one does not fit and keeps that failure: a list that could
// not take every filter is never handed out as if it were complete.
class ListBuilder {
 public:
  void add(CanFilter f) {
    if (status_ == Status::kOk) status_ = list_.add(f);
  }
  [[nodiscard]] Result<FilterList, Status> result() const {
    if (status_ != Status::kOk) return status_;
    return list_;
  }

 private:
  FilterList list_;
  Status status_ = Status::kOk;
};
}  // namespace

Result<FilterList, Status> consumed_filters(NodeRole role, std::uint8_t node, std::size_t cameras) {
  ListBuilder list;
  switch (role) {
    case NodeRole::Drive:
      list.add(CanFilter::standard(dict::kCobNmt));
      list.add(CanFilter::standard(dict::kCobSync));
      list.add(CanFilter::standard(dict::drive_setpoint_cob(node)));
      list.add(CanFilter::standard(dict::heartbeat_cob(dict::kMasterNode)));
      list.add(CanFilter::standard(dict::cob_id(dict::kCobSdoRequestBase, node)));
      break;
    case NodeRole::Camera:
      list.add(CanFilter::standard(dict::kCobNmt));
      list.add(CanFilter::standard(dict::kCobSync));
      list.add(CanFilter::standard(dict::heartbeat_cob(dict::kMasterNode)));
      list.add(CanFilter::standard(dict::cob_id(dict::kCobSdoRequestBase, node == 0 ? dict::kCameraNode : node)));
      break;
    case NodeRole::World:
      list.add(CanFilter::standard(dict::kCobNmt));
      list.add(CanFilter::standard(dict::kCobSync));
      list.add(CanFilter::standard(dict::kCobTrialControl));
      list.add(CanFilter::standard(dict::heartbeat_cob(dict::kMasterNode)));
      break;
    case NodeRole::Master:
      for (std::uint8_t d = dict::kFirstDriveNode; d <= dict::kLastDriveNode; ++d) {
        list.add(CanFilter::standard(dict::drive_feedback_cob(d)));
      }
      if (cameras >= 2) {
        // 0x190 + 0x100 p and 0x192 + 0x100 p differ in bit 1 only: one filter each p,
        // so the two-camera master's list fits as the one-camera master's does.
        static_assert((dict::camera_point_cob(0, 0) ^ dict::camera_point_cob(0, 1)) == 0x002);
        for (std::size_t p = 0; p < dict::kCameraPointCount; ++p)
          list.add(CanFilter::standard(dict::camera_point_cob(p, 0), 0x7FD));
      } else {
        for (std::size_t p = 0; p < dict::kCameraPointCount; ++p) list.add(CanFilter::standard(dict::camera_point_cob(p)));
      }
      list.add(CanFilter::standard(dict::kCobTrialStatus));
      list.add(CanFilter::standard(dict::kCobHeartbeatBase, 0x780));  // 0x700..0x77F
      list.add(CanFilter::standard(dict::kCobEmcyBase, 0x780));       // 0x080..0x0FF (SYNC included, harmless)
      list.add(CanFilter::standard(dict::kCobSdoResponseBase, 0x780));  // 0x580..0x5FF: SDO responses
      break;
  }
  return list.result();
}

Result<FilterList, Status> cell_filters(bool world_node, std::size_t cameras) {
  ListBuilder list;
  list.add(CanFilter::standard(dict::kCobNmt));
  list.add(CanFilter::standard(dict::kCobSync));
  list.add(CanFilter::standard(dict::heartbeat_cob(dict::kMasterNode)));
  for (std::uint8_t d = dict::kFirstDriveNode; d <= dict::kLastDriveNode; ++d)
    list.add(CanFilter::standard(dict::drive_setpoint_cob(d)));
  // SDO requests of drives 1..6 in one filter (0x600..0x607: 0x600 and 0x607 address no node of the cell).
  list.add(CanFilter::standard(dict::kCobSdoRequestBase, 0x7F8));
  list.add(CanFilter::standard(dict::cob_id(dict::kCobSdoRequestBase, dict::kCameraNode)));
  if (cameras >= 2) list.add(CanFilter::standard(dict::cob_id(dict::kCobSdoRequestBase, dict::kCamera2Node)));
  if (world_node) list.add(CanFilter::standard(dict::kCobTrialControl));
  return list.result();
}

}  // namespace ilc::hal
