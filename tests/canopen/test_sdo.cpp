// The SDO layer: the object dictionary's checks, the server's expedited and
// segmented transfers and every abort it sends, the client against the
// server, and the client's reaction to every kind of bad response. Frames are
// built here byte by byte from CiA 301, not with the code under test.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <initializer_list>
#include <span>
#include <string_view>
#include <vector>

#include "ilc/canopen/object_dictionary.hpp"
#include "ilc/canopen/sdo_client.hpp"
#include "ilc/canopen/sdo_server.hpp"
#include "ilc/hal/static_bus.hpp"

namespace co = ilc::canopen;
namespace hal = ilc::hal;
using co::SdoAbort;
using hal::milliseconds;

namespace {

constexpr std::uint8_t kNode = 5;

// A small dictionary with one object of each kind the tests need.
constexpr std::array<co::ObjectEntry, 9> kEntries{{
    {0x1000, 0, co::DataType::kUnsigned32, co::Access::kConstant, false, 4, 0, 0xFFFFFFFF, "Device type"},
    {0x1008, 0, co::DataType::kVisibleString, co::Access::kConstant, false, 17, 0, 0, "Manufacturer device name"},
    {0x1017, 0, co::DataType::kUnsigned16, co::Access::kReadWrite, false, 2, 0, 0xFFFF, "Producer heartbeat time"},
    {0x2000, 0, co::DataType::kUnsigned8, co::Access::kConstant, false, 1, 0, 0xFF, "Highest sub-index supported"},
    {0x2000, 1, co::DataType::kInteger16, co::Access::kReadWrite, false, 2, -100, 100, "Bounded"},
    {0x2000, 2, co::DataType::kUnsigned32, co::Access::kReadOnly, false, 4, 0, 0xFFFFFFFF, "Counter"},
    {0x2000, 3, co::DataType::kUnsigned8, co::Access::kWriteOnly, false, 1, 0, 0xFF, "Command"},
    {0x2001, 0, co::DataType::kVisibleString, co::Access::kReadWrite, false, 10, 0, 0, "Note"},
    {0x2002, 0, co::DataType::kInteger8, co::Access::kReadWrite, false, 1, -128, 127, "Mode (9 only)"},
}};

struct TestValues final : co::ObjectValues {
  std::uint16_t heartbeat = 50;
  std::int16_t bounded = 7;
  std::uint32_t counter = 0xA1B2C3D4;
  std::uint8_t command = 0;
  std::array<char, 10> note{'0', '1', '2', '3', '4', '5', '6', '7', '8', '9'};
  std::int8_t mode = 9;
  int writes = 0;

  void read(const co::ObjectEntry& e, std::span<std::uint8_t> out) const noexcept override {
    switch (e.index) {
      case 0x1000: co::encode_integer(0x00020192, out); break;
      case 0x1008: std::memcpy(out.data(), "ilc-servo test od", 17); break;
      case 0x1017: co::encode_integer(heartbeat, out); break;
      case 0x2000:
        if (e.sub == 0) co::encode_integer(3, out);
        if (e.sub == 1) co::encode_integer(bounded, out);
        if (e.sub == 2) co::encode_integer(counter, out);
        break;
      case 0x2001: std::memcpy(out.data(), note.data(), note.size()); break;
      case 0x2002: co::encode_integer(mode, out); break;
      default: break;
    }
  }
  SdoAbort write(const co::ObjectEntry& e, std::span<const std::uint8_t> v) noexcept override {
    const std::int64_t x = co::decode_integer(e.type, v);
    switch (e.index) {
      case 0x1017: heartbeat = static_cast<std::uint16_t>(x); break;
      case 0x2000:
        if (e.sub == 1) bounded = static_cast<std::int16_t>(x);
        if (e.sub == 3) command = static_cast<std::uint8_t>(x);
        break;
      case 0x2001: std::memcpy(note.data(), v.data(), note.size()); break;
      case 0x2002:
        if (x != 9) return SdoAbort::kInvalidValue;  // the owner refuses what the table allows
        mode = static_cast<std::int8_t>(x);
        break;
      default: return SdoAbort::kGeneralError;
    }
    ++writes;
    return SdoAbort::kNone;
  }
};

using Bytes = std::array<std::uint8_t, 8>;

// Client (endpoint 0) and server (endpoint 1) on an in-image bus.
struct Fixture : ::testing::Test {
  hal::StaticMedium<64, 2> medium{{"client", "server"}};
  TestValues values;
  co::ObjectDictionary od{kEntries, values};
  co::SdoServer server{kNode, milliseconds(100)};
  co::Transmitter client_tx{medium.endpoint(0)};
  co::Transmitter server_tx{medium.endpoint(1)};
  co::SdoClient client{milliseconds(100)};

