// The templated hyperplane-shifting and margin kernels (include/vacts/wrench/zonotope.hpp,
// margin_kernel.hpp; docs/model.md §5, §12a): the optimiser's way of using them (every generator
// subset, unnormalised normals, per-vertex margins) against wrench::hyperplane_shifting and
// wrench::capacity_margin (the double path of `analyze`), and their AutoDiff derivatives against
// central finite differences (tests/support/finite_difference.hpp).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <random>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "support/finite_difference.hpp"
#include "vacts/wrench/capacity_margin.hpp"
#include "vacts/wrench/margin_kernel.hpp"
#include "vacts/wrench/zonotope.hpp"

using namespace vacts;
using namespace vacts::wrench;

namespace {

using ADd = Eigen::AutoDiffScalar<Eigen::VectorXd>;

/// Facet margins (offset - n . w)/|n| (N) of the zonotope of generators g (m x d, column i the
/// i-th generator) over the tension box [lo, hi] (N), at the required wrench w, for every
/// (d-1)-subset in next_combination order and both orientations, computed as the optimiser does:
/// pair_normal_t / subset_normal_t, segment_zonotope_t, unit_generator_t, facet_support_t,
/// vertex_margin_t. Degenerate subsets (|n|^2 <= 1e-20) give no entry.
template <int D, class S>
std::vector<S> kernel_margins(const std::vector<Eigen::Matrix<S, D, 1>>& g,
                              const std::vector<S>& lo, const std::vector<S>& hi,
                              const Eigen::Matrix<S, D, 1>& w,
                              std::vector<Eigen::Matrix<double, D, 1>>* normals = nullptr,
                              std::vector<double>* offsets = nullptr) {
  using std::sqrt;
  using VD = Eigen::Matrix<S, D, 1>;
  const int m = static_cast<int>(g.size());
  std::vector<VD> unit(static_cast<size_t>(m), VD::Zero());
  std::vector<S> half(static_cast<size_t>(m)), weight(static_cast<size_t>(m));
  VD c;
  segment_zonotope_t(g.data(), lo.data(), hi.data(), m, c, half.data());
  for (int l = 0; l < m; ++l)
    unit_generator_t<D>(g[l], half[l], unit[l], weight[l]);
  std::vector<S> out;
  int sub[D - 1];
  for (int k = 0; k < D - 1; ++k)
    sub[k] = k;
  do {
    VD n0;
    if constexpr (D == 3) {
      n0 = pair_normal_t(g[sub[0]], g[sub[1]]);
    } else {
      Eigen::Matrix<S, 6, 5> G;
      for (int k = 0; k < 5; ++k)
        G.col(k) = g[sub[k]];
      n0 = subset_normal_t(G);
    }
    const S nn2 = n0.dot(n0);
    if (!(value_of(nn2) > 1e-20)) continue;
    const S nn = sqrt(nn2);
    int plane = 0;
    const S support = facet_support_t<D>(n0, unit.data(), weight.data(), m, kRankTol * value_of(nn),
                                         static_cast<S*>(nullptr), plane);
    const S nc = n0.dot(c);
    for (int sg = 0; sg < 2; ++sg) {
      const VD N = sg == 0 ? VD(n0) : VD(-n0);
      const S offset = (sg == 0 ? nc : S(-nc)) + support;
      out.push_back(vertex_margin_t(N, offset, w) / nn);
      if (normals) {
        Eigen::Matrix<double, D, 1> nv;
        for (int a = 0; a < D; ++a)
          nv[a] = value_of(N[a]) / value_of(nn);
        normals->push_back(nv);
        offsets->push_back(value_of(offset) / value_of(nn));
      }
    }
  } while (next_combination(sub, D - 1, m));
  return out;
}

struct Random {
  std::vector<Vec6> g;  // generators (first d components)
  std::vector<double> lo, hi;
  Vec6 w = Vec6::Zero();
};

Random random_case(std::mt19937& rng, int d, int m) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 3.0), W(0.1, 2.0);
  Random r;
  for (int i = 0; i < m; ++i) {
    Vec6 g = Vec6::Zero();
    for (int a = 0; a < d; ++a)
      g[a] = N(rng);
    r.g.push_back(g);
    const double lo = U(rng);
    r.lo.push_back(lo);
    r.hi.push_back(lo + W(rng));
  }
  for (int a = 0; a < d; ++a)
    r.w[a] = 0.3 * N(rng);
  return r;
}

