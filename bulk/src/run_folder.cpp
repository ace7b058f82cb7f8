// A ring-shear run folder: one run per folder, whole files, the time series, the ParaView
// collection and the log (run_folder.hpp).
#include "run_folder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mesocontact::bulk::detail {

namespace fs = std::filesystem;

namespace {
std::string listing(const fs::path& d) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string() + (e.is_directory() ? "/" : ""));
  std::sort(names.begin(), names.end());
  std::string out;
  for (std::size_t k = 0; k < names.size() && k < 4; ++k) out += (k ? ", " : "") + names[k];
  if (names.size() > 4) out += ", ... (" + std::to_string(names.size()) + " entries)";
  return out;
}

// setup.json's lines but the run time's (a continuation may run longer) and the labels (name, why)
std::vector<std::string> setup_lines(const std::string& json) {
  std::vector<std::string> out;
  std::istringstream in(json);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  \"run_time\":", 0) != 0 && line.rfind("  \"name\":", 0) != 0 && line.rfind("  \"why\":", 0) != 0)
      out.push_back(line);
  return out;
}
}  // namespace

void prepare_run_folder(const std::string& dir, bool resume, bool overwrite, const std::string& setup_json) {
  const fs::path d(dir);
  if (resume && overwrite)
    throw std::invalid_argument("bulk: resume and overwrite exclude each other (" + dir +
                                "): resume continues the folder's run, overwrite clears it");
  if (!fs::exists(d)) {
    fs::create_directories(d);
    return;
  }
  if (!fs::is_directory(d)) throw std::invalid_argument("bulk: the run folder " + dir + " is a file, not a folder");
  if (fs::is_empty(d)) return;
  if (!resume) {
    if (!overwrite)
      throw std::invalid_argument("bulk: the run folder " + dir + " already holds " + listing(d) +
                                  ": a run folder holds one run; resume its run (--resume), clear it (--overwrite) or "
                                  "choose another folder");
    for (const auto& e : fs::directory_iterator(d)) fs::remove_all(e.path());
    return;
  }
  const fs::path setup = d / "setup.json";
  if (!fs::exists(setup)) {
    if (fs::exists(d / "snapshots"))
      throw std::invalid_argument("bulk: the run folder " + dir + " holds snapshots but no setup.json: it cannot be "
                                  "told to hold this set-up's run; resume into another folder");
    return;
  }
  std::ifstream in(setup);
  std::stringstream text;
  text << in.rdbuf();
  auto old = setup_lines(text.str());
  const auto now = setup_lines(setup_json);
  for (std::string& l : old) l = law_line_of_earlier_build(l);  // written before the parts had tables
  // a folder written before settle_overlap was a set-up field settled with free fall: settle_overlap = 0
  const auto is_overlap = [](const std::string& l) { return l.rfind("  \"settle_overlap\":", 0) == 0; };
  if (std::none_of(old.begin(), old.end(), is_overlap)) {
    const auto at = std::find_if(now.begin(), now.end(), is_overlap);
    if (at != now.end() && *at == "  \"settle_overlap\": 0,") old.insert(old.begin() + (at - now.begin()), *at);
  }
  for (std::size_t k = 0; k < std::max(old.size(), now.size()); ++k) {
    const std::string a = k < old.size() ? old[k] : "", b = k < now.size() ? now[k] : "";
    if (a != b)
      throw std::invalid_argument("bulk: the run folder " + dir + " holds a run of another set-up: its setup.json has " +
                                  a + " where this set-up has " + b +
                                  "; a resumed run continues the same set-up (only run_time may change)");
  }
}

void remove_snapshots_from(const std::string& dir, long first) {
  for (const char* sub : {"snapshots", "vtk"}) {
    const fs::path d = fs::path(dir) / sub;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("snap_", 0) != 0) continue;
      char* end = nullptr;
      const long k = std::strtol(name.c_str() + 5, &end, 10);
      if (end != name.c_str() + 5 && k >= first) fs::remove(e.path());
    }
  }
}

