// Every file reader against damaged input: checkpoints (Simulation::load), snapshots
// (cg::read_snapshot) and LAMMPS data files (read_lammps_data) read truncated, bit-flipped,
// random and structure-aware mutated files. Each case either reads a valid result or throws a
// std::exception with a message; none crashes, hangs or allocates without bound (.ci/run runs
// this suite under AddressSanitizer and UndefinedBehaviorSanitizer too). Damage the checksum
// cannot miss (truncation, 1-3 flipped bits, random bytes) must be refused.
// Cases per kind: MESOCONTACT_FUZZ_CASES (default 60; deterministic seeds).
#define BOOST_TEST_MODULE readers_fuzz
#include <boost/test/included/unit_test.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mesocontact/bulk/coarse_graining.hpp"
#include "mesocontact/bulk/ring_shear.hpp"
#include "mesocontact/bulk/simulation.hpp"

using namespace mesocontact;
using namespace mesocontact::bulk;
using Bytes = std::vector<unsigned char>;

namespace {

int cases() {
  const char* s = std::getenv("MESOCONTACT_FUZZ_CASES");
  return s ? std::max(1, std::atoi(s)) : 60;
}

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("mesocontact_fuzz_" + std::to_string(::getpid()) + "_" + name)).string();
}
Bytes slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void spit(const std::string& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// CRC-32 (IEEE, zlib's), written here independently of the library's, to re-seal mutated files
// so that the parsers behind the checksum are exercised too.
std::uint32_t crc32(const Bytes& b, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= b[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}
void reseal(Bytes& b) {
  if (b.size() < 4) return;
  const std::uint32_t c = crc32(b, b.size() - 4);
  for (int k = 0; k < 4; ++k) b[b.size() - 4 + static_cast<std::size_t>(k)] = static_cast<unsigned char>(c >> (8 * k));
}

enum class Outcome { read, refused };
// Runs a reader; any exception other than a std::exception (or a crash) fails the test.
template <class F>
Outcome attempt(F&& read, const std::string& what) {
  try {
    read();
    return Outcome::read;
  } catch (const std::bad_alloc&) {
    BOOST_TEST(false, what << ": allocation failure (a size taken from the file unchecked)");
    return Outcome::refused;
  } catch (const std::exception& e) {
    BOOST_TEST(std::string(e.what()).size() > 10, what << ": an exception without a message");
    return Outcome::refused;
  }
}

bool valid(const Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& x = p.position[i];
    if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z) && p.radius[i] > 0 && std::isfinite(p.radius[i]) &&
          p.density[i] > 0 && std::isfinite(p.density[i])))
      return false;
  }
  return true;
}

