// mesocontact._core.cg: the coarse-graining of bulk/coarse_graining.hpp on numpy arrays
// and on a live Simulation. The labelled grids (xarray) are built in mesocontact/cg.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

#include "mesocontact/bulk/coarse_graining.hpp"

namespace py = pybind11;
using namespace pybind11::literals;
using namespace mesocontact::bulk;

namespace {

// Any numpy layout or dtype, read as a contiguous float64 copy.
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Ints = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

void check_shape(const py::array& a, const char* what, py::ssize_t n, int cols) {
  const bool ok = cols == 0 ? (a.ndim() == 1 && a.shape(0) == n) : (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == cols);
  if (!ok)
    throw std::invalid_argument(std::string("cg: ") + what + " must have shape (" + std::to_string(n) +
                                (cols ? ", " + std::to_string(cols) : std::string(",")) + ")");
}
Vec3 row(const Doubles& a, py::ssize_t i) { return {a.at(i, 0), a.at(i, 1), a.at(i, 2)}; }

cg::Snapshot snapshot_from(double time, const Doubles& x, const Doubles& v, const Doubles& radius, const Doubles& density,
                           const Ints& kind, const Ints& first, const Ints& second, const Doubles& force,
                           const Doubles& branch, const Doubles& overlap) {
  const py::ssize_t n = radius.ndim() == 1 ? radius.shape(0) : -1;
  if (n < 0) throw std::invalid_argument("cg: radius must be one-dimensional");
  check_shape(x, "position", n, 3), check_shape(v, "velocity", n, 3), check_shape(density, "density", n, 0);
  check_shape(kind, "kind", n, 0);
  const py::ssize_t m = first.ndim() == 1 ? first.shape(0) : -1;
  if (m < 0) throw std::invalid_argument("cg: first must be one-dimensional");
  check_shape(second, "second", m, 0), check_shape(force, "force", m, 3), check_shape(branch, "branch", m, 3);
  check_shape(overlap, "overlap", m, 0);
  cg::Snapshot s;
  s.time = time;
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto k = kind.at(i);
    if (k < 0 || k > 2) throw std::invalid_argument("cg: kind must be 0 (mobile), 1 or 2 (glued), got " + std::to_string(k));
    s.particles.add(row(x, i), radius.at(i), density.at(i), static_cast<Kind>(k), row(v, i));
  }
  s.contacts.resize(static_cast<std::size_t>(m));
  for (py::ssize_t c = 0; c < m; ++c) {
    auto& r = s.contacts[static_cast<std::size_t>(c)];
    r.first = first.at(c), r.second = second.at(c), r.force = row(force, c), r.branch = row(branch, c);
    r.overlap = overlap.at(c);
  }
  return s;
}

py::array_t<double> view(const std::vector<double>& v, std::size_t points, py::handle owner) {
  const auto per = points ? v.size() / points : 0;
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(points)};
  if (per == 3) shape.push_back(3);
  if (per == 9) shape.push_back(3), shape.push_back(3);
  return py::array_t<double>(shape, v.data(), owner);
}

}  // namespace

