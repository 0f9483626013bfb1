// Fuzz target: the SDO client (sdo_client.hpp) against arbitrary server
// responses, for downloads and uploads of every size, with time moving.
// Besides the sanitizers: a finished upload holds at most kMaxObjectSize
// bytes (and, when the server announced a size, exactly that many); every
// frame the client sends is an 8-byte request on 0x600 + node; an abort the
// client sends carries a code the project names; a transfer always ends
// (done or aborted) once its timeout has passed.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include "ilc/canopen/sdo_client.hpp"
#include "ilc/hal/static_bus.hpp"

namespace co = ilc::canopen;
namespace hal = ilc::hal;

namespace {
void check_sent(hal::StaticMedium<64, 2>& medium) {
  hal::ReceivedFrame rx;
  while (medium.endpoint(1).receive(rx, 0) == hal::Status::kOk) {
    ILC_FUZZ_CHECK(rx.frame.id() == 0x605U);
    ILC_FUZZ_CHECK(rx.frame.size() == 8);
    if ((rx.frame[0] >> 5) == 4) {
      const std::uint32_t code = static_cast<std::uint32_t>(rx.frame[4]) | (static_cast<std::uint32_t>(rx.frame[5]) << 8) |
                                 (static_cast<std::uint32_t>(rx.frame[6]) << 16) |
                                 (static_cast<std::uint32_t>(rx.frame[7]) << 24);
      ILC_FUZZ_CHECK(std::strcmp(co::abort_name(code), "unknown abort code") != 0);
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  static hal::StaticMedium<64, 2> medium({"client", "server"});
  co::Transmitter tx(medium.endpoint(0));
  co::SdoClient client(hal::milliseconds(100));
  check_sent(medium);
  // Byte 0: the transfer (bit 0 upload, bits 1-5 the download's size 1..32); then responses.
  const bool upload = (data[0] & 1) != 0;
  const std::size_t dsize = 1 + ((data[0] >> 1) & 0x1F);
  std::uint8_t value[co::kMaxObjectSize];
  for (std::size_t i = 0; i < dsize; ++i) value[i] = static_cast<std::uint8_t>(i * 37 + data[1]);
  const bool started = upload ? client.start_upload(5, 0x1008, 0, 0, tx)
                              : client.start_download(5, 0x2001, 0, std::span<const std::uint8_t>(value, dsize), 0, tx);
  ILC_FUZZ_CHECK(started);
  data += 2;
  size -= 2;
  hal::Nanos now = 0;
  std::uint32_t announced = 0;  // the size in the server's initiate response (its first well-formed answer)
  bool initiate_answered = false;
  while (size > 0 && client.busy()) {
    const std::uint8_t control = data[0];
    ++data;
    --size;
    std::uint8_t bytes[8] = {};
    const std::size_t n = size < 8 ? size : 8;
    std::memcpy(bytes, data, n);
    data += n;
    size -= n;
    now += static_cast<hal::Nanos>(control & 0x7) * hal::milliseconds(30);
    (void)client.process(now, tx);
    if (!client.busy()) break;
    const std::size_t dlc = (control & 0x80) != 0 ? 7 : 8;
    const std::uint16_t cob = (control & 0x40) != 0 ? 0x586 : 0x585;
    const auto f = hal::CanFrame::classic(cob, std::span<const std::uint8_t>(bytes, dlc));
    const bool consumed = f && client.on_frame({f.value(), now}, tx);
    if (consumed && dlc == 8 && !initiate_answered) {
      initiate_answered = true;
      if ((bytes[0] >> 5) == 2 && (bytes[0] & 0x03) == 0x01)
        announced = static_cast<std::uint32_t>(bytes[4]) | (static_cast<std::uint32_t>(bytes[5]) << 8) |
                    (static_cast<std::uint32_t>(bytes[6]) << 16) | (static_cast<std::uint32_t>(bytes[7]) << 24);
    }
    check_sent(medium);
  }
  ILC_FUZZ_CHECK(client.data().size() <= co::kMaxObjectSize);
  if (client.state() == co::SdoTransferState::kDone && upload && announced != 0 && client.data().size() > 4)
    ILC_FUZZ_CHECK(client.data().size() == announced);
  if (!upload && client.state() == co::SdoTransferState::kDone) ILC_FUZZ_CHECK(client.data().empty());
  // Whatever happened, the timeout ends a transfer still running.
  (void)client.process(now + hal::seconds(1), tx);
  ILC_FUZZ_CHECK(!client.busy());
  check_sent(medium);
  return 0;
}