// The damage every kind of binary file gets; must_refuse says whether the checksum rules it out.
struct Damage {
  Bytes bytes;
  bool must_refuse;
  std::string what;
};
std::vector<Damage> damaged(const Bytes& good, std::uint64_t seed, const std::vector<std::size_t>& fields) {
  std::mt19937_64 g(seed);
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(g() % std::max<std::size_t>(1, n)); };
  std::vector<Damage> out;
  const int n = cases();
  for (int k = 0; k < n; ++k) {
    Bytes b = good;
    b.resize(pick(good.size()));  // truncated anywhere, the empty file included
    out.push_back({b, true, "truncated to " + std::to_string(b.size()) + " bytes"});
  }
  for (int k = 0; k < n; ++k) {
    Bytes b = good;
    const int flips = 1 + static_cast<int>(g() % 3);
    for (int f = 0; f < flips; ++f) b[pick(b.size())] ^= static_cast<unsigned char>(1u << (g() % 8));
    if (b != good) out.push_back({b, true, std::to_string(flips) + " flipped bit(s)"});
  }
  for (int k = 0; k < n; ++k) {
    Bytes b(pick(2 * good.size()) + 1);
    for (auto& c : b) c = static_cast<unsigned char>(g());
    if (k % 2 && b.size() >= 8) std::copy(good.begin(), good.begin() + 12, b.begin());  // a valid magic and version
    out.push_back({b, true, "random bytes"});
  }
  // Behind the checksum: random bytes or extreme values in the header's fields and anywhere,
  // re-sealed with a correct CRC-32, so the parser's own checks must catch them.
  const std::uint64_t extremes[] = {0, 1, 0xFFFFFFFFull, 1ull << 40, ~0ull, 0x7FF8000000000000ull /* NaN */,
                                    0x7FF0000000000000ull /* inf */};
  for (int k = 0; k < n; ++k) {
    Bytes b = good;
    const std::size_t at = k % 2 && !fields.empty() ? fields[pick(fields.size())] : pick(b.size() - 12) & ~std::size_t{7};
    const std::uint64_t v = k % 3 ? extremes[pick(std::size(extremes))] : g();
    for (int q = 0; q < 8 && at + static_cast<std::size_t>(q) + 4 < b.size(); ++q)
      b[at + static_cast<std::size_t>(q)] = static_cast<unsigned char>(v >> (8 * q));
    reseal(b);
    if (b != good) out.push_back({b, false, "re-sealed, 8 bytes at " + std::to_string(at) + " set"});
  }
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(snapshots) {
  auto s = bulk::preset("ci");
  Simulation sim(bulk::simulation_config(s, 1), bulk::fill(s));
  sim.step(2000);  // some contacts
  const std::string good_path = temp("snapshot.bin"), path = temp("snapshot_damaged.bin");
  sim.write_snapshot(good_path);
  const Bytes good = slurp(good_path);
  const auto ok = cg::read_snapshot(good_path);
  BOOST_TEST(ok.contacts.size() > 10u);
  // header: magic 8, version 4, time 8, Omega 8, particles 8 (at 28), contacts 8 (at 36); records follow
  int refused = 0, total = 0;
  for (const auto& d : damaged(good, 1, {12, 20, 28, 36, 44, 44 + 72, 44 + 80})) {
    spit(path, d.bytes);
    cg::Snapshot r;
    const Outcome o = attempt([&] { r = cg::read_snapshot(path); }, "snapshot, " + d.what);
    ++total, refused += o == Outcome::refused;
    if (d.must_refuse) BOOST_TEST((o == Outcome::refused), "snapshot, " << d.what << ": read without complaint");
    if (o == Outcome::read) BOOST_TEST(valid(r.particles), "snapshot, " << d.what << ": read with invalid particles");
  }
  BOOST_TEST_MESSAGE("snapshots: " << refused << " of " << total << " damaged files refused");
  std::filesystem::remove(good_path);
  std::filesystem::remove(path);
}

BOOST_AUTO_TEST_CASE(checkpoints) {
  auto s = bulk::preset("ci");
  Simulation sim(bulk::simulation_config(s, 1), bulk::fill(s));
  sim.step(500);
  const std::string good_path = temp("checkpoint.bin"), path = temp("checkpoint_damaged.bin");
  sim.save(good_path);
  const Bytes good = slurp(good_path);
  BOOST_CHECK_NO_THROW(Simulation::load(good_path, 1));
  int refused = 0, total = 0;
  // header: magic 8, version 4, the text's u64 length (at 12), the text, then named sections
  // (u32 name length, name, u8 type, u64 count, data): damage the text length, the text, and
  // the first section's name length and count
  std::uint64_t text = 0;
  std::memcpy(&text, good.data() + 12, 8);
  const std::size_t first = 20 + static_cast<std::size_t>(text);
  std::uint32_t name = 0;
  std::memcpy(&name, good.data() + first, 4);
  for (const auto& d : damaged(good, 2, {12, 20, 28, first - 8, first, first + 4 + name + 1})) {
    spit(path, d.bytes);
    const Outcome o = attempt([&] { (void)Simulation::load(path, 1); }, "checkpoint, " + d.what);
    ++total, refused += o == Outcome::refused;
    if (d.must_refuse) BOOST_TEST((o == Outcome::refused), "checkpoint, " << d.what << ": loaded without complaint");
  }
  BOOST_TEST_MESSAGE("checkpoints: " << refused << " of " << total << " damaged files refused");
  std::filesystem::remove(good_path);
  std::filesystem::remove(path);
}

