#pragma once
/// \file terrain.hpp
/// The ground a walk crosses and the footholds on it, in world coordinates (docs/conventions.md: x
/// forward, z up, origin on the ground under the first support ankle at t = 0).
///
/// Footholds. Foothold j is the sole point (the point of the sole under the ankle) of a foot
/// standing flat, and the angle λ_j of the surface there (slope λ, 0 on level ground and stair
/// treads). The walk starts standing in a stride stance: the right foot f_1 at the origin, the
/// left foot f_0 one step length D_s behind it on the first segment's surface (so that the
/// first step is a full stride like the chapter's, see breakpoints.hpp). Step k (k = 0 … N−1, N the total of the segments'
/// `steps`) moves the swing foot from f_k to f_(k+2) over the support foot at f_(k+1) (the
/// chapter's k D_s → (k+2) D_s, eq. (3)); step k belongs to the segment that holds it in the
/// order of the terrain list. Each step but the last places a new foothold one step length D_s
/// beyond f_(k+1) along the ground: D_s/2 along the surface of f_(k+1), a riser of h_s when step
/// k is on stairs, then D_s/2 along the surface of step k's segment. The last step brings the
/// feet together again (f_(N+1) = f_N), so a walk of N steps advances the front foot (N − 1) D_s.
///
/// The ground. It is the polyline through those points: a slope change is a kink half-way
/// between two footholds, a stair riser is a vertical edge half-way between two treads, so every
/// foot, heel to toe, stands on one plane whenever D_s/2 exceeds its heel and toe lengths.
/// The ground extends 2 m behind the start and beyond the end.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "biped7/core/error.hpp"
#include "biped7/model/gait_params.hpp"
#include "biped7/core/planar.hpp"

namespace biped7 {

/// A place where a foot stands flat.
template <class Scalar>
struct Foothold {
  Vector2<Scalar> sole{Vector2<Scalar>::Zero()};  ///< sole point under the ankle, world (x, z) in [m]
  Scalar angle{0};   ///< surface angle λ in [rad], positive uphill
  int segment = 0;   ///< index of the terrain segment it lies on

  /// The world position of a point of a foot standing flat here, given in the foot frame
  /// relative to the foot's sole point [m]: the foot's pitch is −λ.
  Vector2<Scalar> point(const Vector2<Scalar>& from_sole) const noexcept {
    return sole + rotate_pitch(Scalar(-angle), from_sole);
  }
};

/// The ground profile and the footholds of a walk.
template <class Scalar>
class Terrain {
 public:
  Terrain() = default;

  /// Builds the footholds and the ground from params.step_length and params.terrain.
  explicit Terrain(const GaitParams& params) {
    using std::abs;
    const Scalar d = Scalar(params.step_length);
    for (std::size_t s = 0; s < params.terrain.size(); ++s)
      for (int i = 0; i < params.terrain[s].steps; ++i) step_segment_.push_back(static_cast<int>(s));
    if (step_segment_.empty()) throw Error("terrain", "[]", "terrain must hold at least one step");
    const auto angle_of = [&](int s) { return Scalar(params.terrain[static_cast<std::size_t>(s)].angle()); };
    const std::size_t n = step_segment_.size();
    Foothold<Scalar> start;
    start.angle = angle_of(step_segment_[0]);
    start.segment = step_segment_[0];
    Foothold<Scalar> rear = start;  // the left foot, one step length behind
    rear.sole = start.sole - surface_tangent(start.angle) * d;
    footholds_.push_back(rear);
    footholds_.push_back(start);
    const Scalar behind(2);
    vertices_.push_back(rear.sole - surface_tangent(start.angle) * behind);
    vertices_.push_back(start.sole);
    risers_.assign(n, Scalar(0));
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const Foothold<Scalar>& from = footholds_[k + 1];
      const int seg = step_segment_[k];
      const TerrainSegment& segment = params.terrain[static_cast<std::size_t>(seg)];
      Foothold<Scalar> to;
      to.segment = seg;
      to.angle = angle_of(seg);
      // Half a step along the surface we stand on, the riser, half a step along the new one.
      Vector2<Scalar> kink = from.sole + surface_tangent(from.angle) * (d / Scalar(2));
      vertices_.push_back(kink);
      if (segment.type == TerrainType::stairs && segment.riser != 0) {
        risers_[k] = Scalar(segment.riser);
        kink.y() += Scalar(segment.riser);
        vertices_.push_back(kink);
        edges_.push_back(risers_[k] > Scalar(0) ? kink : vertices_[vertices_.size() - 2]);
        edge_step_.push_back(static_cast<int>(k));
      }
      to.sole = kink + surface_tangent(to.angle) * (d / Scalar(2));
      vertices_.push_back(to.sole);
      footholds_.push_back(to);
    }
    footholds_.push_back(footholds_.back());  // the last step brings the feet together
    vertices_.push_back(footholds_.back().sole + surface_tangent(footholds_.back().angle) * behind);
    // Convex corners (the ground turns clockwise there walking forward): stair nosings and
    // crests, the points a passing foot can catch on.
    for (std::size_t i = 1; i + 1 < vertices_.size(); ++i) {
      const Vector2<Scalar> a = vertices_[i] - vertices_[i - 1];
      const Vector2<Scalar> b = vertices_[i + 1] - vertices_[i];
      if (a.norm() < Scalar(1e-12) || b.norm() < Scalar(1e-12)) continue;
      const Scalar cross = (a.x() * b.y() - a.y() * b.x()) / (a.norm() * b.norm());
      if (cross < Scalar(-1e-9)) corners_.push_back(vertices_[i]);
    }
  }

