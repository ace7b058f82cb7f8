#pragma once
// The vector pair pass's block of touching pairs, in a structure-of-arrays layout (one array per
// component, lane k of a pack at index k), and the kernels of one instruction set that run on
// it (pair_lanes.cpp). The engine (system.hpp, pair_range_lanes) gathers up to kBlockPairs
// touching pairs' kinematics, calls `geometry`, evaluates each pair's normal law (the law's own
// code, per contact), calls the tangential part's kernel, and scatters the forces in pair order:
// the same sums, in the same order, as the scalar kernel.
#include <cstddef>
#include <cstdint>
#include <initializer_list>

#include "mesocontact/contact/tangential.hpp"

namespace mesocontact::bulk::detail {

inline constexpr std::size_t kBlockPairs = 64;  // a multiple of every lane width (4, 8)

struct PairBlock {
  using Column = double[kBlockPairs];
  using Columns = Column[3];  // x, y, z
  std::size_t count = 0;  // pairs in the block; the lanes up to the next multiple of the width are padding
  std::uint32_t pair[kBlockPairs];  // each one's index in the pair list
  // in: the kinematics in the first body's frame (contact/contact_forces.hpp, Kinematics), the spring
  alignas(64) Columns rel, vi, vj, wi, wj;
  alignas(64) Column ai, aj;
  alignas(64) Columns spring;  // the tangential part's history xi: in, and out updated
  // out of `geometry` (contact/contact_stages.hpp, ContactGeometry)
  alignas(64) Column d, vn;
  alignas(64) Columns n, vrel;
  // the engine's, per pair: the normal force and the tangential spring's stiffness of this step
  alignas(64) Column fn, kt;
  // out of the tangential kernel: the force on the first body and the torques on both
  alignas(64) Columns force, torque_i, torque_j;
};

// The padding lanes of a block of b.count pairs, up to the next multiple of `width`: copies of the
// last pair. pad_inputs before the geometry kernel (the kinematics and springs), pad_law after the
// per-pair normal law (its normal force and the spring's stiffness).
inline void pad_columns(const PairBlock& b, std::size_t width, auto&... column) {
  const std::size_t n = b.count, padded = (n + width - 1) / width * width;
  for (std::size_t l = n; l < padded; ++l) ((column[l] = column[n - 1]), ...);
}
inline void pad_inputs(PairBlock& b, std::size_t width) {
  for (PairBlock::Columns* c : {&b.rel, &b.vi, &b.vj, &b.wi, &b.wj, &b.spring})
    pad_columns(b, width, (*c)[0], (*c)[1], (*c)[2]);
  pad_columns(b, width, b.ai, b.aj);
}
inline void pad_law(PairBlock& b, std::size_t width) { pad_columns(b, width, b.fn, b.kt); }

// The kernels of one instruction set (`width` lanes); each processes lanes [0, count rounded
// up to the width), the padding lanes holding copies of a real pair.
struct LaneKernels {
  const char* name;  // "avx2", "avx512"
  int width;
  void (*geometry)(PairBlock&);
  void (*coulomb)(const contact::CoulombFriction&, bool friction_on, double dt, PairBlock&);
  void (*mindlin)(const contact::MindlinFriction&, bool friction_on, double dt, PairBlock&);
};

// The kernels the vector pair pass uses on this CPU: the widest it supports, or the one
// MESOCONTACT_SIMD names ("avx2", "avx512"); nullptr where none is built or supported, or where
// MESOCONTACT_SIMD=off: the scalar kernel (the reference) runs. std::invalid_argument for a
// MESOCONTACT_SIMD this build or CPU cannot honour (pair_lanes_dispatch.cpp).
const LaneKernels* lane_kernels();

}  // namespace mesocontact::bulk::detail
