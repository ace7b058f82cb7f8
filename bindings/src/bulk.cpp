// mesocontact._core.bulk: the DEM engine and the ring-shear cell from Python, with
// numpy copies of the particle arrays.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "interrupt.hpp"
#include "law.hpp"
#include "setup_fields.hpp"
#include "mesocontact/contact/contact_law_words.hpp"
#include "mesocontact/contact/rolling_torsion.hpp"
#include "mesocontact/contact/tangential.hpp"
#include "mesocontact/bulk/ring_shear.hpp"
#include "mesocontact/bulk/simulation.hpp"

namespace py = pybind11;
using namespace pybind11::literals;
using namespace mesocontact::bulk;
namespace contact = mesocontact::contact;
namespace bindings = mesocontact::bindings;

namespace {

py::array_t<double> vectors(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(v.size()); ++i) {
    const Vec3& x = v[static_cast<std::size_t>(i)];
    m(i, 0) = x.x, m(i, 1) = x.y, m(i, 2) = x.z;
  }
  return a;
}
template <class T, class U = T>
py::array_t<U> scalars(const std::vector<T>& v) {
  py::array_t<U> a(static_cast<py::ssize_t>(v.size()));
  auto m = a.template mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(v.size()); ++i) m(i) = static_cast<U>(v[static_cast<std::size_t>(i)]);
  return a;
}
std::vector<Vec3> to_vectors(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, const char* name,
                             std::size_t n) {
  if (a.ndim() != 2 || a.shape(1) != 3 || static_cast<std::size_t>(a.shape(0)) != n)
    throw std::invalid_argument(std::string(name) + " must have shape (" + std::to_string(n) + ", 3)");
  std::vector<Vec3> v(n);
  auto r = a.unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) v[i] = {r(static_cast<py::ssize_t>(i), 0), r(static_cast<py::ssize_t>(i), 1), r(static_cast<py::ssize_t>(i), 2)};
  return v;
}

// normal: a law object (mesocontact.Luding, ...: the same value collide takes) or, as a short
// form for the two laws of the thesis's bulk runs, "spring_dashpot" / "luding" with k (k1), kp,
// kc, phi_f and gamma_n, which build the same contact::NormalLaw.
// "mesocontact.LinearSpringDashpot, mesocontact.WaltonBraun, ...": the registered laws.
std::string law_classes() {
  std::string s;
  contact::NormalLaws::for_each([&]<class E>() { s.append(s.empty() ? "mesocontact." : ", mesocontact.").append(E::class_name); });
  return s;
}

py::object normal_object_of(const contact::NormalLaw& n);

// A part of a slot from its Python object (None: the slot's default); ValueError naming the
// classes the slot takes otherwise.
template <class P>
P part_from(const py::object& o) {
  if (o.is_none()) return P{};
  std::optional<P> out;
  std::string classes;
  P::Registry::for_each([&]<class E>() {
    classes.append(classes.empty() ? "mesocontact." : ", mesocontact.").append(E::class_name);
    if (!out && py::isinstance<E>(o)) out = P(o.cast<E>());
  });
  if (!out)
    throw std::invalid_argument(std::string(P::what) + " must be one of " + classes + " (or None), got " +
                                std::string(py::str(py::repr(o))));
  return *out;
}
template <class P>
py::object part_object(const P& part) {
  return std::visit([](const auto& e) { return py::cast(e); }, part.part);
}

