#pragma once
// A minimal 3-vector so that contact/ stays dependency-free. Its component type is a parameter:
// double everywhere (Vec3), or a pack of SIMD lanes where the bulk engine evaluates several
// contacts at once (bulk/src/lanes.hpp). A formula written on BasicVec3<T> with the element-wise
// functions below (select, and sqrt/fabs found by argument-dependent lookup) is then one
// definition for both, computing in each lane exactly what the double version computes.
#include <cmath>
#include <type_traits>

namespace mesocontact::contact {

template <class T>
struct BasicVec3 {
  using value_type = T;
  T x{}, y{}, z{};
  constexpr BasicVec3& operator+=(const BasicVec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  constexpr BasicVec3& operator-=(const BasicVec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  constexpr BasicVec3& operator*=(const T& s) { x *= s; y *= s; z *= s; return *this; }
};
using Vec3 = BasicVec3<double>;

// The scalar's own type, deduced from the vector alone (so that 2 * v converts the 2).
template <class T>
using Scalar = std::type_identity_t<T>;

template <class T>
constexpr BasicVec3<T> operator+(BasicVec3<T> a, const BasicVec3<T>& b) { return a += b; }
template <class T>
constexpr BasicVec3<T> operator-(BasicVec3<T> a, const BasicVec3<T>& b) { return a -= b; }
template <class T>
constexpr BasicVec3<T> operator-(const BasicVec3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T>
constexpr BasicVec3<T> operator*(const Scalar<T>& s, BasicVec3<T> a) { return a *= s; }
template <class T>
constexpr BasicVec3<T> operator*(BasicVec3<T> a, const Scalar<T>& s) { return a *= s; }
template <class T>
constexpr T dot(const BasicVec3<T>& a, const BasicVec3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T>
inline T norm(const BasicVec3<T>& a) {
  using std::sqrt;
  return sqrt(dot(a, a));
}
template <class T>
constexpr BasicVec3<T> cross(const BasicVec3<T>& a, const BasicVec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Element-wise choice c ? a : b, both evaluated (a lane pack overloads it for its mask). A
// formula that must stay one definition for doubles and lanes writes its branches with it.
constexpr double select(bool c, double a, double b) { return c ? a : b; }
template <class Mask, class T>
constexpr BasicVec3<T> select(const Mask& c, const BasicVec3<T>& a, const BasicVec3<T>& b) {
  return {select(c, a.x, b.x), select(c, a.y, b.y), select(c, a.z, b.z)};
}

}  // namespace mesocontact::contact
