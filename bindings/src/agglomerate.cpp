// Python bindings of the agglomerate test of appendix 3.D (bulk/agglomerate.hpp): the set-up,
// its presets and field table, and the run into its folder. The Python half
// (mesocontact.agglomerate) reads the folder and draws the loops.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>
#include <string>

#include "mesocontact/bulk/agglomerate.hpp"
#include "setup_fields.hpp"

namespace py = pybind11;
using namespace pybind11::literals;
using namespace mesocontact::bulk;

void bind_agglomerate(py::module_& root) {
  auto m = root.def_submodule("agglomerate", "The agglomerate test of appendix 3.D (compiled part).");
  py::class_<Agglomerate> agglomerate(m, "Agglomerate",
                                      "An agglomerate test's set-up (see preset()); every field can be changed before "
                                      "run(). The fields, units and rules: fields().");
  mesocontact::bindings::def_fields(agglomerate, agglomerate_fields());  // name, why, per_side, ... (the table)
  agglomerate.def(py::init<>())
      .def_readwrite("law", &Agglomerate::law)
      .def_property_readonly("tests", [](const Agglomerate& s) {
        py::list out;
        for (const LoopTest& t : agglomerate_tests(s)) out.append(t.file_name());
        return out;
      }, "the names of its tests, in the order run (loops/<name>.csv)")
      .def_property_readonly("scales", [](const Agglomerate& s) {
        const AgglomerateScales c = scales(s);
        return py::dict("d0"_a = c.d0, "kp"_a = c.kp, "contact_time"_a = c.contact_time, "time_step"_a = c.time_step);
      }, "d0 [m], k_p [N/m], t_c [s] and the time step [s]")
      .def("to_json", [](const Agglomerate& s) { return to_json(s); })
      .def(py::pickle([](const Agglomerate& s) {
             return py::make_tuple(py::cast(s.law), mesocontact::bindings::fields_state(agglomerate_fields(), s));
           },
           [](py::tuple t) {
             if (t.size() != 2) throw std::invalid_argument("Agglomerate: a pickle of 2 items expected");
             Agglomerate s;
             s.law = t[0].cast<ContactLaw>();
             mesocontact::bindings::set_fields_state(agglomerate_fields(), s, t[1].cast<py::dict>());
             return s;
           }))
      .def("__repr__", [](const Agglomerate& s) {
        std::ostringstream o;
        o << "Agglomerate('" << s.name << "': " << s.per_side * s.per_side * s.per_side << " primaries, "
          << agglomerate_tests(s).size() << " tests)";
        return o.str();
      });
  m.def("preset", &agglomerate_preset, "name"_a, "The set-ups 'thesis', 'luding2008', 'small', each with its reasons in .why.");
  m.def("preset_names", &agglomerate_preset_names);
  m.def("fields", [] { return mesocontact::bindings::field_table(agglomerate_fields()); },
        "The agglomerate set-up's field table (name, unit, meaning, type, valid range): bulk/agglomerate.hpp.");
  m.def("check", py::overload_cast<const Agglomerate&>(&check), "setup"_a,
        "Refuse (ValueError naming the field and the rule) a set-up that run() would refuse.");
  m.def("run", [](const Agglomerate& s, const std::string& out, int threads, bool vtk, bool quiet, bool overwrite,
                  const std::vector<std::string>& only, double checkpoint_interval) {
          AgglomerateOptions o;
          o.output_dir = out, o.threads = threads, o.vtk = vtk, o.quiet = quiet, o.overwrite = overwrite, o.only = only;
          o.checkpoint_interval = checkpoint_interval;
          AgglomerateSummary r;
          {
            py::gil_scoped_release release;
            r = run(s, o);
          }
          return py::dict("loops"_a = r.loops, "pending"_a = r.pending, "interrupted"_a = r.interrupted,
                          "wall_seconds"_a = r.wall_seconds);
        },
        "setup"_a, "output_dir"_a = "agglomerate-out", "threads"_a = 1, "vtk"_a = true, "quiet"_a = false,
        "overwrite"_a = false, "only"_a = std::vector<std::string>{}, "checkpoint_interval"_a = 300.0,
        R"doc(
Sinter, release and test the set-up in the run folder output_dir (bulk/README.md, "Agglomerate"):
setup.json, stages.csv, sintered.bin, released.bin, loops/<test>.csv, vtk/, run.log. The same
set-up's folder resumes what is left; another's is refused (ValueError) unless overwrite=True
(clears it). only: the tests to run (names from setup.tests); threads >= 0 (0: all cores).
SIGINT/SIGTERM stop it with a checkpoint of the running test (test.bin), which the next run
continues. Returns {"loops", "pending", "interrupted", "wall_seconds"}.)doc");
}
