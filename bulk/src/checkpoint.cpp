// The portable checkpoint (layout in checkpoint.hpp).
#include "checkpoint.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "binary_io.hpp"
#include "mesocontact/version.hpp"

namespace mesocontact::bulk::detail {
namespace {

constexpr char kMagic[8] = {'M', 'E', 'S', 'O', 'C', 'K', 'P', 'T'};
static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian; this host is not");

[[noreturn]] void corrupt(const std::string& path, const std::string& what) {
  throw std::runtime_error("bulk: checkpoint " + path + ": " + what);
}

std::string shortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

template <class T>
void append(std::vector<unsigned char>& out, const T& x) {
  const auto* b = reinterpret_cast<const unsigned char*>(&x);
  out.insert(out.end(), b, b + sizeof(T));
}

}  // namespace

// ---- writer ----
void CheckpointWriter::key(const std::string& name, const std::string& value) {
  if (value.find('\n') != std::string::npos) throw std::logic_error("checkpoint: a value with a newline");
  text_ += name + " = " + value + "\n";
}
void CheckpointWriter::key(const std::string& name, double value) { key(name, shortest(value)); }

template <class T>
void CheckpointWriter::raw(const std::string& name, char type, const T* data, std::size_t count) {
  append(body_, static_cast<std::uint32_t>(name.size()));
  body_.insert(body_.end(), name.begin(), name.end());
  body_.push_back(static_cast<unsigned char>(type));
  append(body_, static_cast<std::uint64_t>(count));
  const auto* b = reinterpret_cast<const unsigned char*>(data);
  body_.insert(body_.end(), b, b + count * sizeof(T));
}
void CheckpointWriter::section(const std::string& name, const std::vector<double>& v) { raw(name, 'd', v.data(), v.size()); }
void CheckpointWriter::section(const std::string& name, const std::vector<Vec3>& v) {
  std::vector<double> flat;
  flat.reserve(3 * v.size());
  for (const Vec3& x : v) flat.push_back(x.x), flat.push_back(x.y), flat.push_back(x.z);
  raw(name, 'd', flat.data(), flat.size());
}
void CheckpointWriter::section(const std::string& name, const std::vector<std::uint32_t>& v) { raw(name, 'I', v.data(), v.size()); }
void CheckpointWriter::section(const std::string& name, const std::vector<std::uint8_t>& v) { raw(name, 'B', v.data(), v.size()); }
void CheckpointWriter::section(const std::string& name, const std::vector<std::int8_t>& v) { raw(name, 'b', v.data(), v.size()); }

void CheckpointWriter::write(const std::string& path) const {
  std::vector<unsigned char> out(kMagic, kMagic + 8);
  append(out, kCheckpointVersion);
  append(out, static_cast<std::uint64_t>(text_.size()));
  out.insert(out.end(), text_.begin(), text_.end());
  out.insert(out.end(), body_.begin(), body_.end());
  append(out, crc32(out.data(), out.size()));
  const std::string tmp = path + ".part";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("bulk: cannot write " + tmp);
  const bool ok = std::fwrite(out.data(), 1, out.size(), f) == out.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("bulk: write failed: " + tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("bulk: cannot write " + path);
}

// ---- reader ----
CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  {
    std::FILE* probe = std::fopen(path.c_str(), "rb");  // a missing file says so first
    if (!probe) throw std::runtime_error("bulk: cannot open " + path);
    char magic[8];
    const bool is = std::fread(magic, 1, 8, probe) == 8 && std::memcmp(magic, kMagic, 8) == 0;
    std::uint32_t version = 0;
    const bool has_version = std::fread(&version, 4, 1, probe) == 1;
    std::fclose(probe);
    if (!is) throw std::runtime_error("bulk: " + path + " is not a mesocontact checkpoint");
    if (!has_version || version != kCheckpointVersion)
      throw std::runtime_error("bulk: checkpoint " + path + " has format version " + std::to_string(version) + "; this build (" +
                               std::string(mesocontact::version) + ") reads version " + std::to_string(kCheckpointVersion));
  }
  bytes_ = verified(path, "checkpoint");
  const std::size_t end = bytes_.size() - 4;
  std::size_t at = 12;
  auto take = [&](std::size_t n, const char* what) {
    if (n > end - at) corrupt(path_, std::string("truncated in ") + what);
    const std::size_t here = at;
    at += n;
    return here;
  };
  std::uint64_t n = 0;
  std::memcpy(&n, &bytes_[take(8, "the text length")], 8);
  if (n > end - at) corrupt(path_, "text length " + std::to_string(n) + " beyond the file");
  const std::string text(reinterpret_cast<const char*>(&bytes_[take(static_cast<std::size_t>(n), "the text")]),
                         static_cast<std::size_t>(n));
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) corrupt(path_, "a text line without \" = \": " + line.substr(0, 60));
    keys_[line.substr(0, eq)] = line.substr(eq + 3);
  }
  while (at < end) {
    std::uint32_t len = 0;
    std::memcpy(&len, &bytes_[take(4, "a section name length")], 4);
    const std::string name(reinterpret_cast<const char*>(&bytes_[take(len, "a section name")]), len);
    const char type = static_cast<char>(bytes_[take(1, "a section type")]);
    std::uint64_t count = 0;
    std::memcpy(&count, &bytes_[take(8, "a section count")], 8);
    const std::size_t size = type == 'd' ? 8 : type == 'I' ? 4 : type == 'B' || type == 'b' ? 1 : 0;
    if (size == 0) corrupt(path_, "section " + name + " has an unknown element type");
    if (count > (end - at) / size) corrupt(path_, "section " + name + " claims " + std::to_string(count) + " elements beyond the file");
    sections_[name] = {type, static_cast<std::size_t>(count), take(static_cast<std::size_t>(count) * size, "a section")};
  }
}