  // A raw request from the "client" endpoint, handled by the server; returns the server's answers.
  std::vector<Bytes> request(const Bytes& b, std::size_t dlc = 8, std::uint32_t id = 0x600 + kNode) {
    const auto f = hal::CanFrame::classic(id, std::span<const std::uint8_t>(b.data(), dlc)).value();
    EXPECT_EQ(medium.endpoint(0).send(f), hal::Status::kOk);
    serve();
    return answers();
  }
  void serve() {
    hal::ReceivedFrame rx;
    while (medium.endpoint(1).receive(rx, 0) == hal::Status::kOk) {
      if (rx.frame.id() == 0x600 + kNode) server.on_request(rx, od, server_tx);
    }
  }
  std::vector<Bytes> answers() {
    std::vector<Bytes> out;
    hal::ReceivedFrame rx;
    while (medium.endpoint(0).receive(rx, 0) == hal::Status::kOk) {
      EXPECT_EQ(rx.frame.id(), 0x580U + kNode);
      EXPECT_EQ(rx.frame.size(), 8U);
      Bytes b{};
      for (std::size_t i = 0; i < 8; ++i) b[i] = rx.frame[i];
      out.push_back(b);
    }
    return out;
  }
  // Runs client and server until the bus is quiet.
  void run() {
    for (int i = 0; i < 100; ++i) {
      serve();
      hal::ReceivedFrame rx;
      bool any = false;
      while (medium.endpoint(0).receive(rx, 0) == hal::Status::kOk) {
        any = true;
        (void)client.on_frame(rx, client_tx);
      }
      if (!any) return;
    }
  }
};

Bytes upload_request(std::uint16_t index, std::uint8_t sub) {
  return {0x40, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0, 0};
}
Bytes expedited_download(std::uint16_t index, std::uint8_t sub, std::initializer_list<std::uint8_t> data) {
  Bytes b{static_cast<std::uint8_t>(0x23 | ((4 - data.size()) << 2)), static_cast<std::uint8_t>(index),
          static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0, 0};
  std::size_t i = 4;
  for (std::uint8_t d : data) b[i++] = d;
  return b;
}
Bytes segmented_download(std::uint16_t index, std::uint8_t sub, std::uint32_t size) {
  return {0x21, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub,
          static_cast<std::uint8_t>(size), static_cast<std::uint8_t>(size >> 8), 0, 0};
}
std::uint32_t abort_code(const Bytes& b) {
  return static_cast<std::uint32_t>(b[4] | (b[5] << 8) | (b[6] << 16) | (static_cast<std::uint32_t>(b[7]) << 24));
}
// The one answer is an abort for index:sub with `code`.
void expect_abort(const std::vector<Bytes>& a, std::uint16_t index, std::uint8_t sub, SdoAbort code) {
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0][0], 0x80);
  EXPECT_EQ(a[0][1] | (a[0][2] << 8), index);
  EXPECT_EQ(a[0][3], sub);
  EXPECT_EQ(abort_code(a[0]), static_cast<std::uint32_t>(code)) << co::to_string(code);
}

}  // namespace

// ------------------------------------------------------------------ dictionary

TEST(ObjectDictionary, IntegersDecodeWithTheirTypesSign) {
  const std::array<std::uint8_t, 2> m{0xFE, 0xFF};
  EXPECT_EQ(co::decode_integer(co::DataType::kInteger16, m), -2);
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned16, m), 0xFFFE);
  const std::array<std::uint8_t, 1> b{0x80};
  EXPECT_EQ(co::decode_integer(co::DataType::kInteger8, b), -128);
  const std::array<std::uint8_t, 4> w{0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned32, w), 0xFFFFFFFFLL);
  EXPECT_EQ(co::decode_integer(co::DataType::kInteger32, w), -1);
}

