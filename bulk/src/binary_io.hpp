#pragma once
// Raw little-endian reads and writes of trivially copyable values and arrays, for
// snapshots and checkpoints; every failure throws with what failed.
#include <cstdint>
#include <cstdio>
#include <stdexcept>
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
template <class T>
void put_vec(std::FILE* f, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  put(f, n);
  if (n && std::fwrite(v.data(), sizeof(T), n, f) != n) throw std::runtime_error("bulk: write failed");
}
template <class T>
void get_vec(std::FILE* f, std::vector<T>& v) {
  std::uint64_t n = 0;
  get(f, n);
  if (n > (1ull << 34)) throw std::runtime_error("bulk: checkpoint corrupt (array length)");
  v.resize(n);
  if (n && std::fread(v.data(), sizeof(T), n, f) != n) throw std::runtime_error("bulk: checkpoint truncated");
}

}  // namespace mesocontact::bulk::detail
