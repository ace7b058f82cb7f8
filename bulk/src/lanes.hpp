#pragma once
// A pack of MESOCONTACT_LANES_WIDTH doubles (4: AVX2, 8: AVX-512) for the vector pair pass: the
// component type of contact::BasicVec3 there (contact/vec3.hpp). Every operation is the IEEE
// one of each lane (add, subtract, multiply, divide, square root: correctly rounded; no fused
// multiply-adds, -ffp-contract=off), so a formula written once on BasicVec3<T> gives in each
// lane the bits the scalar kernel gives. Included only by pair_lanes.cpp, which is compiled once
// per instruction set, each time in its own namespace MESOCONTACT_LANES_NS (so that no inline
// function compiled for one instruction set can stand in for another's: bulk/CMakeLists.txt).
#include <immintrin.h>

#include <cstring>

namespace mesocontact::bulk::MESOCONTACT_LANES_NS {

inline constexpr int kWidth = MESOCONTACT_LANES_WIDTH;
using RawLanes = double __attribute__((vector_size(8 * kWidth)));
using RawMask = long long __attribute__((vector_size(8 * kWidth)));

struct Mask {
  RawMask bits;  // all ones where true
};

struct Lanes {
  RawLanes v;
  Lanes() : v(RawLanes{}) {}
  Lanes(double s) : v(RawLanes{} + s) {}  // NOLINT: a scalar stands for every lane
  explicit Lanes(RawLanes r) : v(r) {}
  static Lanes load(const double* p) {  // kWidth doubles
    RawLanes r;
    std::memcpy(&r, p, sizeof r);
    return Lanes(r);
  }
  void store(double* p) const { std::memcpy(p, &v, sizeof v); }
  Lanes& operator+=(Lanes o) { v += o.v; return *this; }
  Lanes& operator-=(Lanes o) { v -= o.v; return *this; }
  Lanes& operator*=(Lanes o) { v *= o.v; return *this; }
  friend Lanes operator+(Lanes a, Lanes b) { return Lanes(a.v + b.v); }
  friend Lanes operator-(Lanes a, Lanes b) { return Lanes(a.v - b.v); }
  friend Lanes operator*(Lanes a, Lanes b) { return Lanes(a.v * b.v); }
  friend Lanes operator/(Lanes a, Lanes b) { return Lanes(a.v / b.v); }
  friend Lanes operator-(Lanes a) { return Lanes(-a.v); }  // the sign flipped, as the scalar's
  friend Mask operator>(Lanes a, Lanes b) { return {a.v > b.v}; }
};

inline Lanes sqrt(Lanes a) {
#if MESOCONTACT_LANES_WIDTH == 8
  return Lanes(_mm512_maskz_sqrt_pd(static_cast<__mmask8>(0xff), a.v));  // (_mm512_sqrt_pd trips GCC 12's -Wmaybe-uninitialized)
#else
  return Lanes(_mm256_sqrt_pd(a.v));
#endif
}
inline Lanes fabs(Lanes a) {  // the sign bit cleared, as std::fabs
  return Lanes(__builtin_bit_cast(RawLanes, __builtin_bit_cast(RawMask, a.v) & (RawMask{} + 0x7fffffffffffffffLL)));
}
inline Lanes select(Mask c, Lanes a, Lanes b) {
  return Lanes(__builtin_bit_cast(RawLanes, (c.bits & __builtin_bit_cast(RawMask, a.v)) |
                                          (~c.bits & __builtin_bit_cast(RawMask, b.v))));
}

}  // namespace mesocontact::bulk::MESOCONTACT_LANES_NS
