// A normal-like bump with compact support and a cheap CDF: the quadratic B-spline density, the
// density of the sum of three uniforms, scaled to a given mean and standard deviation. With knot
// spacing h = 2 sigma (each uniform has variance h^2 / 12, three of them 1/4 h^2 = sigma^2) its
// support is mean +- 3 sigma, and in u = (t - mean) / h + 3/2 in [0, 3] its CDF is piecewise
// cubic:
//     F(u) = u^3 / 6                          on [0, 1],
//     F(u) = (-2u^3 + 9u^2 - 9u + 3) / 6      on [1, 2],
//     F(u) = 1 - (3 - u)^3 / 6                on [2, 3].
// The ellipsoidal connection's cluster choice models a cluster's area over path length with it
// (ellipsoidal_connection_clusters.cpp): one evaluation is a few multiplications, where the
// normal CDF's erfc and its exp took a third of a pass on a 10^6-triangle mesh.
#pragma once

namespace ellipsis {

class BSplineBump {
 public:
  // sigma = 0: a step at mean.
  BSplineBump(double mean, double sigma)
      : m_start(mean - 3.0 * sigma), m_inv_h(sigma > 0.0 ? 0.5 / sigma : 0.0), m_mean(mean) {}

  double cdf(double t) const {
    if (!(m_inv_h > 0.0)) return t >= m_mean ? 1.0 : 0.0;
    const double u = (t - m_start) * m_inv_h;
    if (u <= 0.0) return 0.0;
    if (u >= 3.0) return 1.0;
    if (u < 1.0) return u * u * u / 6.0;
    if (u > 2.0) {
      const double v = 3.0 - u;
      return 1.0 - v * v * v / 6.0;
    }
    return (((-2.0 * u + 9.0) * u - 9.0) * u + 3.0) / 6.0;
  }
  // The density: u^2 / 2, -u^2 + 3u - 3/2, (3 - u)^2 / 2 on the three pieces, per unit u.
  double pdf(double t) const {
    if (!(m_inv_h > 0.0)) return 0.0;
    const double u = (t - m_start) * m_inv_h;
    if (u <= 0.0 || u >= 3.0) return 0.0;
    const double per_u = u < 1.0   ? 0.5 * u * u
                         : u > 2.0 ? 0.5 * (3.0 - u) * (3.0 - u)
                                   : (3.0 - u) * u - 1.5;
    return per_u * m_inv_h;
  }

 private:
  double m_start, m_inv_h, m_mean;
};

}  // namespace ellipsis
