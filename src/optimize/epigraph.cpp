// The lifted smooth problem in Ipopt's form (EpigraphProblem, include/vacts/optimize/design.hpp;
// docs/optimize.md): scaling of the design to [0, 1], bounds, objective -s, sparsity structure.
#include "vacts/optimize/design.hpp"

namespace vacts::optimize {

EpigraphProblem::EpigraphProblem(DesignModel& model) : model_(model) {
  const int nx = model.variable_count();
  lo_.resize(nx);
  span_.resize(nx);
  for (int k = 0; k < nx; ++k) {
    const DesignVariable& v = model.spec().variables[static_cast<std::size_t>(k)];
    lo_[k] = v.lower;
    span_[k] = v.upper - v.lower;
  }
}
int EpigraphProblem::n() const {
  return model_.variable_count() + 1 + model_.tension_variable_count();
}
int EpigraphProblem::m() const {
  return model_.lifted_constraint_count();
}
void EpigraphProblem::bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl,
                             Eigen::VectorXd& gu) const {
  const int nx = model_.variable_count();
  xl = Eigen::VectorXd::Zero(n());  // u >= 0, tau >= 0
  xu = Eigen::VectorXd::Constant(n(), model::kInf);
  xu.head(nx).setOnes();
  xl[nx] = -model::kInf;  // s free
  gl = Eigen::VectorXd::Constant(m(), -model::kInf);
  gu = Eigen::VectorXd::Zero(m());
}
void EpigraphProblem::jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const {
  // A row of configuration c depends on the design, s and that configuration's 2m tensions only.
  rows.clear();
  cols.clear();
  const int nx = model_.variable_count(), C = model_.config_count();
  const int R = model_.lifted_constraint_count() / C;
  const int tpc = model_.tension_variable_count() / C;
  for (int c = 0; c < C; ++c) {
    for (int r = 0; r < R; ++r) {
      for (int k = 0; k <= nx; ++k) {
        rows.push_back(c * R + r);
        cols.push_back(k);
      }
      for (int k = 0; k < tpc; ++k) {
        rows.push_back(c * R + r);
        cols.push_back(nx + 1 + c * tpc + k);
      }
    }
  }
}
Eigen::VectorXd EpigraphProblem::design(const Eigen::VectorXd& z) const {
  return lo_ + span_.cwiseProduct(z.head(lo_.size()));
}
Eigen::VectorXd EpigraphProblem::scaled(const Eigen::VectorXd& x, double s,
                                        const Eigen::VectorXd& tau) const {
  Eigen::VectorXd z(n());
  for (int k = 0; k < x.size(); ++k)
    z[k] = span_[k] > 0 ? (x[k] - lo_[k]) / span_[k] : 0.0;
  z[x.size()] = s;
  z.tail(tau.size()) = tau;
  return z;
}
bool EpigraphProblem::eval_f(const Eigen::VectorXd& z, double& f, Eigen::VectorXd* grad) {
  const int nx = model_.variable_count();
  f = -z[nx];  // maximise the margin s
  if (grad) {
    grad->setZero(z.size());
    (*grad)[nx] = -1.0;
  }
  return true;
}
bool EpigraphProblem::eval_g(const Eigen::VectorXd& z, Eigen::VectorXd& g, Eigen::MatrixXd* jac) {
  const int nx = model_.variable_count();
  x_ = design(z);
  tau_ = z.tail(model_.tension_variable_count());
  if (!model_.lifted_constraints(x_, z[nx], tau_, g, jac)) return false;
  if (jac) {  // chain rule through the scaling x = lo + span u
    for (int k = 0; k < nx; ++k)
      jac->col(k) *= span_[k];
  }
  return true;
}

}  // namespace vacts::optimize
