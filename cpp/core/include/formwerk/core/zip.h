// ZIP archives of stored (uncompressed) entries: how a growth animation (one GLB per frame) is
// downloaded from the web app and written by the CLI. GLB payloads hardly compress, so entries are
// stored; CRC-32 checksums are written and verified. No ZIP64: the archive must stay under 4 GiB.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace formwerk {

struct ZipEntry {
  std::string name;           // path inside the archive ('/' separated, no leading '/', no "..")
  std::vector<uint8_t> data;
};

// The archive's bytes, entries in the given order, with a fixed timestamp (1980-01-01 00:00) so that
// the same entries give the same bytes. Throws formwerk::Error for bad names, duplicate names or an
// archive over 4 GiB.
std::vector<uint8_t> write_zip(const std::vector<ZipEntry>& entries);

// Reads an archive of stored entries (as write_zip writes; other tools' stored archives too).
// Throws formwerk::Error for truncated or corrupt archives, compressed entries and CRC mismatches.
std::vector<ZipEntry> read_zip(const uint8_t* data, size_t size);

uint32_t crc32(const uint8_t* data, size_t size);

}  // namespace formwerk
