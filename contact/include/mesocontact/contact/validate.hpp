#pragma once
// Parameter checks shared by every law: each failure names the parameter and the rule.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mesocontact::contact::check {

[[noreturn]] inline void fail(const std::string& law, const std::string& name, double value, const std::string& rule) {
  std::ostringstream os;
  os.precision(17);
  os << law << ": " << name << " = " << value << " is invalid: " << rule;
  throw std::invalid_argument(os.str());
}

inline void finite(const char* law, const char* name, double x) {
  if (!std::isfinite(x)) fail(law, name, x, "it must be a finite number");
}
inline void positive(const char* law, const char* name, double x) {
  finite(law, name, x);
  if (!(x > 0.0)) fail(law, name, x, "it must be > 0");
}
inline void non_negative(const char* law, const char* name, double x) {
  finite(law, name, x);
  if (!(x >= 0.0)) fail(law, name, x, "it must be >= 0");
}

}  // namespace mesocontact::contact::check
