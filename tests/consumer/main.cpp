// A user's program on the installed libraries: one collision of the fig. 3.7 law against its
// closed form (eq. 3.28), and the coarse-graining's options checked against their rules.
#include <cmath>
#include <cstdio>

#include "mesocontact/analytics/closed_forms.hpp"
#include "mesocontact/bulk/coarse_graining.hpp"
#include "mesocontact/collision/collision.hpp"
#include "mesocontact/contact/normal_law.hpp"
#include "mesocontact/version.hpp"

int main() {
  using namespace mesocontact;
  const auto pair = contact::Pair::equal_spheres(1.1e-3, 2000.0);
  const contact::LudingModel model(contact::Luding({100.0, 500.0, 100.0, 0.05, contact::Luding::Interpolation::linear},
                                                   pair.reduced_radius),
                                   0.0);
  collision::Options o;
  o.method = collision::Method::exact;
  const double vp = analytics::plastic_limit_velocity(model.elastic(), pair);
  const auto r = collision::collide(model, pair, 0.3 * vp, o);
  const double closed = analytics::restitution(4.0, 1.0, 0.3);
  bulk::cg::Options cg;
  cg.width = 1e-3;
  cg.axes = {{0.01, 0.02, 4}, {0.0, 0.01, 4}};
  cg.validate();
  std::printf("mesocontact %s: e_n = %.15f, closed form %.15f\n", version, r.e_n, closed);
  return std::abs(r.e_n - closed) < 1e-12 ? 0 : 1;
}
