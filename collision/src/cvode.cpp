// CVODE path: Adams-Moulton with fixed-point iteration (the branches are smooth
// and non-stiff in the scaled units), one workspace per thread re-initialised at
// every branch switch; the switching functions are CVODE root functions with
// their crossing directions set per branch. The root-function count is fixed
// (unused ones are constant) so no root memory is reallocated at a switch, and a
// turning point inside a branch (an observer root) continues without re-init.
// Measured (tests/bench): Newton with a dense 2x2 Jacobian, fused vector
// kernels, the maximum order and a prescribed initial step all changed the cost
// by < 10%; the cost is the order ramp-up after each re-init (~70 steps per
// branch at rtol ~1e-13), which a multistep method cannot avoid.
#include "cvode.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <array>
#include <stdexcept>
#include <string>

namespace mesocontact::collision::detail {
namespace {

constexpr int kRoots = 6;

void ensure(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed: " + CVodeGetReturnFlagName(flag));
}

void silent(int, const char*, const char*, char*, void*) {}

class Workspace {
 public:
  Workspace() {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("CVODE: cannot create SUNContext");
    y_ = N_VNew_Serial(2, ctx_);
    mem_ = CVodeCreate(CV_ADAMS, ctx_);
    if (y_ == nullptr || mem_ == nullptr) throw std::runtime_error("CVODE: cannot allocate workspace");
    NV_Ith_S(y_, 0) = 0.0;
    NV_Ith_S(y_, 1) = 0.0;
    ensure(CVodeInit(mem_, &Workspace::rhs, 0.0, y_), "CVodeInit");
    ensure(CVodeSetErrHandlerFn(mem_, &silent, nullptr), "CVodeSetErrHandlerFn");
    ensure(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
    ensure(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    ensure(CVodeRootInit(mem_, kRoots, &Workspace::roots), "CVodeRootInit");
    ensure(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
    ensure(CVodeSetMaxNumSteps(mem_, 10000), "CVodeSetMaxNumSteps");
  }
  ~Workspace() {
    CVodeFree(&mem_);
    SUNNonlinSolFree(nls_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  Hit advance(const Segment& s, double t0, double d0, double v0, bool restart, const CvodeSettings& settings,
              Recorder* recorder) {
    segment_ = s;
    if (restart) {
      NV_Ith_S(y_, 0) = d0;
      NV_Ith_S(y_, 1) = v0;
      ensure(CVodeReInit(mem_, t0, y_), "CVodeReInit");
      if (settings.rtol != rtol_ || settings.atol != atol_) {
        ensure(CVodeSStolerances(mem_, settings.rtol, settings.atol), "CVodeSStolerances");
        rtol_ = settings.rtol;
        atol_ = settings.atol;
      }
      std::array<int, kRoots> dir{};
      for (int i = 0; i < s.n_roots; ++i) dir[i] = s.roots[i].direction;
      ensure(CVodeSetRootDirection(mem_, dir.data()), "CVodeSetRootDirection");
      ensure(CVodeSetStopTime(mem_, t0 + s.time_limit), "CVodeSetStopTime");
    }
    sunrealtype t = t0;
    // CV_NORMAL takes up to 10^4 internal steps per call; 100 calls bound a segment.
    const int task = recorder != nullptr ? CV_ONE_STEP : CV_NORMAL;
    const long calls = task == CV_ONE_STEP ? 1'000'000 : 100;
    for (long call = 0; call < calls; ++call) {
      const int flag = CVode(mem_, t0 + s.time_limit, y_, &t, task);
      if (flag == CV_TOO_MUCH_WORK) continue;
      ensure(flag, "CVode");
      const double d = NV_Ith_S(y_, 0), v = NV_Ith_S(y_, 1);
      if (recorder != nullptr) (*recorder)(t, d, v);
      if (flag == CV_ROOT_RETURN) {
        std::array<int, kRoots> found{};
        ensure(CVodeGetRootInfo(mem_, found.data()), "CVodeGetRootInfo");
        for (int i = 0; i < s.n_roots; ++i)
          if (found[i] != 0) return {t, d, v, i};
      }
      if (flag == CV_TSTOP_RETURN) return {t, d, v, -1};
    }
    throw std::runtime_error("CVODE: no branch switch after 1e6 steps on one branch (tolerances too tight?)");
  }

 private:
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
    const auto* w = static_cast<const Workspace*>(user);
    const double d = NV_Ith_S(y, 0), v = NV_Ith_S(y, 1);
    NV_Ith_S(ydot, 0) = v;
    NV_Ith_S(ydot, 1) = w->segment_.acceleration(d, v);
    return 0;
  }
  static int roots(sunrealtype, N_Vector y, sunrealtype* g, void* user) {
    const auto* w = static_cast<const Workspace*>(user);
    const double d = NV_Ith_S(y, 0), v = NV_Ith_S(y, 1);
    for (int i = 0; i < kRoots; ++i) g[i] = i < w->segment_.n_roots ? w->segment_.roots[i].value(d, v) : 1.0;
    return 0;
  }

  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  Segment segment_{};
  double rtol_ = -1, atol_ = -1;
};

}  // namespace

Hit advance_cvode(const Segment& segment, double t0, double d0, double v0, bool restart, const CvodeSettings& settings,
                  Recorder* recorder) {
  thread_local Workspace workspace;
  return workspace.advance(segment, t0, d0, v0, restart, settings, recorder);
}

}  // namespace mesocontact::collision::detail