void bind_cg(py::module_& root) {
  auto m = root.def_submodule("cg", "Coarse-graining of particles and contacts into continuum fields (compiled part).");

  py::class_<cg::Axis>(m, "Axis", "n grid points at the centres of n equal cells spanning [min, max] [m].")
      .def(py::init([](double lo, double hi, int n) { return cg::Axis{lo, hi, n}; }), "min"_a, "max"_a, "n"_a)
      .def_readwrite("min", &cg::Axis::min)
      .def_readwrite("max", &cg::Axis::max)
      .def_readwrite("n", &cg::Axis::n)
      .def_property_readonly("points", [](const cg::Axis& a) {
        py::array_t<double> x(a.n);
        for (int k = 0; k < a.n; ++k) x.mutable_at(k) = a.point(k);
        return x;
      })
      .def("__repr__", [](const cg::Axis& a) {
        return "Axis(min=" + std::to_string(a.min) + ", max=" + std::to_string(a.max) + ", n=" + std::to_string(a.n) + ")";
      });

  py::class_<cg::Options>(m, "Options", "Coarse-graining options (see mesocontact.cg.Options).")
      .def(py::init([](const std::string& coordinates, const std::string& kernel, double width, double cutoff,
                       std::vector<cg::Axis> axes, double wedge_angle, double area, double rotation_rate, int min_samples,
                       double kn, double d, double rho_p, int threads, const std::string& method, int mesh_resolution) {
             cg::Options o;
             o.coordinates = cg::coordinates_from_name(coordinates);
             o.kernel = cg::kernel_from_name(kernel);
             o.width = width, o.cutoff = cutoff, o.axes = std::move(axes), o.wedge_angle = wedge_angle, o.area = area;
             o.rotation_rate = rotation_rate, o.min_samples = min_samples;
             o.normal_stiffness = kn, o.mean_diameter = d, o.particle_density = rho_p, o.threads = threads;
             o.method = cg::method_from_name(method), o.mesh_resolution = mesh_resolution;
             o.validate();
             return o;
           }),
           "coordinates"_a, "kernel"_a, "width"_a, "cutoff"_a, "axes"_a, "wedge_angle"_a, "area"_a, "rotation_rate"_a,
           "min_samples"_a, "normal_stiffness"_a, "mean_diameter"_a, "particle_density"_a, "threads"_a = 0,
           "method"_a = "automatic", "mesh_resolution"_a = 6)
      .def_property_readonly("coordinates", [](const cg::Options& o) { return cg::name(o.coordinates); })
      .def_property_readonly("kernel", [](const cg::Options& o) { return cg::name(o.kernel); })
      .def_readonly("width", &cg::Options::width)
      .def_readonly("cutoff", &cg::Options::cutoff)
      .def_readonly("axes", &cg::Options::axes)
      .def_readonly("wedge_angle", &cg::Options::wedge_angle)
      .def_readonly("area", &cg::Options::area)
      .def_readonly("rotation_rate", &cg::Options::rotation_rate)
      .def_readonly("min_samples", &cg::Options::min_samples)
      .def_readonly("normal_stiffness", &cg::Options::normal_stiffness)
      .def_readonly("mean_diameter", &cg::Options::mean_diameter)
      .def_readonly("particle_density", &cg::Options::particle_density)
      .def_readonly("threads", &cg::Options::threads)
      .def_property_readonly("method", [](const cg::Options& o) { return cg::name(o.method); })
      .def_property_readonly("resolved_method", [](const cg::Options& o) { return cg::name(o.resolved_method()); })
      .def_readonly("mesh_resolution", &cg::Options::mesh_resolution);

  py::class_<cg::Sums> sums_class(m, "Sums", "The additive kernel sums of one or more snapshots (numpy views).");
  sums_class.def(py::init<std::size_t>(), "points"_a = 0)
      .def_readonly("points", &cg::Sums::points)
      .def_readwrite("weight", &cg::Sums::weight)
      .def("add", &cg::Sums::add, "other"_a, "w"_a = 1.0, "self += w * other")
      .def("scale", &cg::Sums::scale, "s"_a)
      .def("copy", [](const cg::Sums& s) { return cg::Sums(s); });
  for (const cg::SumField& f : cg::sum_fields())  // one numpy view per row of the table
    sums_class.def_property_readonly(f.name, [member = f.member](py::object self) {
      const auto& s = self.cast<const cg::Sums&>();
      return view(s.*member, s.points, self);
    }, (std::string(f.meaning) + " [" + f.unit + "]").c_str());
  auto table = [](const auto& rows) {
    py::list out;
    for (const auto& f : rows)
      out.append(py::dict("name"_a = f.name, "components"_a = f.components, "unit"_a = f.unit, "meaning"_a = f.meaning));
    return out;
  };
  m.def("sum_fields", [table] { return table(cg::sum_fields()); },
        "The kernel sums' table: name, components per point, unit, meaning (bulk/coarse_graining.hpp).");
  m.def("derived_fields", [table] { return table(cg::derived_fields()); },
        "The derived fields' table: name, components per point, unit, meaning (bulk/coarse_graining.hpp).");

  m.def("coarse_grain_arrays",
        [](double time, const Doubles& x, const Doubles& v, const Doubles& radius, const Doubles& density, const Ints& kind,
           const Ints& first, const Ints& second, const Doubles& force, const Doubles& branch, const Doubles& overlap,
           const cg::Options& o) {
          const auto s = snapshot_from(time, x, v, radius, density, kind, first, second, force, branch, overlap);
          py::gil_scoped_release release;
          return cg::coarse_grain(s, o);
        },
        "time"_a, "position"_a, "velocity"_a, "radius"_a, "density"_a, "kind"_a, "first"_a, "second"_a, "force"_a,
        "branch"_a, "overlap"_a, "options"_a,
        "Kernel sums of one snapshot given as arrays (contacts index the particle arrays; walls second < 0).");
  m.def("coarse_grain_simulation",
        [](const Simulation& sim, const cg::Options& o) {
          const auto s = cg::snapshot_of(sim);
          py::gil_scoped_release release;
          return cg::coarse_grain(s, o);
        },
        "simulation"_a, "options"_a, "Kernel sums of a live Simulation's current state.");
  m.def("coarse_grain_file",
        [](const std::string& path, const cg::Options& o) {
          double t = 0;
          cg::Sums sums;
          {
            py::gil_scoped_release release;
            const auto s = cg::read_snapshot(path);
            t = s.time;
            sums = cg::coarse_grain(s, o);
          }
          return py::make_tuple(t, std::move(sums));
        },
        "path"_a, "options"_a, "(time, kernel sums) of a snapshot file.");
  m.def("derive",
        [](const cg::Sums& s, const cg::Options& o) {
          cg::Fields f;
          {
            py::gil_scoped_release release;
            f = cg::derive(s, o);
          }
          py::dict d;
          for (const cg::DerivedField& t : cg::derived_fields())
            d[t.name] = view(f.*t.member, f.points, py::none()).attr("copy")();
          return d;
        },
        "sums"_a, "options"_a, "Derived fields of (time-averaged) sums: a dict of arrays, NaN where masked.");
  m.def("sphere_volume_in_ring_cell", &cg::sphere_volume_in_ring_cell, "r_c"_a, "z_c"_a, "a"_a, "r1"_a, "r2"_a, "z1"_a,
        "z2"_a, "Exact volume [m^3] of a sphere inside the ring cell r1 <= r <= r2, z1 <= z <= z2.");
  m.def("sphere_volume_in_slab", &cg::sphere_volume_in_slab, "z_c"_a, "a"_a, "z1"_a, "z2"_a,
        "Exact volume [m^3] of a sphere inside the slab z1 <= z <= z2.");
}
