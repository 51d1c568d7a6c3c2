#include "core/nurbs_fit.hpp"

#include <Eigen/Dense>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <Eigen/SparseQR>
#include <cmath>

#include "core/error.hpp"

namespace sbrm {

bool parse_parametrisation(std::string_view text, Parametrisation& out) {
  if (text == "uniform")
    out = Parametrisation::Uniform;
  else if (text == "chord_length")
    out = Parametrisation::ChordLength;
  else if (text == "centripetal")
    out = Parametrisation::Centripetal;
  else
    return false;
  return true;
}

std::vector<double> fit_parameters(const std::vector<Vec3>& q, Parametrisation kind) {
  const size_t m = q.size();
  SBRM_REQUIRE(m >= 2, "fitting needs at least 2 points, got " << m);
  std::vector<double> t(m, 0.0);
  if (kind == Parametrisation::Uniform) {
    for (size_t k = 0; k < m; ++k) t[k] = static_cast<double>(k) / (m - 1);
    return t;
  }
  double total = 0;
  std::vector<double> d(m, 0.0);
  for (size_t k = 1; k < m; ++k) {
    const double c = distance(q[k], q[k - 1]);
    SBRM_REQUIRE(c > 0,
                 "fit points " << k - 1 << " and " << k << " coincide; consecutive points must differ");
    d[k] = kind == Parametrisation::Centripetal ? std::sqrt(c) : c;
    total += d[k];
  }
  for (size_t k = 1; k + 1 < m; ++k) t[k] = t[k - 1] + d[k] / total;
  t[m - 1] = 1.0;
  return t;
}

namespace {

// Knots by averaging (eq. 9.8) for interpolation through m = n+1 points.
std::vector<double> averaged_knots(const std::vector<double>& t, int p) {
  const int n = static_cast<int>(t.size()) - 1;
  std::vector<double> U(n + p + 2, 0.0);
  for (int i = 0; i <= p; ++i) U[n + 1 + i] = 1.0;
  for (int j = 1; j <= n - p; ++j) {
    double s = 0;
    for (int i = j; i <= j + p - 1; ++i) s += t[i];
    U[j + p] = s / p;
  }
  return U;
}

// The degree+1 non-zero basis function values of a knot vector at u, as (column, value) triplets
// of row `r` (columns shifted by `shift`, those outside [0, ncols) dropped).
void basis_triplets(const NurbsCurve& shape, double u, int r, int shift, int ncols,
                    std::vector<Eigen::Triplet<double>>& out, double* N_all = nullptr) {
  const int span = shape.find_span(u);
  double N[NurbsCurve::kMaxDegree + 1];
  shape.basis_functions(span, u, N);
  for (int j = 0; j <= shape.degree(); ++j) {
    const int col = span - shape.degree() + j;
    if (N_all) N_all[j] = N[j];
    const int c = col - shift;
    if (c >= 0 && c < ncols && N[j] != 0) out.emplace_back(r, c, N[j]);
  }
}

}  // namespace

NurbsCurve interpolate_curve(const std::vector<Vec3>& q, int p, Parametrisation kind) {
  SBRM_REQUIRE(q.size() >= 2, "interpolation needs at least 2 points, got " << q.size());
  return interpolate_curve(q, p, fit_parameters(q, kind));
}

NurbsCurve interpolate_curve(const std::vector<Vec3>& q, int p, const std::vector<double>& t) {
  const int m = static_cast<int>(q.size());
  SBRM_REQUIRE(p >= 1 && p <= NurbsCurve::kMaxDegree,
               "fit degree " << p << " not in 1.." << NurbsCurve::kMaxDegree);
  SBRM_REQUIRE(m >= p + 1,
               "interpolation of degree " << p << " needs at least " << p + 1 << " points, got " << m);
  SBRM_REQUIRE(t.size() == q.size() && t.front() == 0 && t.back() == 1,
               "interpolation parameters: one per point, from 0 to 1");
  for (size_t i = 1; i < t.size(); ++i)
    SBRM_REQUIRE(t[i] > t[i - 1], "interpolation parameters must increase, at " << i);
  std::vector<double> U = averaged_knots(t, p);
  // A curve with the right knots (control points are placeholders) gives the basis functions.
  const NurbsCurve shape(p, std::vector<Vec3>(m), {}, U);
  // The collocation matrix is banded (degree + 1 non-zeros a row): a sparse LU solves it in
  // linear time and memory, so a fit through 100k picks costs what its size says (a dense m x m
  // matrix of 100k points would be 80 GB).
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(m) * (p + 1));
  Eigen::MatrixXd B(m, 3);
  for (int k = 0; k < m; ++k) {
    basis_triplets(shape, t[k], k, 0, m, trip);
    B.row(k) << q[k].x, q[k].y, q[k].z;
  }
  Eigen::SparseMatrix<double> A(m, m);
  A.setFromTriplets(trip.begin(), trip.end());
  A.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(A);
  SBRM_CHECK(lu.info() == Eigen::Success, "interpolation: the collocation matrix is singular");
  const Eigen::MatrixXd P = lu.solve(B);
  std::vector<Vec3> ctrl(m);
  for (int i = 0; i < m; ++i) ctrl[i] = {P(i, 0), P(i, 1), P(i, 2)};
  ctrl.front() = q.front();  // exactly, not up to the solver's rounding
  ctrl.back() = q.back();
  return NurbsCurve(p, std::move(ctrl), {}, std::move(U));
}

