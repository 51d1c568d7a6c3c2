#include "core/nurbs_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"

namespace sbrm {

GaussLegendre::GaussLegendre(int n) : x(n), w(n) {
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1;
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

std::vector<double> NurbsCurve::clamped_uniform_knots(int degree, int num_control_points) {
  SBRM_REQUIRE(degree >= 1 && num_control_points >= degree + 1,
               "clamped knots need degree >= 1 and at least degree+1 control points (degree "
                   << degree << ", " << num_control_points << " control points)");
  const int m = num_control_points + degree + 1;
  std::vector<double> k(m);
  const int interior = num_control_points - degree - 1;
  for (int i = 0; i <= degree; ++i) {
    k[i] = 0;
    k[m - 1 - i] = 1;
  }
  for (int j = 1; j <= interior; ++j) k[degree + j] = static_cast<double>(j) / (interior + 1);
  return k;
}

NurbsCurve::NurbsCurve(int degree, std::vector<Vec3> control_points, std::vector<double> weights,
                       std::vector<double> knots)
    : p_(degree), ctrl_(std::move(control_points)), w_(std::move(weights)), knots_(std::move(knots)) {
  const int n = static_cast<int>(ctrl_.size());
  SBRM_REQUIRE(p_ >= 1 && p_ <= kMaxDegree,
               "degree " << p_ << " is not supported (expected 1.." << kMaxDegree << ")");
  SBRM_REQUIRE(n >= p_ + 1, "degree " << p_ << " needs at least " << p_ + 1 << " control points, got " << n);
  for (const Vec3& c : ctrl_) SBRM_REQUIRE(is_finite(c), "control point is not finite");
  if (w_.empty()) w_.assign(n, 1.0);
  SBRM_REQUIRE(static_cast<int>(w_.size()) == n, w_.size()
                                                     << " weights given for " << n << " control points");
  rational_ = false;
  for (double w : w_) {
    SBRM_REQUIRE(std::isfinite(w) && w > 0, "weight " << w << " is not positive");
    if (w != 1.0) rational_ = true;
  }
  if (knots_.empty()) knots_ = clamped_uniform_knots(p_, n);
  SBRM_REQUIRE(static_cast<int>(knots_.size()) == n + p_ + 1,
               "knot vector has " << knots_.size() << " values, expected " << n + p_ + 1);
  for (size_t i = 1; i < knots_.size(); ++i)
    SBRM_REQUIRE(std::isfinite(knots_[i]) && knots_[i] >= knots_[i - 1],
                 "knot vector decreases at position " << i);
  for (int i = 1; i <= p_; ++i)
    SBRM_REQUIRE(knots_[i] == knots_[0] && knots_[knots_.size() - 1 - i] == knots_.back(),
                 "knot vector is not clamped (first and last " << p_ + 1 << " knots must be equal)");
  SBRM_REQUIRE(u_max() > u_min(), "knot vector spans an empty parameter range");

  hw_.resize(n);
  for (int i = 0; i < n; ++i) hw_[i] = {w_[i] * ctrl_[i].x, w_[i] * ctrl_[i].y, w_[i] * ctrl_[i].z, w_[i]};

  for (int i = p_; i < n; ++i)
    if (knots_[i + 1] > knots_[i]) span_start_.push_back(i);
  cum_length_.assign(span_start_.size() + 1, 0.0);
  // A curve whose control points all coincide is that point (length 0 exactly): the placeholder
  // curves the fits build for their basis functions cost nothing.
  const bool constant =
      std::all_of(ctrl_.begin(), ctrl_.end(), [&](const Vec3& q) { return q == ctrl_.front(); });
  for (size_t s = 0; s < span_start_.size() && !constant; ++s) {
    const int i = span_start_[s];
    cum_length_[s + 1] = cum_length_[s] + span_length(static_cast<int>(s), knots_[i], knots_[i + 1]);
  }
  total_length_ = cum_length_.back();
}

int NurbsCurve::find_span(double u) const {
  const int n = num_control_points() - 1;
  if (u >= knots_[n + 1]) {
    // last non-empty span
    return span_start_.back();
  }
  if (u <= knots_[p_]) return p_;
  auto it = std::upper_bound(knots_.begin() + p_, knots_.begin() + n + 2, u);
  return static_cast<int>(it - knots_.begin()) - 1;
}

void NurbsCurve::basis_functions(int span, double u, double* N) const {
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  N[0] = 1.0;
  for (int j = 1; j <= p_; ++j) {
    left[j] = u - knots_[span + 1 - j];
    right[j] = knots_[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = N[r] / (right[r + 1] + left[j - r]);
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
}

void NurbsCurve::basis_derivatives(int span, double u, int nder,
                                   std::array<std::array<double, kMaxDegree + 1>, 3>& ders) const {
  SBRM_CHECK(nder >= 0 && nder <= 2, "derivative order " << nder << " not in [0, 2]");
  const int p = p_;
  double ndu[kMaxDegree + 1][kMaxDegree + 1];
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots_[span + 1 - j];
    right[j] = knots_[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int k = 0; k <= 2; ++k) ders[k].fill(0.0);
  for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
  const int n = std::min(nder, p);
  double a[2][kMaxDegree + 1];
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= n; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  double f = p;
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j <= p; ++j) ders[k][j] *= f;
    f *= (p - k);
  }
}

Vec3 NurbsCurve::point(double u) const {
  u = std::clamp(u, u_min(), u_max());
  const int span = find_span(u);
  double N[kMaxDegree + 1];
  basis_functions(span, u, N);
  double x = 0, y = 0, z = 0, w = 0;
  const std::array<double, 4>* P = hw_.data() + (span - p_);
  for (int j = 0; j <= p_; ++j) {
    x += N[j] * P[j][0];
    y += N[j] * P[j][1];
    z += N[j] * P[j][2];
    w += N[j] * P[j][3];
  }
  const double iw = 1.0 / w;
  return {x * iw, y * iw, z * iw};
}

std::array<Vec3, 3> NurbsCurve::derivatives(double u) const {
  u = std::clamp(u, u_min(), u_max());
  const int span = find_span(u);
  std::array<std::array<double, kMaxDegree + 1>, 3> ders;
  basis_derivatives(span, u, 2, ders);
  // Homogeneous derivatives A^(k) and w^(k), then the quotient rule (A4.2).
  Vec3 A[3];
  double w[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j <= p_; ++j) {
      const auto& P = hw_[span - p_ + j];
      A[k] += ders[k][j] * Vec3{P[0], P[1], P[2]};
      w[k] += ders[k][j] * P[3];
    }
  }
  const Vec3 C0 = A[0] / w[0];
  const Vec3 C1 = (A[1] - w[1] * C0) / w[0];
  const Vec3 C2 = (A[2] - 2 * w[1] * C1 - w[2] * C0) / w[0];
  return {C0, C1, C2};
}

// |C'(u)| from the first derivatives alone (the arc length integrates it: less work than
// derivatives(), bit for bit the same value).
double NurbsCurve::speed(double u) const {
  u = std::clamp(u, u_min(), u_max());
  const int span = find_span(u);
  std::array<std::array<double, kMaxDegree + 1>, 3> ders;
  basis_derivatives(span, u, 1, ders);
  Vec3 A0, A1;
  double w0 = 0, w1 = 0;
  for (int j = 0; j <= p_; ++j) {
    const auto& P = hw_[span - p_ + j];
    A0 += ders[0][j] * Vec3{P[0], P[1], P[2]};
    A1 += ders[1][j] * Vec3{P[0], P[1], P[2]};
    w0 += ders[0][j] * P[3];
    w1 += ders[1][j] * P[3];
  }
  const Vec3 C0 = A0 / w0;  // the same operations as derivatives(), so the same bits
  return norm((A1 - w1 * C0) / w0);
}

// Adaptive Gauss-Legendre on [u0, u1] inside one span: accept when one 10-point rule and the sum
// over both halves agree to 1e-14 of the span's length (the integrand is smooth inside a span, so
// this converges in a few levels; rounding noise is ~1e-16, and the depth is capped at 16).
double NurbsCurve::span_length(int /*s*/, double u0, double u1) const {
  static const GaussLegendre gl(10);
  auto rule = [&](double a, double b) {
    const double h = 0.5 * (b - a), c = 0.5 * (a + b);
    double sum = 0;
    for (size_t i = 0; i < gl.x.size(); ++i) sum += gl.w[i] * speed(c + h * gl.x[i]);
    return sum * h;
  };
  struct Frame {
    double a, b, whole;
    int depth;
  };
  double total = 0;
  const double whole = rule(u0, u1);
  // Coordinates so large that the speed overflows (a control point at 1e166 m: the model is
  // rejected later, its curve leaves the box) give an infinite length. Without this, inf - inf
  // never met the tolerance and every span was split to the depth cap: 2^16 rules, seconds per
  // model (found by the model-parser fuzzer,
  // test/fuzz/regressions/model_parser/issue_7_slow_huge_coordinate).
  if (!std::isfinite(whole)) return whole;
  const double tol = 1e-14 * std::abs(whole);
  std::vector<Frame> stack{{u0, u1, whole, 0}};
  while (!stack.empty()) {
    const Frame f = stack.back();
    stack.pop_back();
    const double m = 0.5 * (f.a + f.b);
    const double l = rule(f.a, m), r = rule(m, f.b);
    if (std::abs(l + r - f.whole) <= tol || f.depth >= 16) {
      total += l + r;
    } else {
      stack.push_back({f.a, m, l, f.depth + 1});
      stack.push_back({m, f.b, r, f.depth + 1});
    }
  }
  return total;
}

double NurbsCurve::arc_length(double u0, double u1) const {
  u0 = std::clamp(u0, u_min(), u_max());
  u1 = std::clamp(u1, u_min(), u_max());
  if (u1 < u0) std::swap(u0, u1);
  double total = 0;
  for (int s = 0; s < num_spans(); ++s) {
    const double a = knots_[span_start_[s]], b = knots_[span_start_[s] + 1];
    const double lo = std::max(a, u0), hi = std::min(b, u1);
    if (hi <= lo) continue;
    total += (lo == a && hi == b) ? cum_length_[s + 1] - cum_length_[s] : span_length(s, lo, hi);
  }
  return total;
}

double NurbsCurve::param_at_length(double s) const {
  if (s <= 0) return u_min();
  if (s >= total_length_) return u_max();
  const int sp =
      static_cast<int>(std::upper_bound(cum_length_.begin(), cum_length_.end(), s) - cum_length_.begin()) - 1;
  const int span = std::clamp(sp, 0, num_spans() - 1);
  double lo = knots_[span_start_[span]], hi = knots_[span_start_[span] + 1];
  const double target = s - cum_length_[span];
  const double a = lo;
  double u = lo + (hi - lo) * target / std::max(cum_length_[span + 1] - cum_length_[span], 1e-300);
  for (int it = 0; it < 100; ++it) {
    const double g = span_length(span, a, u) - target;
    if (g > 0)
      hi = u;
    else
      lo = u;
    const double sp_u = speed(u);
    double next = sp_u > 0 ? u - g / sp_u : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(u)))
      return next;
    u = next;
  }
  return u;
}

