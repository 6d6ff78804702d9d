// GJK (Gilbert, Johnson, Keerthi 1988) on support functions, with Ericson's closest-point
// regions for the simplex sub-problem, tracking each simplex vertex's support points on A and B
// so that the closest points (witnesses) come out as the same barycentric combination.
#include "control/wholebody/convex_distance.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace corniche::wholebody {

using Eigen::Vector3d;

Vector3d ConvexShape::support(const Vector3d& d) const {
  auto sgn = [](double x) { return x >= 0.0 ? 1.0 : -1.0; };
  switch (core) {
    case Core::Point:
      return Vector3d::Zero();
    case Core::Segment:
      return Vector3d(0.0, 0.0, sgn(d.z()) * half.z());
    case Core::Box:
      return Vector3d(sgn(d.x()) * half.x(), sgn(d.y()) * half.y(), sgn(d.z()) * half.z());
    case Core::Cylinder: {
      const double rxy = std::hypot(d.x(), d.y());
      Vector3d s(0.0, 0.0, sgn(d.z()) * half.z());
      if (rxy > 1e-14) s.head<2>() = (half.x() / rxy) * d.head<2>();
      return s;
    }
  }
  return Vector3d::Zero();
}

double ConvexShape::bounding_radius() const {
  switch (core) {
    case Core::Point:
      return radius;
    case Core::Segment:
      return half.z() + radius;
    case Core::Box:
      return half.norm() + radius;
    case Core::Cylinder:
      return std::hypot(half.x(), half.z()) + radius;
  }
  return radius;
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A vertex of the Minkowski-difference simplex: w = a − b with a, b support points (world).
struct Vertex {
  Vector3d w, a, b;
};

struct Simplex {
  std::array<Vertex, 4> v;
  std::array<double, 4> lambda{};  // barycentric coordinates of the closest point
  int n = 0;
};

Vector3d support_world(const ConvexShape& s, const Eigen::Isometry3d& X, const Vector3d& d) {
  return X * s.support(X.linear().transpose() * d);
}

// Keeps the vertices listed in idx (k of them) with weights lam; returns the closest point.
Vector3d keep(Simplex& s, const int* idx, const double* lam, int k) {
  std::array<Vertex, 4> v;
  Vector3d p = Vector3d::Zero();
  for (int i = 0; i < k; ++i) {
    v[static_cast<std::size_t>(i)] = s.v[static_cast<std::size_t>(idx[i])];
    p += lam[i] * s.v[static_cast<std::size_t>(idx[i])].w;
  }
  for (int i = 0; i < k; ++i) {
    s.v[static_cast<std::size_t>(i)] = v[static_cast<std::size_t>(i)];
    s.lambda[static_cast<std::size_t>(i)] = lam[i];
  }
  s.n = k;
  return p;
}

// Closest point to the origin on segment (i, j) of the simplex, as weights over (i, j).
void segment_weights(const Vector3d& a, const Vector3d& b, double& la, double& lb) {
  const Vector3d ab = b - a;
  const double den = ab.squaredNorm();
  const double t = den > 1e-30 ? std::clamp(-a.dot(ab) / den, 0.0, 1.0) : 0.0;
  la = 1.0 - t;
  lb = t;
}

// Closest point to the origin on triangle (i, j, k); writes the support set and weights.
int triangle_region(const Vector3d& a, const Vector3d& b, const Vector3d& c, int* idx,
                    double* lam) {
  const Vector3d ab = b - a, ac = c - a;
  const double d1 = -ab.dot(a), d2 = -ac.dot(a);
  if (d1 <= 0.0 && d2 <= 0.0) {
    idx[0] = 0, lam[0] = 1.0;
    return 1;
  }
  const double d3 = -ab.dot(b), d4 = -ac.dot(b);
  if (d3 >= 0.0 && d4 <= d3) {
    idx[0] = 1, lam[0] = 1.0;
    return 1;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    idx[0] = 0, idx[1] = 1, lam[0] = 1.0 - t, lam[1] = t;
    return 2;
  }
  const double d5 = -ab.dot(c), d6 = -ac.dot(c);
  if (d6 >= 0.0 && d5 <= d6) {
    idx[0] = 2, lam[0] = 1.0;
    return 1;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    idx[0] = 0, idx[1] = 2, lam[0] = 1.0 - t, lam[1] = t;
    return 2;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    idx[0] = 1, idx[1] = 2, lam[0] = 1.0 - t, lam[1] = t;
    return 2;
  }
  const double sum = va + vb + vc;
  if (!(sum > 1e-18 * ab.squaredNorm() * ac.squaredNorm())) {
    // Degenerate (collinear) triangle: the best of its three edges.
    const std::array<std::array<int, 2>, 3> e{{{0, 1}, {0, 2}, {1, 2}}};
    const std::array<Vector3d, 3> p{a, b, c};
    double best = std::numeric_limits<double>::infinity();
    for (const auto& ij : e) {
      double li, lj;
      const auto i = static_cast<std::size_t>(ij[0]), j = static_cast<std::size_t>(ij[1]);
      segment_weights(p[i], p[j], li, lj);
      const double d = (li * p[i] + lj * p[j]).squaredNorm();
      if (d < best) best = d, idx[0] = ij[0], idx[1] = ij[1], lam[0] = li, lam[1] = lj;
    }
    return 2;
  }
  const double v = vb / sum, w = vc / sum;
  idx[0] = 0, idx[1] = 1, idx[2] = 2, lam[0] = 1.0 - v - w, lam[1] = v, lam[2] = w;
  return 3;
}

// Reduces the simplex to the support set of its closest point to the origin and returns that
// point; returns false when the origin is inside a (non-degenerate) tetrahedron.
bool closest(Simplex& s, Vector3d& out) {
  const auto W = [&](int i) -> const Vector3d& { return s.v[static_cast<std::size_t>(i)].w; };
  if (s.n == 1) {
    s.lambda[0] = 1.0;
    out = W(0);
    return true;
  }
  if (s.n == 2) {
    double la, lb;
    segment_weights(W(0), W(1), la, lb);
    const int idx[2] = {0, 1};
    const double lam[2] = {la, lb};
    if (lb == 0.0)
      out = keep(s, idx, lam, 1);
    else if (la == 0.0)
      out = keep(s, idx + 1, lam + 1, 1);
    else
      out = keep(s, idx, lam, 2);
    return true;
  }
  if (s.n == 3) {
    int idx[3];
    double lam[3];
    const int k = triangle_region(W(0), W(1), W(2), idx, lam);
    out = keep(s, idx, lam, k);
    return true;
  }
  // Tetrahedron: the closest point lies on a face whose plane separates the origin from the
  // opposite vertex; none such means the origin is inside.
  static constexpr std::array<std::array<int, 4>, 4> faces{
      {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 3, 2, 0}}};
  double best = std::numeric_limits<double>::infinity();
  int best_idx[3] = {0, 1, 2}, best_k = 0;
  double best_lam[3] = {1.0, 0.0, 0.0};
  for (const auto& f : faces) {
    const Vector3d &a = W(f[0]), &b = W(f[1]), &c = W(f[2]), &d = W(f[3]);
    const Vector3d nrm = (b - a).cross(c - a);
    const double so = -nrm.dot(a), sd = nrm.dot(d - a);
    const bool degenerate = std::abs(sd) <= 1e-14 * nrm.norm() * (d - a).norm();
    if (!degenerate && so * sd >= 0.0) continue;  // origin on d's side of this face
    int idx[3];
    double lam[3];
    const int k = triangle_region(a, b, c, idx, lam);
    Vector3d p = Vector3d::Zero();
    for (int i = 0; i < k; ++i) p += lam[i] * W(f[static_cast<std::size_t>(idx[i])]);
    if (p.squaredNorm() < best) {
      best = p.squaredNorm();
      best_k = k;
      for (int i = 0; i < k; ++i)
        best_idx[i] = f[static_cast<std::size_t>(idx[i])], best_lam[i] = lam[i];
    }
  }
  if (best_k == 0) return false;
  out = keep(s, best_idx, best_lam, best_k);
  return true;
}

