// ceres_adapter.cc -- the only C++ in autobal: a ceres::Problem with one
// parameter block, bounds, an optional robust loss, Levenberg-Marquardt with
// a dense QR solver (a handful of parameters, a thousand residuals), and
// the covariance from the solution's Jacobian (covariance_of below).
#include "ceres_adapter.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <vector>

namespace {

class CallbackCost : public ceres::CostFunction {
 public:
  explicit CallbackCost(const fit_problem *p) : p_(p) {
    set_num_residuals(p->n_residuals);
    mutable_parameter_block_sizes()->push_back(p->n_params);
  }
  bool Evaluate(double const *const *parameters, double *residuals,
                double **jacobians) const override {
    double *jac = jacobians ? jacobians[0] : nullptr;
    return p_->residuals(p_->user, parameters[0], residuals, jac) == 0;
  }

 private:
  const fit_problem *p_;
};

ceres::LossFunction *make_loss(const fit_problem *p) {
  switch (p->loss) {
    case FIT_LOSS_HUBER: return new ceres::HuberLoss(p->loss_scale);
    case FIT_LOSS_CAUCHY: return new ceres::CauchyLoss(p->loss_scale);
    default: return nullptr;
  }
}

void copy_message(fit_outcome *out, const std::string &text) {
  std::snprintf(out->message, sizeof out->message, "%s", text.c_str());
}

// The evaluator's own reason for its last failure, after Ceres's message.
void append_failure(const fit_problem *p, fit_outcome *out) {
  const char *why = p->last_failure ? p->last_failure(p->user) : nullptr;
  if (!why || !*why) return;
  std::string text = out->message;
  while (!text.empty() && (text.back() == '.' || text.back() == ' ')) text.pop_back();
  copy_message(out, text + " (last failure: " + why + ")");
}

// Ceres reports some failures through glog (LOG(ERROR)) even with
// logging_type SILENT, and the library must not print: every failure reaches
// the caller through the outcome's message instead. glog's threshold is
// process-wide, so it is raised once, to FATAL only.
void silence_glog() {
  static std::once_flag once;
  std::call_once(once, [] { FLAGS_minloglevel = google::GLOG_FATAL; });
}

// The covariance (J^T J)^-1 of x at the solution, by a thin SVD of J with
// its columns scaled to unit norm. Not ceres::Covariance: its pseudo-inverse
// works on J^T J, where a singular value of J below 1e-7 of the largest is
// lost in rounding, and it reports no variance along such a direction. On an
// unbalance drifting in powers of t (eight coefficients beside the base's
// four parameters) three directions fell below that: coefficients that trade
// against each other by hundreds of g mm came out at +- 1 g mm. Here every
// direction J resolves is kept, however poorly determined; one it does not
// (below kUnresolved of the largest, or a parameter that moves nothing) is
// left out of the inverse, and each parameter with a share in it is marked
// unresolved: its variance is not known, not small.
constexpr double kUnresolved = 1e-12;

bool covariance_of(ceres::Problem &problem, int np, fit_outcome *out) {
  ceres::CRSMatrix crs;
  double cost = 0;
  if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs)) return false;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, np);
  for (int r = 0; r < crs.num_rows; r++)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; k++) J(r, crs.cols[k]) = crs.values[k];
  if (!J.allFinite()) return false;
  Eigen::VectorXd norm = J.colwise().norm();
  for (int j = 0; j < np; j++)
    if (!(norm(j) > 0)) norm(j) = 1;  // a column of zeros: its direction is unresolved below
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J * norm.cwiseInverse().asDiagonal(), Eigen::ComputeThinV);
  const Eigen::VectorXd &sv = svd.singularValues();
  const Eigen::MatrixXd &V = svd.matrixV();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(np, np);
  for (int i = 0; i < np; i++) {
    if (sv(i) > kUnresolved * sv(0)) {
      cov += V.col(i) * V.col(i).transpose() / (sv(i) * sv(i));
      continue;
    }
    for (int j = 0; j < np; j++)
      if (std::fabs(V(j, i)) > 1e-6) out->unresolved[j] = 1;
  }
  cov = norm.cwiseInverse().asDiagonal() * cov * norm.cwiseInverse().asDiagonal();
  for (int i = 0; i < np; i++)
    for (int j = 0; j < np; j++) out->covariance[i * np + j] = cov(i, j);
  return true;
}

}  // namespace

extern "C" int fit_ceres_solve(const fit_problem *p, double *x, fit_outcome *out) {
  std::memset(out, 0, sizeof *out);
  if (p->n_params < 1 || p->n_params > FIT_MAX_PARAMS || p->n_residuals < p->n_params) {
    std::snprintf(out->message, sizeof out->message,
                  "fit needs 1..%d parameters and at least as many residuals (%d, %d)",
                  FIT_MAX_PARAMS, p->n_params, p->n_residuals);
    return -1;
  }
  silence_glog();
  try {
    ceres::Problem::Options problem_options;
    ceres::Problem problem(problem_options);
    problem.AddResidualBlock(new CallbackCost(p), make_loss(p), x);
    for (int i = 0; i < p->n_params; i++) {
      problem.SetParameterLowerBound(x, i, p->lower[i]);
      problem.SetParameterUpperBound(x, i, p->upper[i]);
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.max_num_iterations = p->max_iterations > 0 ? p->max_iterations : 50;
    options.function_tolerance = p->function_tolerance > 0 ? p->function_tolerance : 1e-8;
    options.parameter_tolerance = p->parameter_tolerance > 0 ? p->parameter_tolerance : 1e-8;
    options.gradient_tolerance = p->gradient_tolerance > 0 ? p->gradient_tolerance : 1e-10;
    options.num_threads = 1;  // parallelism lives a level up, across starts
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out->cost_initial = summary.initial_cost;
    out->cost_final = summary.final_cost;
    out->iterations = static_cast<int>(summary.iterations.size()) - 1;
    out->converged = summary.termination_type == ceres::CONVERGENCE;
    copy_message(out, summary.message);
    if (summary.termination_type == ceres::FAILURE) {
      append_failure(p, out);
      return -1;
    }

    if (!p->want_covariance) return 0;
    out->covariance_ok = covariance_of(problem, p->n_params, out);
    return 0;
  } catch (const std::exception &e) {
    std::snprintf(out->message, sizeof out->message, "Ceres: %s", e.what());
  } catch (...) {
    std::snprintf(out->message, sizeof out->message, "Ceres: unknown exception");
  }
  return -1;
}
