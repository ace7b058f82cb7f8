#pragma once
// The portable checkpoint (restart file) of a bulk run, readable by another build of the same
// version of mesocontact (bulk/README.md, "Checkpoints"):
//
//   "MESOCKPT"  u32 version (4)
//   u64 n, then n bytes of text: the run by name and coefficients, one "key = value" per line
//     (the normal law by its registry name and parameters, the tangential spring, the geometry,
//     the time step, gravity, skin, time, steps, the history fields the law declares)
//   named sections: u32 name length, the name, u8 element type ('d' f64, 'I' u32, 'B' u8,
//     'b' i8), u64 count, the elements (little-endian)
//   u32 CRC-32 of every byte before it
//
// Numbers in the text are written in the shortest form that reads back to the same double, so
// that a restarted run is bit-identical. A missing key or section, a wrong size, an unknown
// law or a value no run writes is refused with the key's name.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mesocontact/bulk/simulation.hpp"

namespace mesocontact::bulk::detail {

constexpr std::uint32_t kCheckpointVersion = 4;  // 4: portable (text configuration, named sections)

class CheckpointWriter {
 public:
  void key(const std::string& name, const std::string& value);
  void key(const std::string& name, double value);
  void section(const std::string& name, const std::vector<double>& v);
  void section(const std::string& name, const std::vector<Vec3>& v);
  void section(const std::string& name, const std::vector<std::uint32_t>& v);
  void section(const std::string& name, const std::vector<std::uint8_t>& v);
  void section(const std::string& name, const std::vector<std::int8_t>& v);
  // The file, written to path + ".part" and renamed (a crash never leaves half a checkpoint).
  void write(const std::string& path) const;

 private:
  template <class T>
  void raw(const std::string& name, char type, const T* data, std::size_t count);
  std::string text_;
  std::vector<unsigned char> body_;
};

class CheckpointReader {
 public:
  explicit CheckpointReader(const std::string& path);  // verifies magic, version, checksum and layout
  [[nodiscard]] bool has(const std::string& key) const { return keys_.count(key) != 0; }
  [[nodiscard]] const std::string& text(const std::string& key) const;
  [[nodiscard]] double number(const std::string& key) const;
  [[nodiscard]] long integer(const std::string& key) const;
  // A section with exactly `count` elements (of 3 doubles for Vec3).
  [[nodiscard]] std::vector<double> doubles(const std::string& name, std::size_t count) const;
  [[nodiscard]] std::vector<Vec3> vectors(const std::string& name, std::size_t count) const;
  [[nodiscard]] std::vector<std::uint32_t> u32(const std::string& name, std::size_t count) const;
  [[nodiscard]] std::vector<std::uint8_t> u8(const std::string& name, std::size_t count) const;
  [[nodiscard]] std::vector<std::int8_t> i8(const std::string& name, std::size_t count) const;
  [[nodiscard]] std::size_t count(const std::string& name) const;  // elements of a section
  [[nodiscard]] bool has_section(const std::string& name) const { return sections_.count(name) != 0; }

 private:
  struct Section {
    char type;
    std::size_t count, offset;
  };
  template <class T>
  std::vector<T> get(const std::string& name, char type, std::size_t count) const;
  std::string path_;
  std::vector<unsigned char> bytes_;
  std::map<std::string, std::string> keys_;
  std::map<std::string, Section> sections_;
};

// The run's configuration as keys, and back (refusing unknown names and invalid values).
void write_config(CheckpointWriter& w, const Config& c);
Config read_config(const CheckpointReader& r);

}  // namespace mesocontact::bulk::detail