// GJK on the cores. Returns false when the cores intersect; else the core distance and witnesses.
bool gjk(const ConvexShape& A, const Eigen::Isometry3d& Xa, const ConvexShape& B,
         const Eigen::Isometry3d& Xb, const Vector3d* guess, double stop_beyond, Vector3d& pa,
         Vector3d& pb, int& iterations, double& lower) {
  Simplex s;
  Vector3d d = guess != nullptr ? *guess : Vector3d(Xa.translation() - Xb.translation());
  if (d.squaredNorm() < 1e-24) d = Vector3d::UnitX();
  s.v[0].a = support_world(A, Xa, -d);
  s.v[0].b = support_world(B, Xb, d);
  s.v[0].w = s.v[0].a - s.v[0].b;
  s.lambda[0] = 1.0;
  s.n = 1;
  Vector3d v = s.v[0].w;
  constexpr double kTol = 1e-10;  // m: absolute accuracy of the distance
  bool apart = true;
  for (int it = 0; it < 64; ++it) {
    ++iterations;
    const double vv = v.squaredNorm();
    if (vv < 1e-24) {
      apart = false;
      break;
    }
    Vertex nv;
    nv.a = support_world(A, Xa, -v);
    nv.b = support_world(B, Xb, v);
    nv.w = nv.a - nv.b;
    // Lower bound v·w/|v| and upper bound |v| on the distance are within kTol: converged.
    const double vw = v.dot(nv.w);
    if (vv - vw <= kTol * std::sqrt(vv)) break;
    // Far apart for the caller: the lower bound already exceeds what it needs to know.
    if (vw > 0.0 && vw * vw > stop_beyond * stop_beyond * vv) {
      lower = vw / std::sqrt(vv);
      return true;
    }
    bool repeated = false;
    for (int i = 0; i < s.n; ++i)
      repeated = repeated || (s.v[static_cast<std::size_t>(i)].w - nv.w).squaredNorm() < 1e-28;
    if (repeated) break;
    s.v[static_cast<std::size_t>(s.n++)] = nv;
    Vector3d vn;
    if (!closest(s, vn)) {
      apart = false;
      break;
    }
    if (vn.squaredNorm() >= vv) {
      v = vn;
      break;  // no progress (rounding): v is as good as it gets
    }
    v = vn;
  }
  pa.setZero();
  pb.setZero();
  lower = -1.0;
  for (int i = 0; i < s.n; ++i) {
    pa += s.lambda[static_cast<std::size_t>(i)] * s.v[static_cast<std::size_t>(i)].a;
    pb += s.lambda[static_cast<std::size_t>(i)] * s.v[static_cast<std::size_t>(i)].b;
  }
  return apart && (pa - pb).squaredNorm() > 1e-24;
}