TEST(ObjectDictionary, FindTellsAMissingObjectFromAMissingSubIndex) {
  TestValues v;
  co::ObjectDictionary od(kEntries, v);
  SdoAbort why = SdoAbort::kNone;
  EXPECT_NE(od.find(0x2000, 2, why), nullptr);
  EXPECT_EQ(od.find(0x2000, 9, why), nullptr);
  EXPECT_EQ(why, SdoAbort::kSubIndexDoesNotExist);
  EXPECT_EQ(od.find(0x3000, 0, why), nullptr);
  EXPECT_EQ(why, SdoAbort::kObjectDoesNotExist);
}

TEST(SdoAbortCodes, EveryCodeHasItsOwnName) {
  const SdoAbort all[] = {SdoAbort::kToggleBitNotAlternated, SdoAbort::kProtocolTimedOut,
                          SdoAbort::kCommandSpecifierInvalid, SdoAbort::kOutOfMemory, SdoAbort::kUnsupportedAccess,
                          SdoAbort::kWriteOnly, SdoAbort::kReadOnly, SdoAbort::kObjectDoesNotExist,
                          SdoAbort::kNotMappable, SdoAbort::kPdoLengthExceeded, SdoAbort::kParameterIncompatible,
                          SdoAbort::kLengthMismatch, SdoAbort::kLengthTooHigh, SdoAbort::kLengthTooLow,
                          SdoAbort::kSubIndexDoesNotExist, SdoAbort::kInvalidValue, SdoAbort::kValueTooHigh,
                          SdoAbort::kValueTooLow, SdoAbort::kGeneralError, SdoAbort::kNotInPresentDeviceState};
  for (SdoAbort a : all) {
    EXPECT_STRNE(co::to_string(a), "unknown abort code");
    for (SdoAbort b : all) {
      if (a != b) {
        EXPECT_STRNE(co::to_string(a), co::to_string(b));
      }
    }
  }
  EXPECT_STREQ(co::abort_name(0x06020000), "object does not exist in the object dictionary");
  EXPECT_STREQ(co::abort_name(0x12345678), "unknown abort code");
}

// ------------------------------------------------------------------ server: transfers

TEST_F(Fixture, ExpeditedUploadCarriesTheSizeOfEachType) {
  auto a = request(upload_request(0x1017, 0));
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0], (Bytes{0x4B, 0x17, 0x10, 0x00, 50, 0, 0, 0}));  // scs 2, n = 2, e, s
  a = request(upload_request(0x1000, 0));
  EXPECT_EQ(a[0], (Bytes{0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  a = request(upload_request(0x2000, 0));
  EXPECT_EQ(a[0], (Bytes{0x4F, 0x00, 0x20, 0x00, 3, 0, 0, 0}));
  EXPECT_EQ(server.counters().uploads, 3U);
}

TEST_F(Fixture, ExpeditedDownloadStoresTheValueAndConfirms) {
  auto a = request(expedited_download(0x1017, 0, {0x64, 0x00}));
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0], (Bytes{0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(values.heartbeat, 100);
  // Size not indicated (e = 1, s = 0): the object's own size is taken.
  a = request(Bytes{0x22, 0x00, 0x20, 0x01, 0xF6, 0xFF, 0xAA, 0xAA});
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0][0], 0x60);
  EXPECT_EQ(values.bounded, -10);
}

TEST_F(Fixture, SegmentedUploadTogglesAndMarksTheLastSegment) {
  auto a = request(upload_request(0x1008, 0));
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0], (Bytes{0x41, 0x08, 0x10, 0x00, 17, 0, 0, 0}));  // s, size 17
  std::string text;
  std::uint8_t t = 0;
  for (int seg = 0; seg < 3; ++seg) {
    a = request(Bytes{static_cast<std::uint8_t>(0x60 | t), 0, 0, 0, 0, 0, 0, 0});
    ASSERT_EQ(a.size(), 1U);
    EXPECT_EQ(a[0][0] & 0xE0, 0x00);
    EXPECT_EQ(a[0][0] & 0x10, t);
    const int n = 7 - ((a[0][0] >> 1) & 7);
    for (int i = 0; i < n; ++i) text.push_back(static_cast<char>(a[0][1 + i]));
    EXPECT_EQ((a[0][0] & 1) != 0, seg == 2);
    t ^= 0x10;
  }
  EXPECT_EQ(text, "ilc-servo test od");
  EXPECT_FALSE(server.busy());
}

