#include "cvode_simbody.hpp"

#include <stdexcept>

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace holdfast::detail {

struct CvodeSimbodyIntegrator::Impl {
  const SimTK::MultibodySystem& system;
  SimTK::State state;
  IntegratorSettings settings;
  int nq = 0;
  int nu = 0;
  SUNContext context = nullptr;
  void* cvode = nullptr;
  N_Vector y = nullptr;
  N_Vector atol = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  long rhs_calls = 0;
  long projections = 0;
  double t = 0.0;
  std::string message;

  Impl(const SimTK::MultibodySystem& sys, const SimTK::State& initial, const IntegratorSettings& s)
      : system(sys), state(initial), settings(s) {}

  ~Impl() {
    if (cvode != nullptr) CVodeFree(&cvode);
    if (solver != nullptr) SUNLinSolFree(solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (atol != nullptr) N_VDestroy(atol);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  void copy_into_state(double time, N_Vector v) {
    const double* data = N_VGetArrayPointer(v);
    state.setTime(time);
    SimTK::Vector& q = state.updQ();
    for (int i = 0; i < nq; ++i) q[i] = data[i];
    SimTK::Vector& u = state.updU();
    for (int i = 0; i < nu; ++i) u[i] = data[nq + i];
  }

  void copy_from_state(N_Vector v) const {
    double* data = N_VGetArrayPointer(v);
    const SimTK::Vector& q = state.getQ();
    for (int i = 0; i < nq; ++i) data[i] = q[i];
    const SimTK::Vector& u = state.getU();
    for (int i = 0; i < nu; ++i) data[nq + i] = u[i];
  }

  // CVODE callbacks: C functions, so no exception may leave them; a Simbody exception becomes
  // an unrecoverable failure whose text is kept for the result.
  static int rhs(realtype time, N_Vector yv, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->copy_into_state(time, yv);
      self->system.realize(self->state, SimTK::Stage::Acceleration);
      double* out = N_VGetArrayPointer(ydot);
      const SimTK::Vector& qdot = self->state.getQDot();
      for (int i = 0; i < self->nq; ++i) out[i] = qdot[i];
      const SimTK::Vector& udot = self->state.getUDot();
      for (int i = 0; i < self->nu; ++i) out[self->nq + i] = udot[i];
      ++self->rhs_calls;
      return 0;
    } catch (const std::exception& e) {
      self->message = std::string("right-hand side: ") + e.what();
      return -1;
    }
  }

  // Trap 8: project with Simbody's own accuracy; CVODE's epsProj would make project() a no-op.
  static int project(realtype time, N_Vector ycur, N_Vector corr, realtype /*eps_proj*/,
                     N_Vector /*err*/, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->copy_into_state(time, ycur);
      self->system.realize(self->state, SimTK::Stage::Time);
      self->system.project(self->state, self->settings.projection_accuracy);
      self->copy_from_state(corr);
      N_VLinearSum(1.0, corr, -1.0, ycur, corr);  // corr = projected - current
      ++self->projections;
      return 0;
    } catch (const std::exception& e) {
      self->message = std::string("projection: ") + e.what();
      return -1;
    }
  }

  static void error_handler(int /*code*/, const char* module, const char* function, char* msg,
                            void* user) {
    auto* self = static_cast<Impl*>(user);
    self->message = std::string(module) + "::" + function + ": " + msg;
  }
};

namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE setup failed in ") + what);
}
}  // namespace

CvodeSimbodyIntegrator::CvodeSimbodyIntegrator(const SimTK::MultibodySystem& system,
                                               const SimTK::State& initial,
                                               const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>(system, initial, settings)) {
  Impl& m = *impl_;
  if (m.state.getNZ() != 0) {
    throw std::invalid_argument("CvodeSimbodyIntegrator: auxiliary z states are not supported, got " +
                                std::to_string(m.state.getNZ()));
  }
  m.nq = m.state.getNQ();
  m.nu = m.state.getNU();
  const sunindextype n = m.nq + m.nu;
  m.t = m.state.getTime();
  check(SUNContext_Create(nullptr, &m.context), "SUNContext_Create");
  m.y = N_VNew_Serial(n, m.context);
  m.atol = N_VNew_Serial(n, m.context);
  if (m.y == nullptr || m.atol == nullptr) throw std::runtime_error("CVODE: N_VNew_Serial failed");
  system.realize(m.state, SimTK::Stage::Time);
  system.project(m.state, settings.projection_accuracy);
  m.copy_from_state(m.y);
  double* a = N_VGetArrayPointer(m.atol);
  for (int i = 0; i < m.nq; ++i) a[i] = settings.absolute_tolerance_q;
  for (int i = 0; i < m.nu; ++i) a[m.nq + i] = settings.absolute_tolerance_u;

  m.cvode = CVodeCreate(CV_BDF, m.context);
  if (m.cvode == nullptr) throw std::runtime_error("CVodeCreate failed");
  check(CVodeSetErrHandlerFn(m.cvode, &Impl::error_handler, &m), "CVodeSetErrHandlerFn");
  check(CVodeInit(m.cvode, &Impl::rhs, m.t, m.y), "CVodeInit");
  check(CVodeSVtolerances(m.cvode, settings.relative_tolerance, m.atol), "CVodeSVtolerances");
  check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
  m.matrix = SUNDenseMatrix(n, n, m.context);
  m.solver = SUNLinSol_Dense(m.y, m.matrix, m.context);
  if (m.matrix == nullptr || m.solver == nullptr) throw std::runtime_error("CVODE: dense solver");
  // Newton iteration is CVODE's default nonlinear solver; the Jacobian is difference quotients.
  check(CVodeSetLinearSolver(m.cvode, m.solver, m.matrix), "CVodeSetLinearSolver");
  check(CVodeSetMaxStep(m.cvode, settings.max_step_s), "CVodeSetMaxStep");
  check(CVodeSetMaxNumSteps(m.cvode, settings.max_steps), "CVodeSetMaxNumSteps");
  check(CVodeSetProjFn(m.cvode, &Impl::project), "CVodeSetProjFn");
  check(CVodeSetProjErrEst(m.cvode, SUNFALSE), "CVodeSetProjErrEst");
  system.realize(m.state, SimTK::Stage::Velocity);
}

CvodeSimbodyIntegrator::~CvodeSimbodyIntegrator() = default;

bool CvodeSimbodyIntegrator::advance_to(double t_out) {
  Impl& m = *impl_;
  if (t_out <= m.t) return true;
  realtype t_reached = m.t;
  const int flag = CVode(m.cvode, t_out, m.y, &t_reached, CV_NORMAL);
  m.t = t_reached;
  m.copy_into_state(m.t, m.y);
  m.system.realize(m.state, SimTK::Stage::Velocity);
  if (flag < 0) {
    if (m.message.empty()) m.message = "CVode returned " + std::to_string(flag);
    m.message += " (t = " + std::to_string(m.t) + " s)";
    return false;
  }
  return true;
}

const SimTK::State& CvodeSimbodyIntegrator::state() const { return impl_->state; }
const std::string& CvodeSimbodyIntegrator::message() const { return impl_->message; }

SimulationCounts CvodeSimbodyIntegrator::counts() const {
  SimulationCounts c;
  c.rhs_evaluations = impl_->rhs_calls;
  c.projections = impl_->projections;
  long steps = 0;
  long jacs = 0;
  CVodeGetNumSteps(impl_->cvode, &steps);
  CVodeGetNumJacEvals(impl_->cvode, &jacs);
  c.steps = steps;
  c.jacobian_evaluations = jacs;
  return c;
}

}  // namespace holdfast::detail