NurbsCurve approximate_curve(const std::vector<Vec3>& q, int p, int num_ctrl, Parametrisation kind) {
  const int npts = static_cast<int>(q.size());
  SBRM_REQUIRE(p >= 1 && p <= NurbsCurve::kMaxDegree,
               "fit degree " << p << " not in 1.." << NurbsCurve::kMaxDegree);
  SBRM_REQUIRE(num_ctrl >= p + 1, "least-squares fit of degree " << p << " needs at least " << p + 1
                                                                 << " control points, got " << num_ctrl);
  SBRM_REQUIRE(num_ctrl <= npts, "least-squares fit with "
                                     << num_ctrl << " control points needs at least as many points, got "
                                     << npts);
  if (num_ctrl == npts) return interpolate_curve(q, p, kind);
  const std::vector<double> t = fit_parameters(q, kind);
  const int m = npts - 1, n = num_ctrl - 1;
  // Knots, eq. (9.68)-(9.69): every knot span holds at least one parameter.
  std::vector<double> U(n + p + 2, 0.0);
  for (int i = 0; i <= p; ++i) U[n + 1 + i] = 1.0;
  const double d = static_cast<double>(m + 1) / (n - p + 1);
  for (int j = 1; j <= n - p; ++j) {
    const int i = static_cast<int>(j * d);
    const double alpha = j * d - i;
    U[p + j] = (1 - alpha) * t[i - 1] + alpha * t[i];
  }
  const NurbsCurve shape(p, std::vector<Vec3>(num_ctrl), {}, U);
  // Unknowns: interior control points P1..P(n-1); P0 = Q0, Pn = Qm.
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(m) * (p + 1));
  Eigen::MatrixXd R(m - 1, 3);
  const Eigen::RowVector3d q0(q.front().x, q.front().y, q.front().z);
  const Eigen::RowVector3d qm(q.back().x, q.back().y, q.back().z);
  for (int k = 1; k < m; ++k) {
    double N[NurbsCurve::kMaxDegree + 1];
    basis_triplets(shape, t[k], k - 1, 1, n - 1, trip, N);
    const int first = shape.find_span(t[k]) - p;  // the column of N[0]
    const double n0 = first == 0 ? N[0] : 0.0, nn = first + p == n ? N[p] : 0.0;
    R.row(k - 1) = Eigen::RowVector3d(q[k].x, q[k].y, q[k].z) - n0 * q0 - nn * qm;
  }
  std::vector<Vec3> ctrl(num_ctrl);
  ctrl.front() = q.front();
  ctrl.back() = q.back();
  if (n - 1 > 0) {
    // Banded too: a sparse QR (least squares) in time and memory linear in the points.
    Eigen::SparseMatrix<double> A(m - 1, n - 1);
    A.setFromTriplets(trip.begin(), trip.end());
    A.makeCompressed();
    Eigen::SparseQR<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> qr;
    qr.compute(A);
    SBRM_CHECK(qr.info() == Eigen::Success, "least-squares fit: the basis matrix has no full rank");
    const Eigen::MatrixXd P = qr.solve(R);
    for (int i = 1; i < n; ++i) ctrl[i] = {P(i - 1, 0), P(i - 1, 1), P(i - 1, 2)};
  }
  return NurbsCurve(p, std::move(ctrl), {}, std::move(U));
}

}  // namespace sbrm