  /// Number of steps N.
  int step_count() const noexcept { return static_cast<int>(step_segment_.size()); }
  /// Foothold j, 0 ≤ j ≤ N + 1.
  const Foothold<Scalar>& foothold(int j) const noexcept { return footholds_[static_cast<std::size_t>(j)]; }
  /// The terrain segment step k belongs to.
  int segment_of_step(int k) const noexcept { return step_segment_[static_cast<std::size_t>(k)]; }
  /// The riser (h_s, signed, in [m]) crossed between f_(k+1) and f_(k+2), or 0.
  const Scalar& riser_of_step(int k) const noexcept { return risers_[static_cast<std::size_t>(k)]; }
  /// The ground polyline, x non-decreasing (a riser is two vertices at one x).
  const std::vector<Vector2<Scalar>>& profile() const noexcept { return vertices_; }
  /// The stair nosings: the upper corner of each riser, in walking order.
  const std::vector<Vector2<Scalar>>& edges() const noexcept { return edges_; }
  /// The step whose new foothold lies beyond edge i.
  int edge_step(std::size_t i) const noexcept { return edge_step_[i]; }
  /// Every convex corner of the ground (stair nosings and crests), in walking order.
  const std::vector<Vector2<Scalar>>& corners() const noexcept { return corners_; }

  /// Ground height at `x` in [m] (at a riser, its top); the end pieces are extended.
  Scalar height(const Scalar& x) const noexcept {
    const Vector2<Scalar>* a = nullptr;
    const Vector2<Scalar>* b = nullptr;
    return edge_under(x, a, b);
  }

  /// The ground's upward unit normal at `x`: that of the sloped or level edge whose height is
  /// height(x) (at a riser, the tread at its top); the end pieces are extended.
  Vector2<Scalar> normal(const Scalar& x) const noexcept {
    const Vector2<Scalar>* a = nullptr;
    const Vector2<Scalar>* b = nullptr;
    edge_under(x, a, b);
    return unit_normal(*a, *b);
  }

  /// height(x) and normal(x) from one search of the profile.
  void height_and_normal(const Scalar& x, Scalar& height, Vector2<Scalar>& normal) const noexcept {
    const Vector2<Scalar>* a = nullptr;
    const Vector2<Scalar>* b = nullptr;
    height = edge_under(x, a, b);
    normal = unit_normal(*a, *b);
  }