ContactLaw law_from(py::object normal, py::object tangential, py::object rolling, py::object torsion,
                    std::optional<double> k, double kp, double kc, double phi_f, std::optional<double> gamma_n,
                    std::optional<double> kt, std::optional<double> gamma_t, std::optional<double> mu) {
  ContactLaw l;
  if (py::isinstance<py::str>(normal)) {
    const std::string name = normal.cast<std::string>();
    const double kk = k.value_or(100.0), g = gamma_n.value_or(0.002);
    if (name == "spring_dashpot" || name == "spring-dashpot") {
      l.normal = contact::NormalLaw::spring_dashpot_law(kk, g);
    } else if (name == "luding") {
      l.normal = contact::NormalLaw::luding_law({kk, kp, kc, phi_f, contact::Luding::Interpolation::linear}, g);
    } else {
      throw std::invalid_argument("normal must be a law (" + law_classes() + ") or \"spring_dashpot\" / \"luding\", got \"" +
                                  name + "\"");
    }
  } else {
    try {
      l.normal = normal.cast<contact::NormalLaw>();
    } catch (const py::cast_error&) {
      throw std::invalid_argument("normal must be a law (" + law_classes() + ") or a name, got " +
                                  std::string(py::str(py::repr(normal))));
    }
    if (k || gamma_n || kp != 0.0 || kc != 0.0 || phi_f != 0.0)
      throw std::invalid_argument("k, kp, kc, phi_f and gamma_n belong to the law object given as normal; set them there");
  }
  if (!tangential.is_none()) {
    if (kt || gamma_t || mu)
      throw std::invalid_argument("kt, gamma_t and mu are the short form of tangential=mesocontact.Coulomb(...); give "
                                  "either, not both");
    l.tangential = part_from<contact::TangentialPart>(tangential);
  } else {  // the short form: the thesis's Coulomb spring, kt = 2/7 k, gamma_t = gamma_n/4 (sec. 4.2.1)
    const double friction = mu.value_or(0.01);
    if (!l.normal.piecewise_linear() && !kt && friction > 0.0)
      throw std::invalid_argument("a Hertz law has no linear stiffness to take kt = 2/7 k from: give kt [N/m] (a constant "
                                  "Coulomb spring), tangential=mesocontact.Mindlin(G_star=...) (Mindlin's k_t = 8 G* "
                                  "sqrt(R* d)), or mu = 0");
    const double k0 = l.normal.piecewise_linear() ? l.normal.loading_stiffness() : 0.0;
    l.tangential = contact::CoulombSpring{kt.value_or(2.0 / 7.0 * k0), gamma_t.value_or(l.normal.viscosity() / 4.0), friction};
  }
  l.rolling = part_from<contact::RollingPart>(rolling);
  l.torsion = part_from<contact::TorsionPart>(torsion);
  l.check_parts();
  return l;
}
// A number of the tangential part by its table's name (kt, G_star, gamma_t, mu); AttributeError
// when the part has none (a Mindlin part has no constant kt).
double tangential_number(const ContactLaw& l, const std::string& key) {
  for (const auto& [k, v] : l.tangential.values())
    if (k == key) return std::get<double>(v);
  throw py::attribute_error("the tangential part " + l.tangential.describe() + " has no " + key);
}
std::string law_repr(const ContactLaw& l) {
  // as mc.Contact builds it (eval(repr(c)) in mesocontact's namespace rebuilds it); parts that are none left out
  std::string s = "Contact(normal=" + std::string(py::str(py::repr(normal_object_of(l.normal))));
  l.for_each_part([&](const auto& part) {
    if (std::string_view(part.name()) != "none") s += std::string(", ") + part.what + "=" + part.describe();
  });
  return s + ")";
}
py::object normal_object(const contact::NormalLaw& n) { return bindings::law_object(n); }
py::object normal_object_of(const contact::NormalLaw& n) { return normal_object(n); }
std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}


py::dict contacts_of(const Simulation& s) {
  const auto c = s.contacts();
  const auto n = static_cast<py::ssize_t>(c.size());
  py::array_t<std::int64_t> first(n), second(n);
  py::array_t<double> force({n, py::ssize_t{3}}), branch({n, py::ssize_t{3}}), overlap(n), fn(n);
  auto f1 = first.mutable_unchecked<1>();
  auto f2 = second.mutable_unchecked<1>();
  auto ff = force.mutable_unchecked<2>();
  auto bb = branch.mutable_unchecked<2>();
  auto oo = overlap.mutable_unchecked<1>();
  auto nn = fn.mutable_unchecked<1>();
  const auto& ids = s.particles().id;
  for (py::ssize_t k = 0; k < n; ++k) {
    const auto& x = c[static_cast<std::size_t>(k)];
    f1(k) = ids[static_cast<std::size_t>(x.first)];
    f2(k) = x.second >= 0 ? static_cast<std::int64_t>(ids[static_cast<std::size_t>(x.second)]) : x.second;
    ff(k, 0) = x.force.x, ff(k, 1) = x.force.y, ff(k, 2) = x.force.z;
    bb(k, 0) = x.branch.x, bb(k, 1) = x.branch.y, bb(k, 2) = x.branch.z;
    oo(k) = x.overlap, nn(k) = x.normal_force;
  }
  return py::dict("first"_a = first, "second"_a = second, "force"_a = force, "branch"_a = branch, "overlap"_a = overlap,
                  "normal_force"_a = fn);
}

}  // namespace