void check_resumable(const Simulation& sim, const RingShear& s) {
  const Config& c = sim.config();
  const Config want = simulation_config(s);
  auto differ = [&](const std::string& what, const std::string& a, const std::string& b) {
    throw std::invalid_argument("bulk: the checkpoint holds another set-up's run: its " + what + " is " + a +
                                ", this set-up's " + b + "; a resumed run continues the same set-up");
  };
  auto num = [](double x) { return contact::table::shortest(x); };
  if (c.law.normal.describe() != want.law.normal.describe()) differ("normal law", c.law.normal.describe(), want.law.normal.describe());
  auto value_text = [&](const contact::ParameterValue& v) {
    const double* x = std::get_if<double>(&v);
    return x ? num(*x) : std::get<std::string>(v);
  };
  // each part: which one, then its parameters by name
  const ContactLaw& wl = want.law;
  auto compare = [&](const auto& a, const auto& b) {
    const std::string slot = a.what;
    if (std::string_view(a.name()) != b.name()) differ(slot + " part", a.describe(), b.describe());
    const auto va = a.values(), vb = b.values();
    for (std::size_t k = 0; k < va.size(); ++k)
      if (va[k].second != vb[k].second) differ(slot + " part's " + va[k].first, value_text(va[k].second), value_text(vb[k].second));
  };
  compare(c.law.tangential, wl.tangential), compare(c.law.rolling, wl.rolling), compare(c.law.torsion, wl.torsion);
  const std::pair<const char*, std::pair<double, double>> numbers[] = {
      {"time step [s]", {c.time_step, want.time_step}},
      {"gravity [m/s^2]", {c.gravity.z, want.gravity.z}},
      {"inner radius [m]", {c.geometry.inner_radius, want.geometry.inner_radius}},
      {"outer radius [m]", {c.geometry.outer_radius, want.geometry.outer_radius}},
      {"split radius [m]", {c.geometry.split_radius, want.geometry.split_radius}},
      {"wedge angle [rad]", {c.geometry.wedge_angle, want.geometry.wedge_angle}}};
  for (const auto& [what, v] : numbers)
    if (v.first != v.second) differ(what, num(v.first), num(v.second));
  if (c.geometry.rotation_rate != 0.0 && c.geometry.rotation_rate != want.geometry.rotation_rate)
    differ("rotation rate [rad/s]", num(c.geometry.rotation_rate), num(want.geometry.rotation_rate));
}

// ---- timeseries.csv ----

// The columns' meaning and units: bulk/README.md, "Run folders" (the file is plain CSV: a header
// row, then one row per output interval, for numpy, pandas and spreadsheets alike).
std::string timeseries_header() {
  return "time,kinetic_energy,elastic_energy,gravitational_energy,contacts,coordination,force_z_standing,"
         "force_z_rotating,torque_z_standing,torque_z_rotating,band_surface_centre\n";
}

namespace {
bool rotating_wall(int w, const Vec3& x, const Geometry& g) {  // w: 0 floor, 1 inner, 2 outer cylinder
  if (w == 0) return std::hypot(x.x, x.y) > g.split_radius;
  return w == 2;
}

double surface_centre(const Simulation& sim, const Geometry& g, double omega) {
  const Particles& p = sim.particles();
  if (omega == 0.0) return NAN;
  std::vector<double> z;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::mobile) z.push_back(p.position[i].z);
  if (z.size() < 10) return NAN;
  std::nth_element(z.begin(), z.begin() + static_cast<long>(0.8 * z.size()), z.end());
  const double z_top = z[static_cast<std::size_t>(0.8 * z.size())];
  constexpr int bins = 40;
  std::vector<double> mw(bins, 0.0), m(bins, 0.0);
  const double ri = g.inner_radius, ro = g.outer_radius;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::mobile || p.position[i].z < z_top) continue;
    const Vec3& x = p.position[i];
    const Vec3& v = p.velocity[i];
    const double r2 = x.x * x.x + x.y * x.y;
    const int b = static_cast<int>((std::sqrt(r2) - ri) / (ro - ri) * bins);
    if (b < 0 || b >= bins) continue;
    const double mass = p.density[i] * p.radius[i] * p.radius[i] * p.radius[i];  // the 4/3 pi cancels
    mw[b] += mass * (x.x * v.y - x.y * v.x) / r2 / omega;
    m[b] += mass;
  }
  double r_prev = NAN, w_prev = NAN;
  for (int b = bins - 1; b >= 0; --b) {  // from the outer wall inwards
    if (m[b] <= 0) continue;
    const double r = ri + (b + 0.5) * (ro - ri) / bins, w = mw[b] / m[b];
    if (std::isfinite(w_prev) && w_prev >= 0.5 && w < 0.5) return r + (r_prev - r) * (0.5 - w) / (w_prev - w);
    r_prev = r, w_prev = w;
  }
  return NAN;
}
}  // namespace