  /// The vertical gaps of a straight sole from `heel` to `toe` (world, heel.x < toe.x) above
  /// the ground, in [m]: at the heel, at the toe, and the least over the sole, which also
  /// counts every ground vertex between them (a stair nosing under the foot). Negative where
  /// the foot cuts into the ground.
  struct SoleGaps {
    Scalar heel{0}, toe{0}, least{0};
  };
  template <class DerivedA, class DerivedB>
  SoleGaps sole_gaps(const Eigen::MatrixBase<DerivedA>& heel, const Eigen::MatrixBase<DerivedB>& toe) const noexcept {
    SoleGaps g;
    g.heel = heel.y() - height(heel.x());
    g.toe = toe.y() - height(toe.x());
    g.least = g.toe < g.heel ? g.toe : g.heel;
    const Scalar dx = toe.x() - heel.x();
    if (!(dx > Scalar(0))) return g;
    // Only the vertices strictly between heel and toe matter: binary-search the first of them
    // (the profile runs forward), so a long walk's terrain costs log(vertices) per query.
    auto v = std::upper_bound(vertices_.begin(), vertices_.end(), heel.x(),
                              [](const Scalar& at, const Vector2<Scalar>& p) { return at < p.x(); });
    for (; v != vertices_.end() && v->x() < toe.x(); ++v) {
      const Scalar z = heel.y() + (toe.y() - heel.y()) * (v->x() - heel.x()) / dx;
      if (z - v->y() < g.least) g.least = z - v->y();
    }
    return g;
  }

  /// The least of sole_gaps: how far the sole is above the ground, in [m].
  template <class DerivedA, class DerivedB>
  Scalar clearance(const Eigen::MatrixBase<DerivedA>& heel, const Eigen::MatrixBase<DerivedB>& toe) const noexcept {
    return sole_gaps(heel, toe).least;
  }

 private:
  // The height at x of the line through edge [a, b] (of a vertical edge, its top).
  static Scalar extend(const Vector2<Scalar>& a, const Vector2<Scalar>& b, const Scalar& x) noexcept {
    if (!(b.x() > a.x())) return a.y() > b.y() ? a.y() : b.y();
    return a.y() + (b.y() - a.y()) * (x - a.x()) / (b.x() - a.x());
  }

  static Vector2<Scalar> unit_normal(const Vector2<Scalar>& a, const Vector2<Scalar>& b) noexcept {
    using std::sqrt;
    const Vector2<Scalar> d = b - a;
    const Scalar length = sqrt(d.x() * d.x() + d.y() * d.y());
    return Vector2<Scalar>(-d.y() / length, d.x() / length);
  }

  // The ground height at x (at a riser, its top) and in [a, b] the sloped or level edge whose
  // height that is (at a riser, the tread at its top); beyond the profile's ends, the end edge
  // extended.
  Scalar edge_under(const Scalar& x, const Vector2<Scalar>*& a_out, const Vector2<Scalar>*& b_out) const noexcept {
    const std::size_t n = vertices_.size();
    a_out = &vertices_[0];
    b_out = &vertices_[1];
    if (x <= vertices_.front().x()) return extend(vertices_[0], vertices_[1], x);
    if (x >= vertices_.back().x()) {
      a_out = &vertices_[n - 2];
      b_out = &vertices_[n - 1];
      return extend(vertices_[n - 2], vertices_[n - 1], x);
    }
    bool found = false, found_sloped = false;
    Scalar best(0), best_sloped(0);
    // The profile runs forward (x never decreases; a riser is a vertical edge), so binary-search
    // the first edge that reaches x and scan only the edges that start at or before it: a long
    // walk's terrain costs log(vertices), not vertices, per query.
    const auto reaches = std::lower_bound(vertices_.begin() + 1, vertices_.end(), x,
                                          [](const Vector2<Scalar>& v, const Scalar& at) { return v.x() < at; });
    for (auto i = static_cast<std::size_t>(reaches - vertices_.begin()) - 1; i + 1 < n && !(vertices_[i].x() > x);
         ++i) {
      const Vector2<Scalar>& a = vertices_[i];
      const Vector2<Scalar>& b = vertices_[i + 1];
      if (x < a.x() || x > b.x()) continue;
      const Scalar z = extend(a, b, x);
      if (!found || z > best) best = z;
      found = true;
      if (!(b.x() > a.x())) continue;  // a riser has no normal of its own
      if (!found_sloped || z > best_sloped) {
        best_sloped = z;
        a_out = &a;
        b_out = &b;
      }
      found_sloped = true;
    }
    return best;
  }

  std::vector<int> step_segment_;
  std::vector<Foothold<Scalar>> footholds_;
  std::vector<Scalar> risers_;
  std::vector<Vector2<Scalar>> vertices_;
  std::vector<Vector2<Scalar>> edges_;
  std::vector<int> edge_step_;
  std::vector<Vector2<Scalar>> corners_;
};

}  // namespace biped7