BOOST_AUTO_TEST_CASE(a_checkpoint_stores_the_law_by_name_and_reads_older_names) {
  // The law is stored by its registry name and its table's parameter names
  // (law.normal.<name>, contact/normal_law.hpp); Walton-Braun's k2 was written as
  // law.normal.kp by the version-1 writer, and such a file still reads.
  auto s = bulk::preset("ci");
  const double k = s.law.normal.loading_stiffness();
  contact::WaltonBraunLaw wb;
  wb.k1 = k, wb.k2 = 2.5 * k, wb.gamma = 1e-4;
  s.law.normal = wb;
  Simulation sim(bulk::simulation_config(s, 1), bulk::fill(s));
  sim.step(50);
  const std::string path = temp("checkpoint_law.bin");
  sim.save(path);
  Bytes b = slurp(path);
  const std::string text(b.begin(), b.end());
  for (const auto& [key, value] : s.law.normal.values())
    BOOST_TEST(text.find("law.normal." + key) != std::string::npos, key);
  BOOST_TEST(Simulation::load(path, 1).config().law.normal.describe() == s.law.normal.describe());
  const std::size_t at = text.find("law.normal.k2");
  BOOST_REQUIRE(at != std::string::npos);
  b[at + 12] = 'p';  // law.normal.k2 -> law.normal.kp, as version 1 wrote it
  reseal(b);
  spit(path, b);
  const Simulation old = Simulation::load(path, 1);
  BOOST_TEST(old.config().law.normal.describe() == s.law.normal.describe());
  BOOST_TEST(old.config().law.normal.as<contact::WaltonBraunLaw>().k2 == 2.5 * k);
  std::filesystem::remove(path);
}

BOOST_AUTO_TEST_CASE(lammps_data_files) {
  // A small atom_style sphere data file (LAMMPS write_data layout), then damaged text: lines cut,
  // dropped, doubled, numbers replaced by extremes, garbage, and truncation.
  std::ostringstream f;
  f.precision(17);
  f << "LAMMPS data file via write_data\n\n24 atoms\n1 atom types\n\n0 0.02 xlo xhi\n0 0.02 ylo yhi\n0 0.03 zlo zhi\n\n";
  f << "Atoms # sphere\n\n";
  for (int i = 0; i < 24; ++i)
    f << i + 1 << " 1 0.0022 2000 " << 0.002 + 0.004 * (i % 4) << ' ' << 0.002 + 0.004 * ((i / 4) % 4) << ' '
      << 0.002 + 0.004 * (i / 16) << " 0 0 0\n";
  f << "\nVelocities\n\n";
  for (int i = 0; i < 24; ++i) f << i + 1 << " 0.01 0 -0.02 0 0 0\n";
  const std::string good = f.str(), path = temp("data.lmp");
  {
    std::ofstream o(path);
    o << good;
  }
  const auto ok = read_lammps_data(path);
  BOOST_TEST(ok.particles.size() == 24u);
  BOOST_TEST(ok.particles.velocity[3].z == -0.02);
  std::vector<std::string> lines;
  {
    std::istringstream in(good);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  std::mt19937_64 g(3);
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(g() % std::max<std::size_t>(1, n)); };
  const char* extremes[] = {"nan", "-inf", "1e999", "-1", "0", "1e300", "-9223372036854775808", "99999999999999999999",
                            "x", "", "0x1p3", "1e-320"};
  int refused = 0, total = 0;
  for (int k = 0; k < 5 * cases(); ++k) {
    std::vector<std::string> L = lines;
    std::string text;
    switch (k % 5) {
      case 0: L.erase(L.begin() + static_cast<std::ptrdiff_t>(pick(L.size()))); break;
      case 1: L.insert(L.begin() + static_cast<std::ptrdiff_t>(pick(L.size())), L[pick(L.size())]); break;
      case 2: {  // one number replaced
        std::string& l = L[pick(L.size())];
        std::istringstream in(l);
        std::vector<std::string> w{std::istream_iterator<std::string>(in), {}};
        if (w.empty()) break;
        w[pick(w.size())] = extremes[pick(std::size(extremes))];
        l.clear();
        for (const auto& x : w) l += x + " ";
        break;
      }
      case 3: {  // garbage bytes in a line
        std::string& l = L[pick(L.size())];
        for (int q = 0; q < 4; ++q) l.insert(pick(l.size() + 1), 1, static_cast<char>(g() % 256));
        break;
      }
      default: break;
    }
    for (const auto& l : L) text += l + "\n";
    if (k % 5 == 4) text.resize(pick(text.size()));
    {
      std::ofstream o(path, std::ios::binary | std::ios::trunc);
      o << text;
    }
    LammpsData r;
    const Outcome o = attempt([&] { r = read_lammps_data(path); }, "LAMMPS data, case " + std::to_string(k));
    ++total, refused += o == Outcome::refused;
    if (o == Outcome::read) {
      BOOST_TEST(valid(r.particles), "LAMMPS data, case " << k << ": read with invalid particles");
      BOOST_TEST(r.particles.size() > 0u);
    }
  }
  BOOST_TEST_MESSAGE("LAMMPS data: " << refused << " of " << total << " damaged files refused");
  std::filesystem::remove(path);
}
