// Stored ZIP archives (PKWARE APPNOTE 6.3: local file headers, central directory, end record).
#include "formwerk/core/zip.h"

#include <array>
#include <set>

#include "formwerk/core/error.h"

namespace formwerk {

namespace {
const std::array<uint32_t, 256>& crc_table() {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  return table;
}

void put16(std::vector<uint8_t>& out, uint32_t v) {
  out.push_back(uint8_t(v & 0xff));
  out.push_back(uint8_t((v >> 8) & 0xff));
}
void put32(std::vector<uint8_t>& out, uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}
uint32_t get16(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8; }
uint32_t get32(const uint8_t* p) { return get16(p) | get16(p + 2) << 16; }

constexpr uint32_t kLocal = 0x04034b50, kCentral = 0x02014b50, kEnd = 0x06054b50;
constexpr uint32_t kDosDate = (0u << 9) | (1u << 5) | 1u;  // 1980-01-01
constexpr uint64_t kLimit = 0xffffffffull;

void check_name(const std::string& name, std::set<std::string>& seen) {
  if (name.empty() || name.size() > 0xffff) throw Error("zip: an entry needs a name of 1 to 65535 bytes");
  if (name[0] == '/' || name.find('\\') != std::string::npos || name.find("..") != std::string::npos)
    throw Error("zip: entry name '" + name + "' must be a relative path without '..' or '\\'");
  if (!seen.insert(name).second) throw Error("zip: duplicate entry name '" + name + "'");
}
}  // namespace

uint32_t crc32(const uint8_t* data, size_t size) {
  const auto& t = crc_table();
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < size; ++i) c = t[(c ^ data[i]) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

std::vector<uint8_t> write_zip(const std::vector<ZipEntry>& entries) {
  if (entries.size() > 0xffff) throw Error("zip: at most 65535 entries");
  std::set<std::string> seen;
  uint64_t total = 22;
  for (const ZipEntry& e : entries) {
    check_name(e.name, seen);
    total += 30 + 46 + 2 * e.name.size() + e.data.size();
  }
  if (total > kLimit) throw Error("zip: the archive would exceed 4 GiB (ZIP64 is not supported)");
  std::vector<uint8_t> out, central;
  out.reserve(size_t(total));
  for (const ZipEntry& e : entries) {
    const uint32_t crc = crc32(e.data.data(), e.data.size()), size = uint32_t(e.data.size()), offset = uint32_t(out.size());
    put32(out, kLocal);
    put16(out, 20);  // version needed: 2.0
    put16(out, 0x0800);  // flags: UTF-8 names
    put16(out, 0);   // stored
    put16(out, 0);   // time 00:00
    put16(out, kDosDate);
    put32(out, crc);
    put32(out, size);
    put32(out, size);
    put16(out, uint32_t(e.name.size()));
    put16(out, 0);
    out.insert(out.end(), e.name.begin(), e.name.end());
    out.insert(out.end(), e.data.begin(), e.data.end());
    put32(central, kCentral);
    put16(central, 20);  // made by: 2.0, MS-DOS attributes
    put16(central, 20);
    put16(central, 0x0800);
    put16(central, 0);
    put16(central, 0);
    put16(central, kDosDate);
    put32(central, crc);
    put32(central, size);
    put32(central, size);
    put16(central, uint32_t(e.name.size()));
    put16(central, 0);  // extra
    put16(central, 0);  // comment
    put16(central, 0);  // disk
    put16(central, 0);  // internal attributes
    put32(central, 0);  // external attributes
    put32(central, offset);
    central.insert(central.end(), e.name.begin(), e.name.end());
  }
  const uint32_t cd_offset = uint32_t(out.size()), cd_size = uint32_t(central.size());
  out.insert(out.end(), central.begin(), central.end());
  put32(out, kEnd);
  put16(out, 0);
  put16(out, 0);
  put16(out, uint32_t(entries.size()));
  put16(out, uint32_t(entries.size()));
  put32(out, cd_size);
  put32(out, cd_offset);
  put16(out, 0);
  return out;
}

std::vector<ZipEntry> read_zip(const uint8_t* data, size_t size) {
  if (size < 22) throw Error("zip: too short to be an archive");
  // The end record: its signature within the last 22 + 65535 bytes (after a comment).
  size_t end = size_t(-1);
  for (size_t i = size - 22 + 1; i-- > 0 && size - i <= 22 + 0xffff;)
    if (get32(data + i) == kEnd) {
      end = i;
      break;
    }
  if (end == size_t(-1)) throw Error("zip: no end of central directory record (not a zip archive or truncated)");
  const uint32_t count = get16(data + end + 10), cd_size = get32(data + end + 12), cd_offset = get32(data + end + 16);
  if (uint64_t(cd_offset) + cd_size > end) throw Error("zip: the central directory lies outside the archive");
  std::vector<ZipEntry> entries;
  size_t p = cd_offset;
  for (uint32_t k = 0; k < count; ++k) {
    if (p + 46 > end || get32(data + p) != kCentral) throw Error("zip: corrupt central directory");
    const uint32_t method = get16(data + p + 10), crc = get32(data + p + 16), csize = get32(data + p + 20),
                   usize = get32(data + p + 24), nlen = get16(data + p + 28), xlen = get16(data + p + 30),
                   clen = get16(data + p + 32), offset = get32(data + p + 42);
    if (p + 46 + nlen > end) throw Error("zip: corrupt central directory");
    ZipEntry e;
    e.name.assign(reinterpret_cast<const char*>(data + p + 46), nlen);
    if (method != 0 || csize != usize) throw Error("zip: entry '" + e.name + "' is compressed (only stored entries are read)");
    if (uint64_t(offset) + 30 > size || get32(data + offset) != kLocal) throw Error("zip: entry '" + e.name + "' has no local header");
    const uint64_t start = uint64_t(offset) + 30 + get16(data + offset + 26) + get16(data + offset + 28);
    if (start + usize > size) throw Error("zip: entry '" + e.name + "' is truncated");
    e.data.assign(data + start, data + start + usize);
    if (crc32(e.data.data(), e.data.size()) != crc) throw Error("zip: entry '" + e.name + "' fails its CRC check");
    entries.push_back(std::move(e));
    p += 46 + nlen + xlen + clen;
  }
  return entries;
}

}  // namespace formwerk
