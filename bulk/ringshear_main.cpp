// mesocontact-ringshear: the split-bottom ring shear cell from the command line.
//   mesocontact-ringshear --preset demo [--out DIR] [--time T] [--threads N] [--resume CKPT] [--no-vtk]
// (the same as `mesocontact ringshear` from the Python package).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "mesocontact/bulk/ring_shear.hpp"
#include "cli_flags.hpp"

namespace {
void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: mesocontact-ringshear [--preset ci|demo|thesis|quarter] [--out DIR] [--time SECONDS]\n"
               "                             [--threads N] [--resume CHECKPOINT | --overwrite] [--no-vtk] [--quiet] [--list]\n"
               "                             [--version]\n"
               "Settles the preset's filling, then shears it; writes DIR/setup.json, DIR/snapshots/*.bin,\n"
               "DIR/vtk/*.vtu with DIR/vtk/snapshots.pvd, DIR/timeseries.csv, DIR/run.log, DIR/profile.csv and\n"
               "DIR/checkpoint.bin (also on SIGINT/SIGTERM; continue with --resume DIR/checkpoint.bin).\n"
               "A run folder holds one run: a non-empty DIR is refused unless --resume or --overwrite (clears it).\n"
               "--time: seconds of shearing (>= 0; default the preset's); --threads: >= 0 (0: all cores).\n");
}
// A flag's value as a number, or std::invalid_argument naming the flag.
double number(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(x)) throw std::invalid_argument(flag + " takes a number, got '" + text + "'");
  return x;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace mesocontact::bulk;
  std::string name = "demo";
  RunOptions o;
  bool out_given = false;
  try {
    cli::Arguments args(argc, argv);
    while (args.next()) {
      const std::string& a = args.flag;
      auto value = [&] { return args.value(); };
      if (a == "--preset") name = value();
      else if (a == "--out") o.output_dir = value(), out_given = true;
      else if (a == "--time") o.run_time = number(a, value());
      else if (a == "--threads") o.threads = args.threads();
      else if (a == "--resume") o.resume = value();
      else if (a == "--overwrite") o.overwrite = true;
      else if (a == "--no-vtk") o.vtk = false;
      else if (a == "--quiet") o.quiet = true;
      else if (a == "--list") {
        for (const auto& n : preset_names()) std::printf("%s: %s\n\n", n.c_str(), preset(n).why.c_str());
        return 0;
      } else {
        return cli::last_flag(a, usage);
      }
    }
    if (!out_given) o.output_dir = "ringshear-" + name;
    const RingShear s = preset(name);
    const RunSummary r = run(s, o);
    std::printf("r [m], omega = <v_phi>/(r Omega) (second half of the shearing):\n");
    for (std::size_t k = 0; k < r.r.size(); ++k)
      if (std::isfinite(r.omega[k])) std::printf("  %.4f  %.3f\n", r.r[k], r.omega[k]);
    return r.interrupted ? 130 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesocontact-ringshear: error: %s\n", e.what());
    return 2;
  }
}