template <int D>
std::vector<Eigen::Matrix<double, D, 1>> heads(const std::vector<Vec6>& g) {
  std::vector<Eigen::Matrix<double, D, 1>> out;
  out.reserve(g.size());
  for (const Vec6& x : g)
    out.push_back(x.head<D>());
  return out;
}

/// Margin of the double path: hyperplane_shifting's facets of the zonotope of the box, then
/// capacity_margin at the single wrench w (zero half-widths).
double double_path_margin(int d, const Random& r, std::vector<Facet>& facets) {
  const int m = static_cast<int>(r.g.size());
  Vec6 c;
  std::vector<double> h(static_cast<size_t>(m));
  segment_zonotope_t(r.g.data(), r.lo.data(), r.hi.data(), m, c, h.data());
  ZonotopeScratch scratch;
  std::uint64_t cand = 0;
  EXPECT_EQ(hyperplane_shifting(d, r.g.data(), h.data(), m, c, facets, cand, scratch),
            ZonotopeStatus::ok);
  return capacity_margin(d, facets, r.w, Vec6::Zero()).gamma;
}

template <int D>
void check_margins_equal(unsigned seed_fallback, int trials) {
  const unsigned seed = vacts::testing::test_seed(seed_fallback);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  for (int t = 0; t < trials; ++t) {
    const int m = D + static_cast<int>(rng() % 4);
    const Random r = random_case(rng, D, m);
    std::vector<Facet> facets;
    const double ref = double_path_margin(D, r, facets);
    std::vector<Eigen::Matrix<double, D, 1>> normals;
    std::vector<double> offsets;
    const std::vector<double> km =
        kernel_margins<D, double>(heads<D>(r.g), r.lo, r.hi, r.w.head<D>(), &normals, &offsets);
    // Generic random generators: every subset spans a facet, once, in both enumerations.
    ASSERT_EQ(km.size(), facets.size()) << "trial " << t << " m " << m;
    // Same hyperplanes: each kernel facet (unit normal, offset) is one of hyperplane_shifting's.
    // 1e-9: both are O(1) quantities from a few dozen operations on O(1) inputs (round-off
    // ~1e-14); the QR of the double path and the determinants of the kernel differ in rounding.
    for (size_t j = 0; j < normals.size(); ++j) {
      bool found = false;
      for (const Facet& f : facets) {
        found = found || ((f.normal.head<D>() - normals[j]).cwiseAbs().maxCoeff() <= 1e-9 &&
                          std::abs(f.offset - offsets[j]) <= 1e-9 * (1 + std::abs(f.offset)));
      }
      EXPECT_TRUE(found) << "trial " << t << " kernel facet " << j << " has no match";
    }
    const double kmin = *std::min_element(km.begin(), km.end());
    EXPECT_NEAR(kmin, ref, 1e-9 * (1 + std::abs(ref))) << "trial " << t;
  }
}

}  // namespace

TEST(WrenchKernel, NextCombinationIsLexicographic) {
  int c[3] = {0, 1, 2};
  std::vector<std::array<int, 3>> seen;
  do {
    seen.push_back({c[0], c[1], c[2]});
  } while (next_combination(c, 3, 5));
  ASSERT_EQ(seen.size(), binomial(5, 3));
  for (size_t k = 1; k < seen.size(); ++k)
    EXPECT_LT(seen[k - 1], seen[k]);
  EXPECT_EQ(seen.back(), (std::array<int, 3>{2, 3, 4}));
}