void bind_bulk(py::module_& root) {
  auto m = root.def_submodule("bulk", "The bulk DEM and the split-bottom ring shear cell (compiled part).");

  py::class_<ContactLaw>(m, "ContactLaw", R"doc(
Contact model of a bulk run, made of parts: a normal law and a tangential, a rolling and a
torsion part (mc.Contact builds the same from the parts).

ContactLaw(normal=mc.Luding(k1=..., kp=..., kc=..., phi_f=..., gamma=...),
           tangential=mc.Coulomb(kt=..., gamma_t=..., mu=...) or mc.Mindlin(G_star=..., ...),
           rolling=None or mc.LudingRolling(kr=..., ...) or mc.SdsRolling(...),
           torsion=None or mc.LudingTorsion(ko=..., ...), mc.SdsTwisting(...) or mc.MarshallTwisting())
takes the same law object that mc.collide takes (every registered law). Short forms:
normal="spring_dashpot"|"luding" with k (the spring stiffness or the Luding k1 [N/m]), kp, kc,
phi_f, gamma_n builds the same law; without tangential, kt [N/m], gamma_t [kg/s] and mu build
the thesis's Coulomb spring (defaults kt = 2/7 k, gamma_t = gamma_n/4, mu = 0.01, sec. 4.2.1).
Each pair gets the law for its reduced radius and mass; a wall is a sphere of infinite radius
and mass.)doc")
      .def(py::init(&law_from), "normal"_a = "spring_dashpot", "tangential"_a = py::none(), "rolling"_a = py::none(),
           "torsion"_a = py::none(), py::kw_only(), "k"_a = py::none(), "kp"_a = 0.0, "kc"_a = 0.0, "phi_f"_a = 0.0,
           "gamma_n"_a = py::none(), "kt"_a = py::none(), "gamma_t"_a = py::none(), "mu"_a = py::none())
      .def_property_readonly("normal", [](const ContactLaw& l) { return normal_object(l.normal); },
                             "the normal law (a mesocontact law object, as collide takes it)")
      .def_property_readonly("tangential", [](const ContactLaw& l) { return part_object(l.tangential); },
                             "the tangential part (mesocontact.Coulomb or Mindlin)")
      .def_property_readonly("rolling", [](const ContactLaw& l) { return part_object(l.rolling); },
                             "the rolling part (mesocontact.NoRolling, LudingRolling or SdsRolling)")
      .def_property_readonly("torsion", [](const ContactLaw& l) { return part_object(l.torsion); },
                             "the torsion part (mesocontact.NoTorsion, LudingTorsion, SdsTwisting or MarshallTwisting)")
      .def_property_readonly("normal_name", [](const ContactLaw& l) { return std::string(l.normal.name()); })
      .def_property_readonly("k", [](const ContactLaw& l) { return l.normal.loading_stiffness(); }, "k or k1 [N/m]")
      .def_property_readonly("kp", [](const ContactLaw& l) { return l.normal.number("kp"); }, "the Luding law's kp [N/m]")
      .def_property_readonly("kc", [](const ContactLaw& l) { return l.normal.number("kc"); }, "the Luding law's kc [N/m]")
      .def_property_readonly("phi_f", [](const ContactLaw& l) { return l.normal.number("phi_f"); }, "the Luding law's phi_f")
      .def_property_readonly("gamma_n", [](const ContactLaw& l) { return l.normal.viscosity(); },
                             "the normal viscosity gamma0 [kg/s] (0 for Hertz, whose damping is A)")
      .def_property_readonly("kt", [](const ContactLaw& l) { return tangential_number(l, "kt"); },
                             "the Coulomb part's kt [N/m] (law.tangential.kt)")
      .def_property_readonly("gamma_t", [](const ContactLaw& l) { return tangential_number(l, "gamma_t"); },
                             "the tangential part's gamma_t [kg/s] (law.tangential.gamma_t)")
      .def_property_readonly("mu", [](const ContactLaw& l) { return tangential_number(l, "mu"); },
                             "the tangential part's mu_p (law.tangential.mu)")
      .def_property_readonly("words", [](const ContactLaw& l) {
        std::string out;
        for (const std::string& w : contact::words(l)) out += (out.empty() ? "" : " ") + w;
        return out;
      }, "the law as words, every field of every part: LAMMPS's `pair_coeff * * <words>` for pair_style mesocontact "
         "(ContactLaw.from_words reads them back)")
      .def_static("from_words", [](const std::string& text) {
        std::istringstream in(text);
        std::vector<std::string> w;
        for (std::string s; in >> s;) w.push_back(s);
        return contact::parse_contact_law(w);
      }, "words"_a, "The law of a line of words: '<normal law> [field value]... [tangential <part> ...] [rolling <part> "
                   "...] [twisting <part> ...]', names and fields as in config files (ValueError naming a bad word)")
      .def("__repr__", &law_repr)
      .def("__eq__", [](const ContactLaw& a, const py::object& b) {
        return py::isinstance<ContactLaw>(b) && a == b.cast<const ContactLaw&>();
      })
      .def(py::pickle([](const ContactLaw& l) {  // by value: the law object and the parts
             return py::make_tuple(normal_object(l.normal), part_object(l.tangential), part_object(l.rolling),
                                   part_object(l.torsion));
           },
           [](py::tuple t) {
             if (t.size() != 4) throw std::invalid_argument("ContactLaw: a pickle of 4 items expected");
             ContactLaw l;
             l.normal = t[0].cast<contact::NormalLaw>();
             l.tangential = part_from<contact::TangentialPart>(t[1]);
             l.rolling = part_from<contact::RollingPart>(t[2]);
             l.torsion = part_from<contact::TorsionPart>(t[3]);
             return l;
           }));

  py::class_<Geometry>(m, "Geometry", "Domain: kind 'open', 'box' (periodic x, y; floor z = 0) or 'ring' (a wedge periodic in phi, wedge_angle at most pi; wedge_angle = 2 pi: the full ring, no seam).")
      .def(py::init([](const std::string& kind, double lx, double ly, double ri, double ro, double rs, double theta, double omega,
                       bool walls) {
             Geometry g;
             g.kind = geometry_kind_from_name(kind);
             g.length_x = lx, g.length_y = ly, g.inner_radius = ri, g.outer_radius = ro, g.split_radius = rs;
             g.wedge_angle = theta, g.rotation_rate = omega, g.walls = walls;
             return g;
           }),
           "kind"_a = "open", "length_x"_a = 0.0, "length_y"_a = 0.0, "inner_radius"_a = 0.0147, "outer_radius"_a = 0.11,
           "split_radius"_a = 0.085, "wedge_angle"_a = 0.0, "rotation_rate"_a = 0.0, "walls"_a = true)
      .def_readwrite("inner_radius", &Geometry::inner_radius)
      .def_readwrite("outer_radius", &Geometry::outer_radius)
      .def_readwrite("split_radius", &Geometry::split_radius)
      .def_readwrite("wedge_angle", &Geometry::wedge_angle, "Theta [rad]: a periodic wedge up to pi, 2 pi the full ring")
      .def_readwrite("rotation_rate", &Geometry::rotation_rate, "Omega [rad/s]")
      .def_readwrite("length_x", &Geometry::length_x)
      .def_readwrite("length_y", &Geometry::length_y)
      .def_readwrite("walls", &Geometry::walls)
      .def_property_readonly("kind", [](const Geometry& g) { return name(g.kind); })
      .def("__repr__", [](const Geometry& g) {
        std::string s = "Geometry('" + name(g.kind) + "'";
        if (g.kind == Geometry::Kind::box) s += ", length_x=" + num(g.length_x) + ", length_y=" + num(g.length_y);
        if (g.kind == Geometry::Kind::ring)
          s += ", inner_radius=" + num(g.inner_radius) + ", outer_radius=" + num(g.outer_radius) + ", split_radius=" +
               num(g.split_radius) + ", wedge_angle=" + num(g.wedge_angle) + ", rotation_rate=" + num(g.rotation_rate);
        return s + (g.walls ? "" : ", walls=False") + ")";
      })
      .def(py::pickle([](const Geometry& g) {
             return py::make_tuple(static_cast<int>(g.kind), g.length_x, g.length_y, g.inner_radius, g.outer_radius,
                                   g.split_radius, g.wedge_angle, g.rotation_rate, g.walls);
           },
           [](py::tuple t) {
             if (t.size() != 9) throw std::invalid_argument("Geometry: a pickle of 9 items expected");
             Geometry g;
             const int k = t[0].cast<int>();
             if (k < 0 || k > 2) throw std::invalid_argument("Geometry: kind " + std::to_string(k));
             g.kind = static_cast<Geometry::Kind>(k);
             g.length_x = t[1].cast<double>(), g.length_y = t[2].cast<double>(), g.inner_radius = t[3].cast<double>();
             g.outer_radius = t[4].cast<double>(), g.split_radius = t[5].cast<double>(), g.wedge_angle = t[6].cast<double>();
             g.rotation_rate = t[7].cast<double>(), g.walls = t[8].cast<bool>();
             return g;
           }));

  py::class_<RingShear> ring_shear(m, "RingShear", "A ring-shear set-up (see preset()); every field can be changed "
                                   "before run(). The fields, units and rules: setup_fields().");
  mesocontact::bindings::def_fields(ring_shear, setup_fields());  // name, why, mean_radius, ... (the table)
  ring_shear.def_readwrite("geometry", &RingShear::geometry)
      .def_readwrite("law", &RingShear::law)
      .def("__repr__", [](const RingShear& s) {
        return "RingShear('" + s.name + "': H = " + num(s.fill_height) + " m, a = " + num(s.mean_radius) + " m, " +
               "Omega = " + num(s.geometry.rotation_rate) + " rad/s, " + num(s.run_time) + " s, dt = " + num(s.time_step) + " s)";
      })
      .def("to_json", [](const RingShear& s) { return to_json(s); }, "setup.json's text of this set-up")
      .def(py::pickle([](const RingShear& s) {
             return py::make_tuple(py::cast(s.geometry), py::cast(s.law), mesocontact::bindings::fields_state(setup_fields(), s));
           },
           [](py::tuple t) {
             if (t.size() != 3) throw std::invalid_argument("RingShear: a pickle of 3 items expected");
             RingShear s;
             s.geometry = t[0].cast<Geometry>(), s.law = t[1].cast<ContactLaw>();
             mesocontact::bindings::set_fields_state(setup_fields(), s, t[2].cast<py::dict>());
             return s;
           }));
  m.def("preset", &preset, "name"_a, "The set-ups 'ci', 'demo', 'thesis', 'quarter', each with its reasons in .why.");
  m.def("preset_names", &preset_names);
  m.def("setup_fields", [] { return mesocontact::bindings::field_table(setup_fields()); },
        "The ring-shear set-up's field table (name, unit, meaning, type, valid range): bulk/ring_shear.hpp.");
  m.def("settle_speed_limit", &settle_speed_limit, "setup"_a,
        "The speed limit [m/s] of the mobile particles while a set-up settles (0: none): the heaviest particle "
        "hitting a wall head-on at it is compressed by settle_overlap of its radius (bulk/README.md, \"Filling\").");
  m.def("check", &check, "setup"_a,
        "Refuse (ValueError naming the field and the rule) a set-up that run() would refuse; fills it, steps nothing.");

  py::class_<PlanarWall>(m, "PlanarWall", R"doc(
A flat wall of a run: the plane through `point` [m] with the unit `normal` towards the particles.
PlanarWall(name="wall", point=(0, 0, 0), normal=(0, 0, 1), motion="fixed", velocity=(0, 0, 0),
target_force=0, response_time=0, law=None): motion "fixed", "velocity" (it moves at `velocity` [m/s]; change
it between steps with Simulation.set_plane for a path) or "servo" (along its normal, to hold
`target_force` [N], the force the particles press on it with; response_time tau [s], 0: 20 contact
times; the control law u = (F* - F)/(k N tau): bulk/README.md, "Walls"). Its contacts take the
run's contact model, or `law` (a ContactLaw of the run's kinds with other values), the wall a body of
infinite radius and mass.)doc")
      .def(py::init([](const std::string& name, std::array<double, 3> point, std::array<double, 3> normal,
                       const std::string& motion, std::array<double, 3> velocity, double target_force,
                       double response_time, std::optional<ContactLaw> law) {
             PlanarWall w;
             w.name = name, w.point = {point[0], point[1], point[2]}, w.normal = {normal[0], normal[1], normal[2]};
             w.motion = wall_motion_from_name(motion), w.velocity = {velocity[0], velocity[1], velocity[2]};
             w.target_force = target_force, w.response_time = response_time, w.law = std::move(law);
             return w;
           }),
           "name"_a = "wall", "point"_a = std::array<double, 3>{0, 0, 0}, "normal"_a = std::array<double, 3>{0, 0, 1},
           "motion"_a = "fixed", "velocity"_a = std::array<double, 3>{0, 0, 0}, "target_force"_a = 0.0,
           "response_time"_a = 0.0, "law"_a = py::none())
      .def_readonly("law", &PlanarWall::law, "its contacts' model (None: the run's)")
      .def_readonly("name", &PlanarWall::name)
      .def_property_readonly("point", [](const PlanarWall& w) { return std::array<double, 3>{w.point.x, w.point.y, w.point.z}; })
      .def_property_readonly("normal", [](const PlanarWall& w) { return std::array<double, 3>{w.normal.x, w.normal.y, w.normal.z}; })
      .def_property_readonly("motion", [](const PlanarWall& w) { return name(w.motion); })
      .def_property_readonly("velocity",
                             [](const PlanarWall& w) { return std::array<double, 3>{w.velocity.x, w.velocity.y, w.velocity.z}; })
      .def_readonly("target_force", &PlanarWall::target_force)
      .def_readonly("response_time", &PlanarWall::response_time)
      .def("__repr__", [](const PlanarWall& w) {
        auto v = [](const Vec3& x) { return "(" + num(x.x) + ", " + num(x.y) + ", " + num(x.z) + ")"; };
        return "PlanarWall(name='" + w.name + "', point=" + v(w.point) + ", normal=" + v(w.normal) + ", motion='" +
               name(w.motion) + "', velocity=" + v(w.velocity) + ", target_force=" + num(w.target_force) +
               ", response_time=" + num(w.response_time) + (w.law ? ", law=" + law_repr(*w.law) : std::string()) + ")";
      });

  py::class_<WallState>(m, "WallState", "A wall after the last step: name, point and velocity [m, m/s] (a plane's), the "
                                        "force [N] and torque [N m] the particles exert on it (about its point), its "
                                        "normal_force [N] (> 0: pressed) and how many particles touch it.")
      .def_readonly("name", &WallState::name)
      .def_property_readonly("point", [](const WallState& w) { return std::array<double, 3>{w.point.x, w.point.y, w.point.z}; })
      .def_property_readonly("velocity",
                             [](const WallState& w) { return std::array<double, 3>{w.velocity.x, w.velocity.y, w.velocity.z}; })
      .def_property_readonly("force", [](const WallState& w) { return std::array<double, 3>{w.force.x, w.force.y, w.force.z}; })
      .def_property_readonly("torque", [](const WallState& w) { return std::array<double, 3>{w.torque.x, w.torque.y, w.torque.z}; })
      .def_readonly("normal_force", &WallState::normal_force)
      .def_readonly("contacts", &WallState::contacts)
      .def("__repr__", [](const WallState& w) {
        return "WallState(name='" + w.name + "', normal_force=" + num(w.normal_force) + ", contacts=" +
               std::to_string(w.contacts) + ")";
      });

  py::class_<Simulation>(m, "Simulation", R"doc(
A bulk DEM run. Simulation(law, geometry, dt, positions, radii, density=2000, velocities=None,
spins=None, kinds=None, gravity=(0, 0, -9.81), skin=0, threads=0, max_impact_speed=0,
background_damping=0, background_rotational_damping=0, planes=[]). Arrays are numpy copies in the engine's
(spatially sorted) order; `ids` maps them to the input order. max_impact_speed [m/s]: the fastest
impact expected, which a Hertz law's time-step check needs. background_damping gamma_b and
background_rotational_damping gamma_br [kg/s]: Luding's (2008, eq. 22-23) background friction on
each mobile particle, f -= gamma_b v, q -= gamma_br a^2 w (not objective; off by default).
planes: PlanarWall objects, walls after the geometry's own (fixed, moving or servo-controlled).)doc")
      .def(py::init([](const ContactLaw& law, const Geometry& g, double dt,
                       const py::array_t<double, py::array::c_style | py::array::forcecast>& positions,
                       const py::array_t<double, py::array::c_style | py::array::forcecast>& radii, py::object density,
                       py::object velocities, py::object spins, py::object kinds, std::array<double, 3> gravity, double skin,
                       int threads, double max_impact_speed, double background_damping,
                       double background_rotational_damping, const std::vector<PlanarWall>& planes) {
             if (radii.ndim() != 1) throw std::invalid_argument("radii must be a 1-d array");
             const std::size_t n = static_cast<std::size_t>(radii.shape(0));
             const auto x = to_vectors(positions, "positions", n);
             const auto v = velocities.is_none() ? std::vector<Vec3>(n) : to_vectors(velocities.cast<py::array_t<double>>(), "velocities", n);
             const auto w = spins.is_none() ? std::vector<Vec3>(n) : to_vectors(spins.cast<py::array_t<double>>(), "spins", n);
             std::vector<double> rho(n, 2000.0);
             if (!density.is_none()) {
               // c_style: a strided view (a column of a 2-d array) is copied, not read as contiguous memory
               auto d = py::array_t<double, py::array::c_style | py::array::forcecast>(density);
               if (d.size() == 1) std::fill(rho.begin(), rho.end(), *d.data());
               else if (static_cast<std::size_t>(d.size()) == n) std::memcpy(rho.data(), d.data(), n * sizeof(double));
               else throw std::invalid_argument("density must be a number or one per particle");
             }
             std::vector<int> kind(n, 0);
             if (!kinds.is_none()) {
               kind = kinds.cast<std::vector<int>>();
               if (kind.size() != n) throw std::invalid_argument("kinds must have one entry per particle");
             }
             Particles p;
             const double* r = radii.data();
             for (std::size_t i = 0; i < n; ++i) {
               if (kind[i] < 0 || kind[i] > 2) throw std::invalid_argument("kinds are 0 (mobile), 1 (glued), 2 (glued, rotating)");
               p.add(x[i], r[i], rho[i], static_cast<Kind>(kind[i]), v[i], w[i]);
             }
             Config c;
             c.max_impact_speed = max_impact_speed;
             c.background_damping = background_damping, c.background_rotational_damping = background_rotational_damping;
             c.planes = planes;
             c.law = law, c.geometry = g, c.time_step = dt, c.gravity = {gravity[0], gravity[1], gravity[2]}, c.skin = skin,
             c.threads = threads;
             return Simulation(c, p);
           }),
           "law"_a, "geometry"_a, "dt"_a, "positions"_a, "radii"_a, "density"_a = py::none(), "velocities"_a = py::none(),
           "spins"_a = py::none(), "kinds"_a = py::none(), "gravity"_a = std::array<double, 3>{0, 0, -9.81}, "skin"_a = 0.0,
           "threads"_a = 0, "max_impact_speed"_a = 0.0, "background_damping"_a = 0.0,
           "background_rotational_damping"_a = 0.0, "planes"_a = std::vector<PlanarWall>{})
      .def_property_readonly("wall_names", &Simulation::wall_names,
                             "every wall in slot order (a contact with wall slot w has second = -1 - w)")
      .def("walls", &Simulation::walls, "each wall's WallState after the last step, in slot order")
      .def("set_plane", &Simulation::set_plane, "index"_a, "plane"_a,
           "re-set plane `index` (its motion, velocity, target, position) before the next step")
      .def_property_readonly("planes", [](const Simulation& s) { return s.config().planes; },
                             "the planar walls as they are now (positions and velocities after the last step)")
      .def_static("from_preset", [](const RingShear& s, int threads) {
             return Simulation(simulation_config(s, threads), fill(s));
           }, "setup"_a, "threads"_a = 0, "The preset's filling (not yet settled), rotating at the preset's Omega.")
      .def_static("load", &Simulation::load, "path"_a, "threads"_a = -1, "Continue from a checkpoint (bit-identically).")
      .def("step", [](Simulation& s, long n) {
             s.clear_stop();
             if (n < 1000) {
               py::gil_scoped_release r;
               return s.step(n);
             }
             mesocontact::bindings::interruptible([&] { s.step(n); }, [&] { s.request_stop(); });  // Ctrl-C: KeyboardInterrupt
             s.clear_stop();
           }, "n"_a = 1, "Advance n steps; Ctrl-C stops after the current step (KeyboardInterrupt), the state stays consistent.")
      .def("run_until", [](Simulation& s, double t) {
             s.clear_stop();
             mesocontact::bindings::interruptible([&] { s.run_until(t); }, [&] { s.request_stop(); });
             s.clear_stop();
           }, "t"_a, "Advance to time t [s]; Ctrl-C stops after the current step (KeyboardInterrupt).")
      .def_property_readonly("time", &Simulation::time)
      .def_property_readonly("steps", &Simulation::steps)
      .def_property_readonly("dt", [](const Simulation& s) { return s.config().time_step; })
      .def_property_readonly("positions", [](const Simulation& s) { return vectors(s.particles().position); })
      .def_property_readonly("velocities", [](const Simulation& s) { return vectors(s.particles().velocity); })
      .def_property_readonly("spins", [](const Simulation& s) { return vectors(s.particles().spin); })
      .def_property_readonly("radii", [](const Simulation& s) { return scalars(s.particles().radius); })
      .def_property_readonly("ids", [](const Simulation& s) { return scalars<std::uint32_t, std::int64_t>(s.particles().id); })
      .def_property_readonly("kinds", [](const Simulation& s) {
        std::vector<int> k;
        for (const Kind x : s.particles().kind) k.push_back(static_cast<int>(x));
        return scalars(k);
      }, "0 mobile, 1 glued, 2 glued and rotating")
      .def("forces", [](const Simulation& s) { return vectors(s.forces()); }, "total force per particle [N]")
      .def("contacts", &contacts_of, "active contacts: first, second (ids; walls -1 floor, -2 inner, -3 outer), force on "
                                     "first, branch vector, overlap, normal_force")
      .def("energies", [](const Simulation& s) {
        const auto e = s.energies();
        return py::dict("kinetic"_a = e.kinetic, "elastic"_a = e.elastic, "gravitational"_a = e.gravitational);
      })
      .def("momentum", [](const Simulation& s) { const Vec3 p = s.momentum(); return std::array<double, 3>{p.x, p.y, p.z}; })
      .def_property_readonly("shortest_contact_time", &Simulation::shortest_contact_time)
      .def_property_readonly("neighbour_rebuilds", &Simulation::neighbour_rebuilds)
      .def_property_readonly("pair_kernel", &Simulation::pair_kernel,
                             "the pair kernel the run uses: 'avx512', 'avx2' (SIMD lanes) or 'scalar' (the reference; "
                             "MESOCONTACT_SIMD=off); each gives the same bits")
      .def("set_rotation_rate", &Simulation::set_rotation_rate, "omega"_a)
      .def_property("speed_limit", &Simulation::speed_limit, &Simulation::set_speed_limit,
                    "the fastest a mobile particle may move [m/s] (0: no limit); a run control that save() does not keep")
      .def("save", &Simulation::save, "path"_a)
      .def("write_snapshot", &Simulation::write_snapshot, "path"_a)
      .def("write_vtu", &Simulation::write_vtu, "path"_a);

  m.def("run", [](const RingShear& s, const std::string& out, std::optional<double> run_time, int threads, bool vtk,
                  const std::string& resume, bool quiet, bool overwrite, const std::map<std::string, std::string>& records) {
          RunOptions o;
          o.output_dir = out, o.run_time = run_time, o.threads = threads, o.vtk = vtk, o.resume = resume, o.quiet = quiet;
          o.overwrite = overwrite;
          o.records.assign(records.begin(), records.end());
          RunSummary r;
          {
            py::gil_scoped_release release;
            r = run(s, o);
          }
          return py::dict("simulated_time"_a = r.simulated_time, "steps"_a = r.steps, "wall_seconds"_a = r.wall_seconds,
                          "particle_steps_per_second"_a = r.particle_steps_per_second, "interrupted"_a = r.interrupted,
                          "checkpoint"_a = r.checkpoint, "r"_a = scalars(r.r), "omega"_a = scalars(r.omega));
        },
        "setup"_a, "output_dir"_a = "ringshear-out", "run_time"_a = py::none(), "threads"_a = 0, "vtk"_a = true,
        "resume"_a = "", "quiet"_a = false, "overwrite"_a = false, "records"_a = std::map<std::string, std::string>{},
        R"doc(
Settle the set-up's filling, then shear it, in the run folder output_dir (bulk/README.md, "Run
folders"): setup.json, snapshots/, vtk/ (with snapshots.pvd for ParaView), timeseries.csv
(energies, coordination, forces and torques on the standing and rotating parts, the band's
surface centre), run.log, profile.csv and checkpoint.bin, each written whole. A folder holds one
run: a non-empty one is refused (ValueError) unless resume= continues its run from a checkpoint
(the same set-up; run_time may grow) or overwrite=True clears it. run_time [s] >= 0 replaces
the set-up's; threads >= 0 (0: all cores); records: {file name: text} written into the folder
too (the command line's config.toml). SIGINT/SIGTERM stop it cleanly with a checkpoint.
Returns a dict with the scaled angular velocity profile omega(r) of the second half of the run.)doc");
}
