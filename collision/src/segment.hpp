#pragma once
// What the collision driver hands an integrator for one smooth branch, in the
// driver's scaled units (time T = sqrt(m_r/k), velocity v_ref, overlap v_ref T):
//   d'' = -(stiffness d + offset + damping d')
// and the root functions that end the segment.
#include <array>

#include "mesocontact/contact/branch.hpp"

namespace mesocontact::collision::detail {

enum class Role : unsigned char { stuck, change, observe };

struct Root {
  contact::SwitchKind kind = contact::SwitchKind::overlap;
  double at = 0;  // scaled overlap (overlap switches)
  int direction = 0;
  Role role = Role::change;
  int law_index = -1;  // index into the law's switch list

  [[nodiscard]] double value(double d, double v) const { return kind == contact::SwitchKind::overlap ? d - at : v; }
};

struct Segment {
  double stiffness = 0, offset = 0, damping = 0;
  std::array<Root, 6> roots{};
  int n_roots = 0;
  double time_limit = 0;  // scaled duration after which the pair counts as at rest
  [[nodiscard]] double acceleration(double d, double v) const { return -(stiffness * d + offset + damping * v); }
};

struct Hit {
  double t = 0, d = 0, v = 0;
  int root = -1;  // index into Segment::roots; -1: time limit reached
};

// Called with scaled (t, d, v) along the segment when a trajectory is recorded.
struct Recorder {
  virtual void operator()(double t, double d, double v) = 0;
  virtual ~Recorder() = default;
};

}  // namespace mesocontact::collision::detail