TEST_F(Fixture, SegmentedDownloadIsStoredOnlyWithItsLastSegment) {
  auto a = request(segmented_download(0x2001, 0, 10));
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0], (Bytes{0x60, 0x01, 0x20, 0x00, 0, 0, 0, 0}));
  a = request(Bytes{0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g'});
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0][0], 0x20);
  EXPECT_EQ(values.note[0], '0') << "not stored before the last segment";
  a = request(Bytes{static_cast<std::uint8_t>(0x10 | (4 << 1) | 1), 'h', 'i', 'j', 0, 0, 0, 0});
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0][0], 0x30);
  EXPECT_EQ(std::string_view(values.note.data(), 10), "abcdefghij");
  EXPECT_EQ(server.counters().downloads, 1U);
}

// ------------------------------------------------------------------ server: every abort

TEST_F(Fixture, AbortsForObjectsThatDoNotExist) {
  expect_abort(request(upload_request(0x3000, 0)), 0x3000, 0, SdoAbort::kObjectDoesNotExist);
  expect_abort(request(upload_request(0x2000, 7)), 0x2000, 7, SdoAbort::kSubIndexDoesNotExist);
  expect_abort(request(expedited_download(0x3000, 0, {1})), 0x3000, 0, SdoAbort::kObjectDoesNotExist);
  expect_abort(request(expedited_download(0x2000, 7, {1})), 0x2000, 7, SdoAbort::kSubIndexDoesNotExist);
}

TEST_F(Fixture, AbortsForTheWrongAccess) {
  expect_abort(request(expedited_download(0x2000, 2, {1, 2, 3, 4})), 0x2000, 2, SdoAbort::kReadOnly);
  expect_abort(request(expedited_download(0x1000, 0, {1, 2, 3, 4})), 0x1000, 0, SdoAbort::kReadOnly);
  expect_abort(request(segmented_download(0x1008, 0, 17)), 0x1008, 0, SdoAbort::kReadOnly);
  expect_abort(request(upload_request(0x2000, 3)), 0x2000, 3, SdoAbort::kWriteOnly);
  EXPECT_EQ(values.counter, 0xA1B2C3D4U);
  EXPECT_EQ(values.writes, 0);
}

TEST_F(Fixture, AbortsForTheWrongLengthAndLeavesTheValue) {
  expect_abort(request(expedited_download(0x1017, 0, {1, 2, 3})), 0x1017, 0, SdoAbort::kLengthTooHigh);
  expect_abort(request(expedited_download(0x1017, 0, {1})), 0x1017, 0, SdoAbort::kLengthTooLow);
  expect_abort(request(segmented_download(0x2001, 0, 11)), 0x2001, 0, SdoAbort::kLengthTooHigh);
  expect_abort(request(segmented_download(0x2001, 0, 9)), 0x2001, 0, SdoAbort::kLengthTooLow);
  EXPECT_EQ(values.heartbeat, 50);
  // Segments: more data than announced, and a last segment that ends short.
  (void)request(segmented_download(0x2001, 0, 10));
  (void)request(Bytes{0x00, 1, 2, 3, 4, 5, 6, 7});
  expect_abort(request(Bytes{0x10 | 1, 1, 2, 3, 4, 5, 6, 7}), 0x2001, 0, SdoAbort::kLengthTooHigh);
  (void)request(segmented_download(0x2001, 0, 10));
  (void)request(Bytes{0x00, 1, 2, 3, 4, 5, 6, 7});
  expect_abort(request(Bytes{static_cast<std::uint8_t>(0x10 | (5 << 1) | 1), 1, 2, 0, 0, 0, 0, 0}), 0x2001, 0,
               SdoAbort::kLengthTooLow);
  EXPECT_EQ(values.note[0], '0');
  EXPECT_FALSE(server.busy());
}

