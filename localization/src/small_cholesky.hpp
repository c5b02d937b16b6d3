#pragma once
// Cholesky factor h = L L^T of a small symmetric matrix of run-time size (at most MaxN square,
// on the stack), written out: Eigen's LLT of a 15 x 15 matrix of run-time size spends ~10 k
// instructions in its block expressions, four times these loops, and its complete orthogonal
// decomposition of a 3 x 3 ~4 k. Private to the library: the window's normal equations and a
// trajectory's heading fit share it.

#include <Eigen/Core>
#include <cmath>

namespace v2vlp::detail {

template <int MaxN>
class SmallCholesky {
 public:
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>;
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxN, 1>;

  // Fails (ok() false) at a pivot that is not finite or not above min_pivot: h is then not
  // (numerically) positive definite; a caller that needs a margin passes a fraction of h's
  // largest diagonal entry. Only the lower triangle of h is read; factor()'s upper triangle is
  // zero.
  bool compute(const Mat& h, double min_pivot = 0.0) {
    const Eigen::Index n = h.rows();
    l_.setZero(n, n);
    ok_ = false;
    for (Eigen::Index j = 0; j < n; ++j) {
      double d = h(j, j);
      for (Eigen::Index k = 0; k < j; ++k) d -= l_(j, k) * l_(j, k);
      if (!(d > min_pivot) || !std::isfinite(d)) return false;
      const double ljj = std::sqrt(d), inv = 1.0 / ljj;
      l_(j, j) = ljj;
      for (Eigen::Index i = j + 1; i < n; ++i) {
        double v = h(i, j);
        for (Eigen::Index k = 0; k < j; ++k) v -= l_(i, k) * l_(j, k);
        l_(i, j) = v * inv;
      }
    }
    ok_ = true;
    return true;
  }
  bool ok() const { return ok_; }
  const Mat& factor() const { return l_; }
  // L^-1 b (forward substitution).
  Vec solve_lower(const Vec& b) const {
    const Eigen::Index n = l_.rows();
    Vec y(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      double v = b[i];
      for (Eigen::Index k = 0; k < i; ++k) v -= l_(i, k) * y[k];
      y[i] = v / l_(i, i);
    }
    return y;
  }
  // h^-1 b = L^-T L^-1 b.
  Vec solve(const Vec& b) const {
    Vec x = solve_lower(b);
    for (Eigen::Index i = l_.rows() - 1; i >= 0; --i) {
      double v = x[i];
      for (Eigen::Index k = i + 1; k < l_.rows(); ++k) v -= l_(k, i) * x[k];
      x[i] = v / l_(i, i);
    }
    return x;
  }
  // h^-1, column by column, symmetric to the last bit (a covariance).
  Mat inverse() const {
    const Eigen::Index n = l_.rows();
    Mat inv(n, n);
    for (Eigen::Index c = 0; c < n; ++c) inv.col(c) = solve(Vec::Unit(n, c));
    return 0.5 * (inv + inv.transpose());
  }

 private:
  Mat l_;
  bool ok_ = false;
};

}  // namespace v2vlp::detail
