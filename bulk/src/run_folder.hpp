#pragma once
// A ring-shear run folder (bulk/README.md, "Run folders"): it holds one run. Every file is
// written whole (to a temporary name, then renamed), so an interruption never leaves half a
// file; beside the snapshots it records what a DEM user reads of a run: timeseries.csv,
// vtk/snapshots.pvd and run.log.
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "binary_io.hpp"
#include "mesocontact/bulk/ring_shear.hpp"

namespace mesocontact::bulk::detail {

// Makes `dir` ready for a run: a fresh run needs an empty or absent folder, or `overwrite`,
// which clears it; a resumed run (`resume`) needs a folder that is empty or holds this same
// set-up (its setup.json equal to `setup_json` but for run_time, which a continuation may
// extend, and the labels name and why). std::invalid_argument naming the folder and the rule otherwise.
void prepare_run_folder(const std::string& dir, bool resume, bool overwrite, const std::string& setup_json);
// setup.json's "law" line as an earlier build wrote it (the flat tangential fields), written as
// this build writes the same law (ring_shear.cpp); other lines unchanged.
std::string law_line_of_earlier_build(const std::string& line);
// JSON text: a string's escapes, a number, and a contact model as setup.json writes it ({"normal": name,
// "parameters": {...}, "loading_stiffness": k, "<slot>": {"part": name, "parameters": {...}}, ...}).
std::string json_escaped(const std::string& text);
std::string json_number(double x);  // 17 digits; null for a non-finite x
std::string law_json(const ContactLaw& law);
// A set-up field's value as setup.json writes it (setup_field.hpp): a number by json_number, an
// integer whole, a text quoted and escaped, a list of numbers in brackets.
template <class Setup>
std::string field_json(const SetupFieldOf<Setup>& f, const Setup& s) {
  return std::visit([&](auto m) -> std::string {
    using M = decltype(m);
    if constexpr (std::is_same_v<M, std::string Setup::*>) {
      return "\"" + json_escaped(s.*m) + "\"";
    } else if constexpr (std::is_same_v<M, std::vector<double> Setup::*>) {
      std::string out = "[";
      for (std::size_t k = 0; k < (s.*m).size(); ++k) out += (k ? ", " : "") + json_number((s.*m)[k]);
      return out + "]";
    } else if constexpr (std::is_same_v<M, int Setup::*> || std::is_same_v<M, std::uint64_t Setup::*>) {
      return std::to_string(s.*m);
    } else {
      return json_number(f.get(s));
    }
  }, f.member);
}
// Removes the snapshots and VTK files numbered `first` and later (an interrupted attempt's files
// from after its last checkpoint: the continuation writes them again, bit for bit).
void remove_snapshots_from(const std::string& dir, long first);

// Refuses to resume a checkpoint of another set-up (std::invalid_argument naming what differs):
// its law, geometry, time step and gravity must be the set-up's.
void check_resumable(const Simulation& sim, const RingShear& setup);

// One row of timeseries.csv at the simulation's present state (header: timeseries_header()).
std::string timeseries_header();
std::string timeseries_row(const Simulation& sim, const RingShear& setup);
// walls.csv: a row per wall and output interval (header: walls_header()): time, the wall's name,
// the force and torque the particles exert on it (about its point; the origin for the geometry's
// walls), its point and velocity, its normal force and the particles touching it.
std::string walls_header();
std::string walls_rows(const Simulation& sim);  // the present state's rows, one per wall
// The rows of an existing timeseries.csv (or walls.csv) up to time t_max [s] (those a resumed run keeps).
std::vector<std::string> timeseries_rows_until(const std::string& path, double t_max);

// vtk/snapshots.pvd: the VTK files of a run as one time series for ParaView.
std::string pvd_collection(const std::vector<std::pair<double, std::string>>& files);

// run.log: the driver's messages, appended and flushed line by line (and echoed to stderr
// unless quiet).
class RunLog {
 public:
  RunLog(const std::string& path, bool echo);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;
  void line(const std::string& text);  // one line, time-stamped in the file, echoed unless quiet
  void note(const std::string& text);  // the same, in the file only
 private:
  std::FILE* f_ = nullptr;
  bool echo_;
};

}  // namespace mesocontact::bulk::detail