// Box and cylinder cores shrunk by a margin (returned), the margin moved into the radius.
double shrink(ConvexShape& s) {
  double m = 0.0;
  if (s.core == ConvexShape::Core::Box) m = 0.5 * s.half.minCoeff();
  if (s.core == ConvexShape::Core::Cylinder) m = 0.5 * std::min(s.half.x(), s.half.z());
  if (s.core == ConvexShape::Core::Box) s.half.array() -= m;
  if (s.core == ConvexShape::Core::Cylinder) s.half.x() -= m, s.half.z() -= m;
  s.radius += m;
  return m;
}

}  // namespace

Distance distance(const ConvexShape& a, const Eigen::Isometry3d& X_a, const ConvexShape& b,
                  const Eigen::Isometry3d& X_b, const Eigen::Vector3d* guess, double stop_beyond) {
  Distance r;
  Vector3d pa, pb;
  ConvexShape A = a, B = b;
  double lower = -1.0;
  const double core_stop = stop_beyond + a.radius + b.radius;
  bool apart = gjk(A, X_a, B, X_b, guess, core_stop, pa, pb, r.iterations, lower);
  if (apart && lower >= 0.0) {
    r.distance = lower - a.radius - b.radius;  // a lower bound ≥ stop_beyond, no witnesses
    r.exact = false;
    return r;
  }
  if (!apart) {
    // The cores overlap: retry on shrunk cores (rounded shapes inside the originals).
    const double ma = shrink(A), mb = shrink(B);
    if (ma + mb > 0.0) apart = gjk(A, X_a, B, X_b, guess, kInfinity, pa, pb, r.iterations, lower);
  }
  if (!apart) {
    r.valid = false;
    r.distance = -(A.radius + B.radius);
    r.p_a = pa;
    r.p_b = pb;
    return r;
  }
  const Vector3d delta = pa - pb;
  const double dc = delta.norm();
  r.normal = delta / dc;
  r.p_a = pa - A.radius * r.normal;
  r.p_b = pb + B.radius * r.normal;
  r.distance = dc - A.radius - B.radius;
  return r;
}

Distance distance_to_halfspace(const ConvexShape& a, const Eigen::Isometry3d& X_a,
                               const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  Distance r;
  r.normal = n;
  r.p_a = support_world(a, X_a, -n) - a.radius * n;
  r.distance = n.dot(r.p_a - p);
  r.p_b = r.p_a - r.distance * n;
  return r;
}

}  // namespace corniche::wholebody