TEST_F(Fixture, AbortsForValuesOutOfRangeOrRefusedByTheOwner) {
  expect_abort(request(expedited_download(0x2000, 1, {101, 0})), 0x2000, 1, SdoAbort::kValueTooHigh);
  expect_abort(request(expedited_download(0x2000, 1, {0x9B, 0xFF})), 0x2000, 1, SdoAbort::kValueTooLow);  // -101
  expect_abort(request(expedited_download(0x2002, 0, {3})), 0x2002, 0, SdoAbort::kInvalidValue);
  EXPECT_EQ(values.bounded, 7);
  EXPECT_EQ(values.mode, 9);
  EXPECT_EQ(values.writes, 0);
}

TEST_F(Fixture, AbortsForProtocolErrors) {
  // A segment without a transfer, a wrong toggle, a block transfer, command 7.
  expect_abort(request(Bytes{0x00, 1, 2, 3, 4, 5, 6, 7}), 0, 0, SdoAbort::kCommandSpecifierInvalid);
  expect_abort(request(Bytes{0x60, 0, 0, 0, 0, 0, 0, 0}), 0, 0, SdoAbort::kCommandSpecifierInvalid);
  (void)request(upload_request(0x1008, 0));
  expect_abort(request(Bytes{0x70, 0, 0, 0, 0, 0, 0, 0}), 0x1008, 0, SdoAbort::kToggleBitNotAlternated);
  EXPECT_FALSE(server.busy());
  (void)request(segmented_download(0x2001, 0, 10));
  expect_abort(request(Bytes{0x10, 1, 2, 3, 4, 5, 6, 7}), 0x2001, 0, SdoAbort::kToggleBitNotAlternated);
  expect_abort(request(Bytes{0xC0, 0x00, 0x20, 0x01, 0, 0, 0, 0}), 0x2000, 1, SdoAbort::kCommandSpecifierInvalid);
  expect_abort(request(Bytes{0xA0, 0x00, 0x20, 0x01, 0, 0, 0, 0}), 0x2000, 1, SdoAbort::kCommandSpecifierInvalid);
  expect_abort(request(Bytes{0xE0, 0x00, 0x20, 0x01, 0, 0, 0, 0}), 0x2000, 1, SdoAbort::kCommandSpecifierInvalid);
  EXPECT_EQ(values.note[0], '0');
}

TEST_F(Fixture, AnOverdueSegmentEndsTheTransferWithATimeout) {
  (void)request(segmented_download(0x2001, 0, 10));
  EXPECT_TRUE(server.busy());
  EXPECT_EQ(server.process(milliseconds(100), server_tx), milliseconds(100) + 1) << "exactly the timeout is not overdue";
  EXPECT_TRUE(answers().empty());
  (void)server.process(milliseconds(101), server_tx);
  expect_abort(answers(), 0x2001, 0, SdoAbort::kProtocolTimedOut);
  EXPECT_FALSE(server.busy());
  EXPECT_EQ(server.counters().timeouts, 1U);
  EXPECT_EQ(server.process(milliseconds(500), server_tx), hal::kNever);
}

TEST_F(Fixture, MalformedFramesAreCountedNotAnswered) {
  EXPECT_TRUE(request(upload_request(0x1017, 0), 7).empty());
  EXPECT_TRUE(request(upload_request(0x1017, 0), 0).empty());
  EXPECT_EQ(server.counters().malformed, 2U);
  const auto rtr = hal::CanFrame::remote(0x600 + kNode, 8).value();
  server.on_request({rtr, 0}, od, server_tx);
  EXPECT_EQ(server.counters().malformed, 3U);
  EXPECT_TRUE(answers().empty());
}

TEST_F(Fixture, AClientAbortDropsTheTransferSilently) {
  (void)request(segmented_download(0x2001, 0, 10));
  EXPECT_TRUE(request(Bytes{0x80, 0x01, 0x20, 0x00, 0x00, 0x00, 0x04, 0x05}).empty());
  EXPECT_FALSE(server.busy());
  EXPECT_EQ(server.counters().aborts_received, 1U);
}

// ------------------------------------------------------------------ client against the server