std::vector<double> NurbsCurve::params_by_count(int n) const {
  SBRM_REQUIRE(n >= 2, "a curve needs at least 2 sample points, asked for " << n);
  std::vector<double> u(n);
  u.front() = u_min();
  u.back() = u_max();
  for (int i = 1; i + 1 < n; ++i) {
    if (total_length_ > 0)
      u[i] = param_at_length(total_length_ * i / (n - 1));
    else
      u[i] = u_min() + (u_max() - u_min()) * i / (n - 1);
  }
  return u;
}

std::vector<double> NurbsCurve::params_by_length(double h) const {
  SBRM_REQUIRE(h > 0 && std::isfinite(h), "target sample length must be positive, got " << h);
  const double segs = std::ceil(total_length_ / h * (1 - 1e-12));
  return params_by_count(static_cast<int>(std::max(1.0, segs)) + 1);
}

CurveProjection NurbsCurve::closest_point(const Vec3& p) const {
  // Seed: the best of 16 samples per span (span ends included); the bracket is the two
  // neighbouring samples, which may lie in the neighbouring spans.
  constexpr int kSamples = 16;
  std::vector<double> us{u_min()};
  for (int s = 0; s < num_spans(); ++s) {
    const double a = knots_[span_start_[s]], b = knots_[span_start_[s] + 1];
    for (int k = 1; k <= kSamples; ++k) us.push_back(k == kSamples ? b : a + (b - a) * k / kSamples);
  }
  size_t best = 0;
  double best_d = distance(point(us[0]), p);
  for (size_t i = 1; i < us.size(); ++i)
    if (const double d = distance(point(us[i]), p); d < best_d) {
      best_d = d;
      best = i;
    }
  const double best_u = us[best];
  const double best_lo = us[best > 0 ? best - 1 : 0];
  const double best_hi = us[std::min(best + 1, us.size() - 1)];
  // Newton on f(u) = C'(u) . (C(u) - p), safeguarded by bisection inside [lo, hi].
  double lo = std::max(u_min(), best_lo), hi = std::min(u_max(), best_hi), u = best_u;
  for (int it = 0; it < 60; ++it) {
    const auto d = derivatives(u);
    const Vec3 r = d[0] - p;
    const double f = dot(d[1], r);
    const double df = dot(d[2], r) + dot(d[1], d[1]);
    if (f > 0)
      hi = u;
    else
      lo = u;
    double next = df > 0 ? u - f / df : 0.5 * (lo + hi);
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) <= 1e-15 * std::max(1.0, std::abs(u_max() - u_min()))) {
      u = next;
      break;
    }
    u = next;
  }
  CurveProjection out{u, point(u), 0};
  out.distance = distance(out.point, p);
  if (best_d < out.distance) out = {best_u, point(best_u), best_d};
  return out;
}

