// mesocontact-agglomerate: the agglomerate test of appendix 3.D from the command line.
//   mesocontact-agglomerate [--preset thesis|luding2008|small] [--out DIR] [--threads N] [--only TEST]...
//                           [--overwrite] [--no-vtk] [--quiet] [--list] [--tests]
// (the same as `mesocontact agglomerate` from the Python package, which also draws the loops).
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "mesocontact/bulk/agglomerate.hpp"
#include "cli_flags.hpp"

namespace {
void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: mesocontact-agglomerate [--preset thesis|luding2008|small] [--out DIR] [--threads N]\n"
               "                               [--only TEST]... [--overwrite] [--no-vtk] [--quiet] [--list] [--tests]\n"
               "                               [--version]\n"
               "Sinters the preset's sample between six servo walls, releases it, then runs its tension and\n"
               "compression cycles; writes DIR/setup.json, DIR/stages.csv, DIR/sintered.bin, DIR/released.bin,\n"
               "DIR/loops/<test>.csv, DIR/vtk/ and DIR/run.log. Run again to resume what is left (a running test\n"
               "checkpoints to DIR/test.bin on SIGINT/SIGTERM and every 5 minutes); a folder of another set-up is\n"
               "refused unless --overwrite (clears it). --only: run just that test (see --tests); --threads >= 0\n"
               "(0: all cores; default 1).\n");
}
}  // namespace

int main(int argc, char** argv) {
  using namespace mesocontact::bulk;
  std::string name = "thesis";
  AgglomerateOptions o;
  bool out_given = false, list_tests = false;
  try {
    cli::Arguments args(argc, argv);
    while (args.next()) {
      const std::string& a = args.flag;
      auto value = [&] { return args.value(); };
      if (a == "--preset") name = value();
      else if (a == "--out") o.output_dir = value(), out_given = true;
      else if (a == "--threads") {
        o.threads = args.threads();
      } else if (a == "--only") o.only.push_back(value());
      else if (a == "--overwrite") o.overwrite = true;
      else if (a == "--no-vtk") o.vtk = false;
      else if (a == "--quiet") o.quiet = true;
      else if (a == "--tests") list_tests = true;
      else if (a == "--list") {
        for (const auto& n : agglomerate_preset_names()) std::printf("%s: %s\n\n", n.c_str(), agglomerate_preset(n).why.c_str());
        return 0;
      } else {
        return cli::last_flag(a, usage);
      }
    }
    const Agglomerate s = agglomerate_preset(name);
    if (list_tests) {
      for (const LoopTest& t : agglomerate_tests(s)) std::printf("%s\n", t.file_name().c_str());
      return 0;
    }
    if (!out_given) o.output_dir = "agglomerate-" + name;
    check(s);
    const AgglomerateSummary r = run(s, o);
    for (const StageState& st : r.stages)
      std::printf("%s: nu = %.4f, C = %.3f%s\n", st.stage.c_str(), st.solid_fraction, st.coordination,
                  st.converged ? "" : " (not converged)");
    std::printf("%zu loop(s) in %s/loops%s\n", r.loops.size(), o.output_dir.c_str(),
                r.pending.empty() ? "" : (", " + std::to_string(r.pending.size()) + " test(s) pending").c_str());
    return r.interrupted ? 130 : 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mesocontact-agglomerate: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesocontact-agglomerate: %s\n", e.what());
    return 1;
  }
}