TEST_F(Fixture, ClientDownloadsAndUploadsExpeditedAndSegmented) {
  const std::array<std::uint8_t, 2> hb{0xC8, 0x00};
  ASSERT_TRUE(client.start_download(kNode, 0x1017, 0, hb, 0, client_tx));
  EXPECT_FALSE(client.start_upload(kNode, 0x1017, 0, 0, client_tx)) << "one transfer at a time";
  run();
  EXPECT_EQ(client.state(), co::SdoTransferState::kDone);
  EXPECT_EQ(values.heartbeat, 200);
  client.acknowledge();

  const std::array<std::uint8_t, 10> note{'A', 'B', 'C', 'D', 'E', 'F', 'G', 'H', 'I', 'J'};
  ASSERT_TRUE(client.start_download(kNode, 0x2001, 0, note, 0, client_tx));
  run();
  EXPECT_EQ(client.state(), co::SdoTransferState::kDone);
  EXPECT_EQ(std::string_view(values.note.data(), 10), "ABCDEFGHIJ");
  client.acknowledge();

  ASSERT_TRUE(client.start_upload(kNode, 0x1008, 0, 0, client_tx));
  run();
  ASSERT_EQ(client.state(), co::SdoTransferState::kDone);
  EXPECT_EQ(std::string_view(reinterpret_cast<const char*>(client.data().data()), client.data().size()),
            "ilc-servo test od");
  client.acknowledge();

  ASSERT_TRUE(client.start_upload(kNode, 0x2000, 2, 0, client_tx));
  run();
  ASSERT_EQ(client.state(), co::SdoTransferState::kDone);
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned32, client.data()), 0xA1B2C3D4);
  EXPECT_EQ(client.counters().completed, 4U);
}

TEST_F(Fixture, ClientReportsTheServersAbort) {
  const std::array<std::uint8_t, 1> v{3};
  ASSERT_TRUE(client.start_download(kNode, 0x2002, 0, v, 0, client_tx));
  run();
  EXPECT_EQ(client.state(), co::SdoTransferState::kAborted);
  EXPECT_TRUE(client.aborted_by_server());
  EXPECT_EQ(client.abort(), SdoAbort::kInvalidValue);
  EXPECT_EQ(client.abort_code(), 0x06090030U);
  client.acknowledge();
  ASSERT_TRUE(client.start_upload(kNode, 0x4000, 0, 0, client_tx));
  run();
  EXPECT_EQ(client.abort(), SdoAbort::kObjectDoesNotExist);
}

TEST_F(Fixture, ClientRefusesWhatItCannotCarry) {
  const std::array<std::uint8_t, co::kMaxObjectSize + 1> big{};
  EXPECT_FALSE(client.start_download(kNode, 0x2001, 0, big, 0, client_tx));
  EXPECT_FALSE(client.start_download(kNode, 0x2001, 0, std::span<const std::uint8_t>{}, 0, client_tx));
  EXPECT_FALSE(client.start_upload(0, 0x1000, 0, 0, client_tx));
  EXPECT_FALSE(client.start_upload(128, 0x1000, 0, 0, client_tx));
  EXPECT_EQ(client.state(), co::SdoTransferState::kIdle);
  EXPECT_TRUE(answers().empty()) << "nothing was sent";
}

// ------------------------------------------------------------------ client: bad responses

struct ClientAlone : ::testing::Test {
  hal::StaticMedium<64, 2> medium{{"client", "server"}};
  co::Transmitter client_tx{medium.endpoint(0)};
  co::SdoClient client{milliseconds(100)};

  // What the client sent (at the "server" endpoint).
  std::vector<Bytes> sent() {
    std::vector<Bytes> out;
    hal::ReceivedFrame rx;
    while (medium.endpoint(1).receive(rx, 0) == hal::Status::kOk) {
      EXPECT_EQ(rx.frame.id(), 0x600U + kNode);
      Bytes b{};
      for (std::size_t i = 0; i < 8; ++i) b[i] = rx.frame[i];
      out.push_back(b);
    }
    return out;
  }
  void respond(const Bytes& b, std::size_t dlc = 8) {
    const auto f = hal::CanFrame::classic(0x580 + kNode, std::span<const std::uint8_t>(b.data(), dlc)).value();
    EXPECT_TRUE(client.on_frame({f, 0}, client_tx));
  }
  void expect_client_abort(SdoAbort code) {
    EXPECT_EQ(client.state(), co::SdoTransferState::kAborted);
    EXPECT_FALSE(client.aborted_by_server());
    EXPECT_EQ(client.abort(), code) << co::to_string(code);
    const auto s = sent();
    ASSERT_FALSE(s.empty());
    EXPECT_EQ(s.back()[0], 0x80);
    EXPECT_EQ(abort_code(s.back()), static_cast<std::uint32_t>(code));
  }
};

