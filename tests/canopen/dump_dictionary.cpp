// Prints the C++ object dictionaries of the drive and the camera, one entry a
// line, for check_eds.py: the table's attributes and the value the node holds
// after its reset (the EDS's DefaultValue), for two node ids of the drive so
// that $NODEID expressions in the EDS are checked, not assumed.
//   drive|camera NODE INDEX SUB DATATYPE ACCESS PDO SIZE MIN MAX VALUE NAME   (tab-separated)
#include <cstdio>
#include <string>

#include "ilc/canopen/camera_slave.hpp"
#include "ilc/canopen/drive_slave.hpp"

namespace co = ilc::canopen;

namespace {

const char* access_name(co::Access a) {
  switch (a) {
    case co::Access::kReadOnly: return "ro";
    case co::Access::kWriteOnly: return "wo";
    case co::Access::kReadWrite: return "rw";
    case co::Access::kConstant: return "const";
  }
  return "?";
}

void dump(const char* device, std::uint8_t node, co::ObjectDictionary od) {
  for (const co::ObjectEntry& e : od.entries()) {
    std::array<std::uint8_t, co::kMaxObjectSize> b{};
    std::size_t n = 0;
    std::string value;
    if (od.upload(e.index, e.sub, b, n) == co::SdoAbort::kNone) {
      if (e.type == co::DataType::kVisibleString) {
        value.assign(reinterpret_cast<const char*>(b.data()), n);
      } else {
        value = std::to_string(co::decode_integer(e.type, std::span<const std::uint8_t>(b.data(), n)));
      }
    }
    std::printf("%s\t%u\t0x%04X\t%u\t0x%04X\t%s\t%d\t%u\t%lld\t%lld\t%s\t%s\n", device, node, e.index, e.sub,
                static_cast<unsigned>(e.type), access_name(e.access), e.pdo_mappable ? 1 : 0, e.size,
                static_cast<long long>(e.min), static_cast<long long>(e.max), value.c_str(), e.name);
  }
}

}  // namespace

int main() {
  for (std::uint8_t node : {std::uint8_t{1}, std::uint8_t{5}}) {
    co::DriveSlave d(node, co::DriveSlaveConfig{});
    d.reset_application();
    dump("drive", node, d.dictionary());
  }
  // The second camera (0x12) is the same device: the one EDS, with $NODEID, describes both.
  for (std::uint8_t node : {ilc::hal::dict::kCameraNode, ilc::hal::dict::kCamera2Node}) {
    co::CameraSlave c(ilc::hal::dict::kHeartbeatPeriod, false, node);
    dump("camera", node, c.dictionary());
  }
  return 0;
}