TEST(WrenchKernel, MarginsEqualHyperplaneShifting3D) {
  check_margins_equal<3>(31, 40);
}

TEST(WrenchKernel, MarginsEqualHyperplaneShifting6D) {
  check_margins_equal<6>(32, 15);
}

TEST(WrenchKernel, SubsetNormalIsOrthogonalAndSpansVolume) {
  const unsigned seed = vacts::testing::test_seed(33);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int t = 0; t < 20; ++t) {
    Eigen::Matrix<double, 6, 5> G;
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 5; ++c)
        G(r, c) = N(rng);
    }
    const Vec6 n = subset_normal_t(G);
    // |n|^2 = det(G^T G) (Cauchy-Binet), and n is orthogonal to every column (1e-10 relative:
    // round-off of 5x5 eliminations on O(1) entries).
    const double gram = (G.transpose() * G).determinant();
    EXPECT_NEAR(n.squaredNorm(), gram, 1e-10 * gram);
    EXPECT_LT((G.transpose() * n).cwiseAbs().maxCoeff(), 1e-10 * n.norm());
    // Dependent columns: zero normal.
    Eigen::Matrix<double, 6, 5> H = G;
    H.col(4) = 0.5 * G.col(0) - 2.0 * G.col(3);
    EXPECT_LT(subset_normal_t(H).norm(), 1e-9 * n.norm());
  }
}

TEST(WrenchKernel, ClosedFormMarginIsMinimumOverBoxVertices) {
  const unsigned seed = vacts::testing::test_seed(34);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int t = 0; t < 20; ++t) {
    Vec6 n, c, half;
    for (int a = 0; a < 6; ++a) {
      n[a] = N(rng);
      c[a] = N(rng);
      half[a] = std::abs(N(rng));
    }
    n.normalize();
    const double offset = 3.0 + N(rng);
    double worst = 1e300;
    for (unsigned mask = 0; mask < 64; ++mask) {
      Vec6 w = c;
      for (int a = 0; a < 6; ++a)
        w[a] += (mask >> a & 1u) ? half[a] : -half[a];
      worst = std::min(worst, vertex_margin_t(n, offset, w));
    }
    EXPECT_NEAR(facet_margin_t(6, n, offset, c, half), worst, 1e-12);
  }
}

