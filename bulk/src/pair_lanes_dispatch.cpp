// Which vector kernels the pair pass uses (pair_block.hpp, lane_kernels): the widest this build
// holds and this CPU runs, or the one MESOCONTACT_SIMD names; MESOCONTACT_SIMD=off: none.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "pair_block.hpp"

namespace mesocontact::bulk {
#ifdef MESOCONTACT_HAVE_AVX2
namespace avx2 {
extern const detail::LaneKernels kernels;
}
#endif
#ifdef MESOCONTACT_HAVE_AVX512
namespace avx512 {
extern const detail::LaneKernels kernels;
}
#endif
}  // namespace mesocontact::bulk

namespace mesocontact::bulk::detail {
namespace {

struct Built {
  const LaneKernels* kernels;
  bool (*runs)();  // whether this CPU has the instruction set
};
// widest first
const Built kBuilt[] = {
#ifdef MESOCONTACT_HAVE_AVX512
    {&avx512::kernels, [] { return __builtin_cpu_supports("avx512f") != 0; }},
#endif
#ifdef MESOCONTACT_HAVE_AVX2
    {&avx2::kernels, [] { return __builtin_cpu_supports("avx2") != 0; }},
#endif
    {nullptr, nullptr}};

const LaneKernels* choose() {
  const char* env = std::getenv("MESOCONTACT_SIMD");
  const std::string want = env ? env : "";
  if (want == "off") return nullptr;
  std::string names;
  for (const Built& b : kBuilt) {
    if (!b.kernels) break;
    if (want.empty() || want == "auto") {
      if (b.runs()) return b.kernels;
      continue;
    }
    if (want == b.kernels->name) {
      if (!b.runs())
        throw std::invalid_argument("MESOCONTACT_SIMD=" + want + ": this CPU has no " + want +
                                    " (unset it, or set it to 'off' or another built set)");
      return b.kernels;
    }
    names += std::string(names.empty() ? "" : ", ") + b.kernels->name;
  }
  if (want.empty() || want == "auto") return nullptr;
  throw std::invalid_argument("MESOCONTACT_SIMD must be 'auto' (the default), 'off' or one of the sets this build holds (" +
                              (names.empty() ? std::string("none") : names) + "), got '" + want + "'");
}

}  // namespace

const LaneKernels* lane_kernels() { return choose(); }

}  // namespace mesocontact::bulk::detail
