// Stored ZIP archives: round trip, the standard CRC-32 check value, determinism and bad archives.
#include "formwerk/core/zip.h"

#include <gtest/gtest.h>

#include <string>

#include "formwerk/core/error.h"

using namespace formwerk;

namespace {
std::vector<uint8_t> bytes_of(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }
}  // namespace

TEST(Zip, Crc32MatchesTheStandardCheckValue) {
  const std::string s = "123456789";  // the CRC-32/ISO-HDLC check input
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST(Zip, EntriesRoundTripInOrderAndTheBytesAreDeterministic) {
  std::vector<ZipEntry> in;
  in.push_back({"animation.json", bytes_of("{\"frames\":2}")});
  std::vector<uint8_t> big(300000);
  for (size_t i = 0; i < big.size(); ++i) big[i] = uint8_t((i * 2654435761u) >> 13);
  in.push_back({"frames/step_0000.glb", big});
  in.push_back({"empty.txt", {}});
  const std::vector<uint8_t> zip = write_zip(in);
  EXPECT_EQ(zip, write_zip(in));
  ASSERT_GE(zip.size(), 4u);
  EXPECT_EQ(zip[0], 'P');
  EXPECT_EQ(zip[1], 'K');
  const std::vector<ZipEntry> out = read_zip(zip.data(), zip.size());
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].name, in[i].name);
    EXPECT_EQ(out[i].data, in[i].data);
  }
}

TEST(Zip, CorruptTruncatedAndBadlyNamedArchivesGiveClearErrors) {
  std::vector<ZipEntry> in{{"a.bin", bytes_of("hello growth rings")}};
  std::vector<uint8_t> zip = write_zip(in);
  std::vector<uint8_t> flipped = zip;
  flipped[30 + 5 + 2] ^= 0x40;  // a byte of the payload
  try {
    read_zip(flipped.data(), flipped.size());
    FAIL() << "a payload with a flipped bit was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_zip(zip.data(), zip.size() / 2), Error);
  EXPECT_THROW(read_zip(zip.data(), 10), Error);
  const std::vector<uint8_t> junk = bytes_of(std::string(100, 'x'));
  EXPECT_THROW(read_zip(junk.data(), junk.size()), Error);
  EXPECT_THROW(write_zip({{"", {}}}), Error);
  EXPECT_THROW(write_zip({{"../up.glb", {}}}), Error);
  EXPECT_THROW(write_zip({{"/abs.glb", {}}}), Error);
  EXPECT_THROW(write_zip({{"x.glb", {}}, {"x.glb", {}}}), Error);
}