/// Jacobian of the kernel margins with respect to every generator entry and tension end, by
/// AutoDiff instantiation, against central finite differences of the double instantiation.
template <int D>
void check_margin_jacobian(unsigned seed_fallback, int trials) {
  const unsigned seed = vacts::testing::test_seed(seed_fallback);
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  for (int t = 0; t < trials; ++t) {
    const int m = D + 1;
    const Random r = random_case(rng, D, m);
    const int nin = m * D + 2 * m;
    Eigen::VectorXd x(nin);
    for (int i = 0; i < m; ++i) {
      x.segment<D>(i * D) = r.g[static_cast<size_t>(i)].head<D>();
      x[m * D + i] = r.lo[static_cast<size_t>(i)];
      x[m * D + m + i] = r.hi[static_cast<size_t>(i)];
    }
    const Eigen::Matrix<double, D, 1> w = r.w.head<D>();
    auto f = [&](const Eigen::VectorXd& y) {
      std::vector<Eigen::Matrix<double, D, 1>> g(static_cast<size_t>(m));
      std::vector<double> lo(static_cast<size_t>(m)), hi(static_cast<size_t>(m));
      for (int i = 0; i < m; ++i) {
        g[static_cast<size_t>(i)] = y.segment<D>(i * D);
        lo[static_cast<size_t>(i)] = y[m * D + i];
        hi[static_cast<size_t>(i)] = y[m * D + m + i];
      }
      const std::vector<double> v = kernel_margins<D, double>(g, lo, hi, w);
      return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size())));
    };
    std::vector<Eigen::Matrix<ADd, D, 1>> ga(static_cast<size_t>(m));
    std::vector<ADd> loa(static_cast<size_t>(m)), hia(static_cast<size_t>(m));
    auto seed_ad = [&](int k) { return ADd(x[k], Eigen::VectorXd::Unit(nin, k)); };
    for (int i = 0; i < m; ++i) {
      for (int a = 0; a < D; ++a)
        ga[static_cast<size_t>(i)][a] = seed_ad(i * D + a);
      loa[static_cast<size_t>(i)] = seed_ad(m * D + i);
      hia[static_cast<size_t>(i)] = seed_ad(m * D + m + i);
    }
    Eigen::Matrix<ADd, D, 1> wa;
    for (int a = 0; a < D; ++a)
      wa[a] = ADd(w[a], Eigen::VectorXd::Zero(nin));
    const std::vector<ADd> ma = kernel_margins<D, ADd>(ga, loa, hia, wa);
    Eigen::MatrixXd J(Eigen::Index(ma.size()), nin);
    for (size_t k = 0; k < ma.size(); ++k) {
      const Eigen::VectorXd& dk = ma[k].derivatives();
      J.row(Eigen::Index(k)) = dk.size() == nin ? dk : Eigen::VectorXd::Zero(nin);
    }
    // The margin is smooth away from sigma_l = n . g_l = 0 (a generator crossing the facet's
    // plane), which generic random generators avoid; defaults of the checker (1e-6 relative).
    EXPECT_TRUE(vacts::testing::jacobian_matches(f, x, J)) << "trial " << t;
  }
}

TEST(WrenchKernel, MarginJacobian3DMatchesFiniteDifferences) {
  check_margin_jacobian<3>(35, 10);
}

TEST(WrenchKernel, MarginJacobian6DMatchesFiniteDifferences) {
  check_margin_jacobian<6>(36, 4);
}

TEST(WrenchKernel, RequiredWrenchJacobianMatchesFiniteDifferences) {
  // Inputs: m_p (kg), g0 (m/s^2), f_e (N), R_p x_C (m), m_e (N m), L (m).
  Eigen::VectorXd x(12);
  x << 1.3, 9.81, 0.4, -0.2, 1.1, 0.05, -0.03, 0.02, 0.3, -0.1, 0.2, 0.7;
  auto eval = [](const auto& y) {
    using S = std::decay_t<decltype(y[0])>;
    const model::Vec3T<S> fe(y[2], y[3], y[4]), xc(y[5], y[6], y[7]), me(y[8], y[9], y[10]);
    return required_wrench_t<S>(y[0], y[1], fe, xc, me, y[11]);
  };
  auto f = [&](const Eigen::VectorXd& y) {
    std::vector<double> v(y.data(), y.data() + y.size());
    return Eigen::VectorXd(eval(v));
  };
  std::vector<ADd> xa;
  xa.reserve(12);
  for (int k = 0; k < 12; ++k)
    xa.emplace_back(x[k], Eigen::VectorXd::Unit(12, k));
  const Eigen::Matrix<ADd, 6, 1> wa = eval(xa);
  Eigen::MatrixXd J(6, 12);
  for (int r = 0; r < 6; ++r)
    J.row(r) = wa[r].derivatives().size() == 12 ? wa[r].derivatives() : Eigen::VectorXd::Zero(12);
  EXPECT_TRUE(vacts::testing::jacobian_matches(f, x, J));
  // And the value is the one capacity_margin.cpp's required_wrench reports: the weight m_p g0
  // supported upwards, f_e opposed.
  const Eigen::Matrix<double, 6, 1> w = f(x);
  EXPECT_DOUBLE_EQ(w[2], 1.3 * 9.81 - 1.1);
  EXPECT_DOUBLE_EQ(w[0], -0.4);
}
