#pragma once
// Raw little-endian reads and writes of trivially copyable values (snapshots) and the CRC-32
// trailer of snapshots and checkpoints; every failure throws with what failed.
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace mesocontact::bulk::detail {

template <class T>
void put(std::FILE* f, const T& x) {
  if (std::fwrite(&x, sizeof(T), 1, f) != 1) throw std::runtime_error("bulk: write failed");
}
template <class T>
void get(std::FILE* f, T& x) {
  if (std::fread(&x, sizeof(T), 1, f) != 1) throw std::runtime_error("bulk: checkpoint truncated");
}
// CRC-32 (IEEE 802.3, the polynomial of zlib.crc32), table-driven.
inline std::uint32_t crc32(const unsigned char* p, std::size_t n, std::uint32_t crc = 0) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

// text written to path + ".part", then renamed onto path: an interruption never leaves half a
// file (std::runtime_error naming the file).
inline void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".part";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error("bulk: cannot write " + tmp);
    o << text;
    o.flush();
    if (!o) throw std::runtime_error("bulk: write failed: " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("bulk: cannot write " + path + ": " + ec.message());
}

inline std::vector<unsigned char> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("bulk: cannot open " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Snapshots and checkpoints end with the CRC-32 of every byte before it (u32, little-endian).
inline void append_checksum(const std::string& path) {
  const auto bytes = read_all(path);
  const std::uint32_t crc = crc32(bytes.data(), bytes.size());
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (!f) throw std::runtime_error("bulk: cannot write " + path);
  const bool ok = std::fwrite(&crc, sizeof crc, 1, f) == 1;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("bulk: write failed: " + path);
}
// Throws when the trailing CRC-32 does not match the bytes before it; returns the file.
inline std::vector<unsigned char> verified(const std::string& path, const char* what) {
  auto bytes = read_all(path);
  if (bytes.size() < 4) throw std::runtime_error("bulk: " + path + " is too short to be a " + what);
  std::uint32_t stored = 0;
  for (int k = 3; k >= 0; --k) stored = (stored << 8) | bytes[bytes.size() - 4 + static_cast<std::size_t>(k)];
  const std::uint32_t crc = crc32(bytes.data(), bytes.size() - 4);
  if (crc != stored)
    throw std::runtime_error("bulk: " + path + " is corrupt: its CRC-32 checksum does not match (" + what + ")");
  return bytes;
}

}  // namespace mesocontact::bulk::detail