const std::string& CheckpointReader::text(const std::string& key) const {
  const auto it = keys_.find(key);
  if (it == keys_.end()) corrupt(path_, "the key " + key + " is missing");
  return it->second;
}
double CheckpointReader::number(const std::string& key) const {
  const std::string& s = text(key);
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) corrupt(path_, key + " = " + s + " is not a number");
  return x;
}
long CheckpointReader::integer(const std::string& key) const {
  const double x = number(key);
  if (!(std::fabs(x) < 9e15) || x != std::floor(x)) corrupt(path_, key + " = " + text(key) + " is not an integer");
  return static_cast<long>(x);
}
std::size_t CheckpointReader::count(const std::string& name) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) corrupt(path_, "the section " + name + " is missing");
  return it->second.count;
}
template <class T>
std::vector<T> CheckpointReader::get(const std::string& name, char type, std::size_t count) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) corrupt(path_, "the section " + name + " is missing");
  if (it->second.type != type || it->second.count != count)
    corrupt(path_, "section " + name + " holds " + std::to_string(it->second.count) + " elements of type " +
                       it->second.type + ", expected " + std::to_string(count) + " of type " + type);
  std::vector<T> v(count);
  if (count) std::memcpy(v.data(), &bytes_[it->second.offset], count * sizeof(T));
  return v;
}
std::vector<double> CheckpointReader::doubles(const std::string& name, std::size_t count) const { return get<double>(name, 'd', count); }
std::vector<Vec3> CheckpointReader::vectors(const std::string& name, std::size_t count) const {
  const auto flat = get<double>(name, 'd', 3 * count);
  std::vector<Vec3> v(count);
  for (std::size_t i = 0; i < count; ++i) v[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return v;
}
std::vector<std::uint32_t> CheckpointReader::u32(const std::string& name, std::size_t count) const { return get<std::uint32_t>(name, 'I', count); }
std::vector<std::uint8_t> CheckpointReader::u8(const std::string& name, std::size_t count) const { return get<std::uint8_t>(name, 'B', count); }
std::vector<std::int8_t> CheckpointReader::i8(const std::string& name, std::size_t count) const { return get<std::int8_t>(name, 'b', count); }

// ---- the configuration ----

// A contact model under `prefix` ("law", or a plane's "plane.<k>.law"): the normal law by its
// registry name and its parameters by their table's names (contact/normal_law.hpp), each part
// the same way (<prefix>.<slot> = <name>, <prefix>.<slot>.<name>.<field>).
void write_law(CheckpointWriter& w, const std::string& prefix, const ContactLaw& law) {
  const contact::NormalLaw& n = law.normal;
  w.key(prefix + ".normal", std::string(n.name()));
  for (const auto& [key, value] : n.values()) {
    if (const double* x = std::get_if<double>(&value)) w.key(prefix + ".normal." + key, *x);
    else w.key(prefix + ".normal." + key, std::get<std::string>(value));
  }
  law.for_each_part([&](const auto& part) {
    const std::string slot = prefix + "." + part.what;
    w.key(slot, std::string(part.name()));
    for (const auto& [key, value] : part.values()) {
      const std::string k = slot + "." + part.name() + "." + key;
      if (const double* x = std::get_if<double>(&value)) w.key(k, *x);
      else w.key(k, std::get<std::string>(value));
    }
  });
}

void write_config(CheckpointWriter& w, const Config& c) {
  w.key("mesocontact", mesocontact::version);
  write_law(w, "law", c.law);
  const Geometry& g = c.geometry;
  w.key("geometry.kind", name(g.kind));
  w.key("geometry.length_x", g.length_x);
  w.key("geometry.length_y", g.length_y);
  w.key("geometry.inner_radius", g.inner_radius);
  w.key("geometry.outer_radius", g.outer_radius);
  w.key("geometry.split_radius", g.split_radius);
  w.key("geometry.wedge_angle", g.wedge_angle);
  w.key("geometry.rotation_rate", g.rotation_rate);
  w.key("geometry.walls", g.walls ? 1.0 : 0.0);
  w.key("time_step", c.time_step);
  w.key("gravity.x", c.gravity.x);
  w.key("gravity.y", c.gravity.y);
  w.key("gravity.z", c.gravity.z);
  w.key("skin", c.skin);
  w.key("threads", static_cast<double>(c.threads));
  w.key("max_impact_speed", c.max_impact_speed);
  // the planar walls: their set-up and (as they move) their current point and velocity
  w.key("planes", static_cast<double>(c.planes.size()));
  for (std::size_t k = 0; k < c.planes.size(); ++k) {
    const PlanarWall& pl = c.planes[k];
    const std::string at = "plane." + std::to_string(k) + ".";
    w.key(at + "name", pl.name);
    w.key(at + "motion", name(pl.motion));
    for (auto [what, v] : {std::pair{"point", pl.point}, {"normal", pl.normal}, {"velocity", pl.velocity}})
      w.key(at + what + ".x", v.x), w.key(at + what + ".y", v.y), w.key(at + what + ".z", v.z);
    w.key(at + "target_force", pl.target_force);
    w.key(at + "response_time", pl.response_time);
    w.key(at + "own_law", pl.law ? 1.0 : 0.0);
    if (pl.law) write_law(w, at + "law", *pl.law);
  }
  w.key("background_damping", c.background_damping);
  w.key("background_rotational_damping", c.background_rotational_damping);
}

// The contact model under `prefix` (write_law); a key the file lacks takes the law's default (or,
// under its older name, the value an earlier build wrote); a slot the file lacks was written
// before it existed: the tangential part then under the law's flat keys (law.kt, law.gamma_t,
// law.mu, law.G_star_t), rolling and torsion as none.
ContactLaw read_law(const CheckpointReader& r, const std::string& prefix) {
  ContactLaw law;
  try {
    // The law's own parameters by name; a key the checkpoint lacks takes the law's default
    // (or, under its older name, the value an earlier build wrote).
    const std::string name = r.text(prefix + ".normal");
    contact::NormalLaw::Values given;
    for (const contact::ParameterInfo& p : contact::NormalLaw::parameters_of(name)) {
      std::string key = prefix + ".normal." + std::string(p.field.name);
      if (!r.has(key) && p.alias) key = prefix + ".normal." + std::string(p.alias);
      if (!r.has(key)) continue;
      if (p.option) given.emplace_back(p.field.name, r.text(key));
      else given.emplace_back(p.field.name, r.number(key));
    }
    law.normal = contact::NormalLaw::build(name, given);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("bulk: checkpoint: " + prefix + ".normal: " + e.what());
  }
  // each part by name; a slot the file lacks was written before it existed: the tangential
  // part then under the law's flat keys (law.kt, law.gamma_t, law.mu, law.G_star_t), rolling and
  // torsion as none
  law.for_each_part([&](auto& part) {
    using P = std::decay_t<decltype(part)>;
    const std::string slot = prefix + "." + part.what;
    try {
      if (r.has(slot)) {
        const std::string name = r.text(slot);
        contact::ParameterValues given;
        for (const contact::ParameterInfo& p : P::parameters_of(name)) {
          const std::string key = slot + "." + name + "." + p.field.name;
          if (!r.has(key)) continue;
          if (p.option) given.emplace_back(p.field.name, r.text(key));
          else given.emplace_back(p.field.name, r.number(key));
        }
        part = P::build(name, given);
      } else if (prefix == "law") {
        if constexpr (std::is_same_v<P, contact::TangentialPart>) {
          const double G = r.has("law.G_star_t") ? r.number("law.G_star_t") : 0.0;  // before Mindlin: kt only
          if (G != 0.0) part = contact::MindlinSpring{G, r.number("law.gamma_t"), r.number("law.mu")};
          else part = contact::CoulombSpring{r.number("law.kt"), r.number("law.gamma_t"), r.number("law.mu")};
        } else {
          part = P{};
        }
      } else {
        part = P{};
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("bulk: checkpoint: " + slot + ": " + e.what());
    }
  });
  return law;
}

Config read_config(const CheckpointReader& r) {
  Config c;
  c.law = read_law(r, "law");
  Geometry& g = c.geometry;
  const std::string& kind = r.text("geometry.kind");
  try {
    g.kind = geometry_kind_from_name(kind);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("bulk: checkpoint: geometry.kind: ") + e.what());
  }
  g.length_x = r.number("geometry.length_x");
  g.length_y = r.number("geometry.length_y");
  g.inner_radius = r.number("geometry.inner_radius");
  g.outer_radius = r.number("geometry.outer_radius");
  g.split_radius = r.number("geometry.split_radius");
  g.wedge_angle = r.number("geometry.wedge_angle");
  g.rotation_rate = r.number("geometry.rotation_rate");
  g.walls = r.integer("geometry.walls") != 0;
  c.time_step = r.number("time_step");
  c.gravity = {r.number("gravity.x"), r.number("gravity.y"), r.number("gravity.z")};
  c.skin = r.number("skin");
  c.threads = static_cast<int>(r.integer("threads"));
  c.max_impact_speed = r.number("max_impact_speed");
  // written since the background friction existed (earlier files: off)
  c.background_damping = r.has("background_damping") ? r.number("background_damping") : 0.0;
  const long planes = r.has("planes") ? r.integer("planes") : 0;  // earlier files: none
  if (planes < 0 || planes > 1000) throw std::invalid_argument("bulk: checkpoint: planes = " + std::to_string(planes));
  for (long k = 0; k < planes; ++k) {
    PlanarWall pl;
    const std::string at = "plane." + std::to_string(k) + ".";
    auto vec = [&](const std::string& what) {
      return Vec3{r.number(at + what + ".x"), r.number(at + what + ".y"), r.number(at + what + ".z")};
    };
    pl.name = r.text(at + "name");
    pl.motion = wall_motion_from_name(r.text(at + "motion"));
    pl.point = vec("point"), pl.normal = vec("normal"), pl.velocity = vec("velocity");
    pl.target_force = r.number(at + "target_force");
    pl.response_time = r.number(at + "response_time");
    if (r.integer(at + "own_law") != 0) pl.law = read_law(r, at + "law");
    c.planes.push_back(pl);
  }
  c.background_rotational_damping = r.has("background_rotational_damping") ? r.number("background_rotational_damping") : 0.0;
  return c;
}

}  // namespace mesocontact::bulk::detail