NurbsCurve NurbsCurve::reversed() const {
  std::vector<Vec3> c(ctrl_.rbegin(), ctrl_.rend());
  std::vector<double> w(w_.rbegin(), w_.rend());
  std::vector<double> k(knots_.size());
  const double a = knots_.front(), b = knots_.back();
  for (size_t i = 0; i < knots_.size(); ++i) k[i] = a + b - knots_[knots_.size() - 1 - i];
  return NurbsCurve(p_, std::move(c), std::move(w), std::move(k));
}

}  // namespace sbrm

namespace sbrm {

std::pair<NurbsCurve, NurbsCurve> NurbsCurve::split(double u) const {
  SBRM_REQUIRE(u > u_min() && u < u_max(), "a curve is split inside its parameter range ("
                                               << u_min() << ", " << u_max() << "), not at " << u);
  std::vector<std::array<double, 4>> pw = hw_;
  std::vector<double> knots = knots_;
  const int mult = static_cast<int>(std::count(knots.begin(), knots.end(), u));
  for (int r = mult; r < p_; ++r) {  // insert u once (Boehm), until it has multiplicity p
    const int k = static_cast<int>(std::upper_bound(knots.begin(), knots.end(), u) - knots.begin()) - 1;
    std::vector<std::array<double, 4>> q(pw.size() + 1);
    for (int i = 0; i <= k - p_; ++i) q[i] = pw[i];
    for (int i = k - p_ + 1; i <= k; ++i) {
      const double a = (u - knots[i]) / (knots[i + p_] - knots[i]);
      for (int c = 0; c < 4; ++c) q[i][c] = a * pw[i][c] + (1 - a) * pw[i - 1][c];
    }
    for (size_t i = k + 1; i < q.size(); ++i) q[i] = pw[i - 1];
    knots.insert(knots.begin() + k + 1, u);
    pw = std::move(q);
  }
  // u now has multiplicity p, at positions f .. f+p-1; the curve passes through control point f-1.
  const int f = static_cast<int>(std::lower_bound(knots.begin(), knots.end(), u) - knots.begin());
  auto piece = [&](int from, int to, std::vector<double> kn) {
    std::vector<Vec3> ctrl;
    std::vector<double> w;
    for (int i = from; i < to; ++i) {
      w.push_back(pw[i][3]);
      ctrl.push_back({pw[i][0] / pw[i][3], pw[i][1] / pw[i][3], pw[i][2] / pw[i][3]});
    }
    if (!rational_) w.clear();
    return NurbsCurve(p_, std::move(ctrl), std::move(w), std::move(kn));
  };
  std::vector<double> left(knots.begin(), knots.begin() + f), right(p_ + 1, u);
  left.insert(left.end(), p_ + 1, u);
  right.insert(right.end(), knots.begin() + f + p_, knots.end());
  std::pair<NurbsCurve, NurbsCurve> halves{piece(0, f, std::move(left)),
                                           piece(f - 1, static_cast<int>(pw.size()), std::move(right))};
  return halves;
}

}  // namespace sbrm