std::string timeseries_row(const Simulation& sim, const RingShear& s) {
  const Particles& p = sim.particles();
  const Geometry& g = s.geometry;
  const Energies e = sim.energies();
  std::size_t mobile = 0;
  for (auto k : p.kind) mobile += k == Kind::mobile;
  long contacts = 0, ends = 0;
  double fz[2] = {0, 0}, tz[2] = {0, 0};  // [0] standing, [1] rotating
  for (const ContactRecord& c : sim.contacts()) {
    if (!(c.overlap > 0)) continue;
    ++contacts;
    const auto i = static_cast<std::size_t>(c.first);
    const bool wall = c.second < 0;
    const bool mobile_i = p.kind[i] == Kind::mobile, mobile_j = !wall && p.kind[static_cast<std::size_t>(c.second)] == Kind::mobile;
    ends += mobile_i + mobile_j;
    if (mobile_i == mobile_j) continue;  // between mobile particles (or glued ones): no part feels it
    const double len = std::sqrt(dot(c.branch, c.branch));
    if (!(len > 0)) continue;
    // the force on the part and where it acts (the middle of the overlap)
    const Vec3 f = mobile_i ? -1.0 * c.force : c.force;
    const Vec3 x = p.position[i] + ((p.radius[i] - 0.5 * c.overlap) / len) * c.branch;
    bool rotating;
    if (wall) rotating = rotating_wall(static_cast<int>(-1 - c.second), x, g);
    else rotating = (mobile_i ? p.kind[static_cast<std::size_t>(c.second)] : p.kind[i]) == Kind::glued_rotating;
    fz[rotating] += f.z;
    tz[rotating] += x.x * f.y - x.y * f.x;
  }
  std::ostringstream o;
  o.precision(10);
  const double omega = sim.config().geometry.rotation_rate;
  o << sim.time() << ',' << e.kinetic << ',' << e.elastic << ',' << e.gravitational << ',' << contacts << ','
    << (mobile ? static_cast<double>(ends) / static_cast<double>(mobile) : 0.0) << ',' << fz[0] << ',' << fz[1] << ','
    << tz[0] << ',' << tz[1] << ',';
  const double rc = surface_centre(sim, g, omega);
  if (std::isfinite(rc)) o << rc;
  else o << "nan";
  o << '\n';
  return o.str();
}

std::string walls_header() {
  return "time,wall,force_x,force_y,force_z,torque_x,torque_y,torque_z,point_x,point_y,point_z,velocity_x,velocity_y,"
         "velocity_z,normal_force,contacts\n";
}
std::string walls_rows(const Simulation& sim) {
  std::ostringstream o;
  o.precision(10);
  for (const WallState& w : sim.walls())
    o << sim.time() << ',' << w.name << ',' << w.force.x << ',' << w.force.y << ',' << w.force.z << ',' << w.torque.x << ','
      << w.torque.y << ',' << w.torque.z << ',' << w.point.x << ',' << w.point.y << ',' << w.point.z << ','
      << w.velocity.x << ',' << w.velocity.y << ',' << w.velocity.z << ',' << w.normal_force << ',' << w.contacts << '\n';
  return o.str();
}

std::vector<std::string> timeseries_rows_until(const std::string& path, double t_max) {
  std::vector<std::string> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line.rfind("time,", 0) == 0) continue;
    char* end = nullptr;
    const double t = std::strtod(line.c_str(), &end);
    if (end == line.c_str() || *end != ',' || !(t <= t_max)) continue;  // a partial or later row goes
    rows.push_back(line + "\n");
  }
  return rows;
}

// ---- vtk/snapshots.pvd ----

std::string pvd_collection(const std::vector<std::pair<double, std::string>>& files) {
  std::ostringstream o;
  o.precision(10);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& [t, f] : files) o << "<DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  return o.str();
}

// ---- run.log ----

RunLog::RunLog(const std::string& path, bool echo) : f_(std::fopen(path.c_str(), "a")), echo_(echo) {
  if (!f_) throw std::runtime_error("bulk: cannot write " + path);
}
RunLog::~RunLog() {
  if (f_) std::fclose(f_);
}
void RunLog::line(const std::string& text) {
  note(text);
  if (echo_) std::fprintf(stderr, "%s\n", text.c_str());
}
void RunLog::note(const std::string& text) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S", std::gmtime(&now));
  std::fprintf(f_, "%s UTC  %s\n", stamp, text.c_str());
  std::fflush(f_);
}

}  // namespace mesocontact::bulk::detail