TEST_F(ClientAlone, TimesOutAndAbortsTheServer) {
  ASSERT_TRUE(client.start_upload(kNode, 0x1017, 0, milliseconds(10), client_tx));
  EXPECT_EQ(sent().size(), 1U);
  EXPECT_EQ(client.process(milliseconds(110), client_tx), milliseconds(110) + 1);
  EXPECT_TRUE(client.busy());
  (void)client.process(milliseconds(111), client_tx);
  expect_client_abort(SdoAbort::kProtocolTimedOut);
  EXPECT_EQ(client.counters().timeouts, 1U);
}

TEST_F(ClientAlone, AbortsAResponseForAnotherObject) {
  ASSERT_TRUE(client.start_upload(kNode, 0x1017, 0, 0, client_tx));
  (void)sent();
  respond(Bytes{0x4B, 0x18, 0x10, 0x00, 50, 0, 0, 0});
  expect_client_abort(SdoAbort::kGeneralError);
}

TEST_F(ClientAlone, AbortsAResponseWithTheWrongCommand) {
  ASSERT_TRUE(client.start_upload(kNode, 0x1017, 0, 0, client_tx));
  (void)sent();
  respond(Bytes{0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0});  // a download confirmation to an upload
  expect_client_abort(SdoAbort::kCommandSpecifierInvalid);
}

TEST_F(ClientAlone, AbortsASegmentWithTheWrongToggle) {
  ASSERT_TRUE(client.start_upload(kNode, 0x1008, 0, 0, client_tx));
  respond(Bytes{0x41, 0x08, 0x10, 0x00, 14, 0, 0, 0});
  respond(Bytes{0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g'});
  respond(Bytes{0x00, 'h', 'i', 'j', 'k', 'l', 'm', 'n'});  // toggle should be 1
  expect_client_abort(SdoAbort::kToggleBitNotAlternated);
  EXPECT_TRUE(client.data().empty());
}

TEST_F(ClientAlone, AbortsAnUploadLargerThanItHoldsOrThanAnnounced) {
  ASSERT_TRUE(client.start_upload(kNode, 0x1008, 0, 0, client_tx));
  respond(Bytes{0x41, 0x08, 0x10, 0x00, 33, 0, 0, 0});
  expect_client_abort(SdoAbort::kOutOfMemory);
  client.acknowledge();
  ASSERT_TRUE(client.start_upload(kNode, 0x1008, 0, 0, client_tx));
  respond(Bytes{0x41, 0x08, 0x10, 0x00, 5, 0, 0, 0});
  respond(Bytes{0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g'});
  expect_client_abort(SdoAbort::kLengthTooHigh);
  client.acknowledge();
  ASSERT_TRUE(client.start_upload(kNode, 0x1008, 0, 0, client_tx));
  respond(Bytes{0x41, 0x08, 0x10, 0x00, 9, 0, 0, 0});
  respond(Bytes{static_cast<std::uint8_t>(0x00 | (3 << 1) | 1), 'a', 'b', 'c', 'd', 0, 0, 0});
  expect_client_abort(SdoAbort::kLengthTooLow);
}

TEST_F(ClientAlone, IgnoresOtherFramesAndCountsMalformedResponses) {
  ASSERT_TRUE(client.start_upload(kNode, 0x1017, 0, 0, client_tx));
  const auto other = hal::CanFrame::classic(0x581 + kNode, Bytes{}).value();
  EXPECT_FALSE(client.on_frame({other, 0}, client_tx));
  respond(Bytes{0x4B, 0x17, 0x10, 0x00, 50, 0, 0, 0}, 7);
  EXPECT_EQ(client.counters().malformed, 1U);
  EXPECT_TRUE(client.busy()) << "a malformed response is left to the timeout";
  respond(Bytes{0x4B, 0x17, 0x10, 0x00, 50, 0, 0, 0});
  ASSERT_EQ(client.state(), co::SdoTransferState::kDone);
  EXPECT_EQ(co::decode_integer(co::DataType::kUnsigned16, client.data()), 50);
}
