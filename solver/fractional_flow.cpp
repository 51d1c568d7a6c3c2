#include "solver/fractional_flow.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace sbrm {

FractionalFlowCurve::FractionalFlowCurve(const FractionalFlow& flow, int bins)
    : bins_(bins), s_lo_(flow.s_lo), inv_width_(bins / (1 - flow.s_lo)), f_(bins + 1) {
  for (int k = 0; k <= bins_; ++k) f_[k] = flow.fw(k == bins_ ? 1.0 : s_lo_ + k / inv_width_);
}

FractionalFlowTable::FractionalFlowTable(const FractionalFlow& flow, int bins)
    : bins_(bins), s_lo_(flow.s_lo), width_((1 - flow.s_lo) / bins) {
  std::vector<double> slope(bins_);
  for (int k = 0; k < bins_; ++k)
    slope[k] = 1.02 * std::abs(flow.fw(s_lo_ + width_ * (k + 1)) - flow.fw(s_lo_ + width_ * k)) / width_;
  table_ = {slope};
  for (int l = 1; (1 << l) <= bins_; ++l) {
    const auto& prev = table_.back();
    std::vector<double> next(bins_ - (1 << l) + 1);
    for (size_t k = 0; k < next.size(); ++k) next[k] = std::max(prev[k], prev[k + (1 << (l - 1))]);
    table_.push_back(std::move(next));
  }
}

double FractionalFlowTable::max_slope(double a, double b) const {
  const int ka = std::clamp(static_cast<int>((a - s_lo_) / width_) - 1, 0, bins_ - 1);
  const int kb = std::clamp(static_cast<int>((b - s_lo_) / width_) + 1, 0, bins_ - 1);
  const int l = std::bit_width(static_cast<unsigned>(kb - ka + 1)) - 1;
  return std::max(table_[l][ka], table_[l][kb - (1 << l) + 1]);
}

}  // namespace sbrm
