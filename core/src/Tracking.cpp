#include "dor/core/Tracking.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "dor/core/PointIndex.hpp"

namespace dor {

Eigen::Vector3f centroidOf(const Cloud& cloud, const Indices& members) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int i : members) sum += cloud[static_cast<std::size_t>(i)].getVector3fMap();
  return sum / static_cast<float>(members.size());
}

namespace {

// The lowest and highest x and y of the members.
std::pair<Eigen::Vector2f, Eigen::Vector2f> horizontalExtent(const Cloud& cloud, const Indices& members) {
  Eigen::Vector2f lo = Eigen::Vector2f::Constant(INFINITY), hi = -lo;
  for (int i : members) {
    const Eigen::Vector2f p = cloud[static_cast<std::size_t>(i)].getVector3fMap().head<2>();
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

// Spread across the main horizontal axis and its direction; spread < 0 for a cluster that is
// not tracked at all (too few points, or larger than a vehicle: a facade).
struct Shape {
  float spread = -1;
  Eigen::Vector2f minorAxis = Eigen::Vector2f::Zero();
};

Shape shapeOf(const Cloud& cloud, const Indices& members, const TrackingParams& params) {
  if (static_cast<int>(members.size()) < params.min_points) return {};
  const auto [lo, hi] = horizontalExtent(cloud, members);
  if ((hi - lo).maxCoeff() > params.max_extent) return {};
  Eigen::Vector2f mean = Eigen::Vector2f::Zero();
  for (int i : members) mean += cloud[static_cast<std::size_t>(i)].getVector3fMap().head<2>();
  mean /= static_cast<float>(members.size());
  Eigen::Matrix2f covariance = Eigen::Matrix2f::Zero();
  for (int i : members) {
    const Eigen::Vector2f d = cloud[static_cast<std::size_t>(i)].getVector3fMap().head<2>() - mean;
    covariance += d * d.transpose();
  }
  covariance /= static_cast<float>(members.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> solver(covariance);
  return {std::sqrt(std::max(0.f, solver.eigenvalues()(0))), solver.eigenvectors().col(0)};
}

// Far away the samples are sparse: a point aligns when it is within the spacing of the scan
// lines there.
float inlierDistanceOf(const ClusteredFrame& frame, const Indices& members, const Eigen::Vector3f& centroid,
                       const TrackingParams& params) {
  const auto sensor = static_cast<std::size_t>(frame.sensors.dominant(members));
  return static_cast<float>(std::max(
      params.min_inlier_distance,
      frame.resolutions[sensor].lineSpacingAt(Eigen::Vector3f(centroid - frame.sensors.origins[sensor]))));
}

}  // namespace

namespace {

// Point-to-point ICP of an even sample of one cluster onto another: from a start translation,
// and the share of the sample it aligns within `inlierDistance`.
class Registration {
 public:
  Registration(const Cloud& fromCloud, const Indices& from, const Cloud& toCloud, const Indices& to,
               float inlierDistance, const TrackingParams& params)
      : fromCloud_(fromCloud),
        toCloud_(toCloud),
        target_(toCloud, to),
        inlierDistance_(inlierDistance),
        params_(params) {
    // An evenly strided sample is enough to register a rigid object and bounds the cost.
    const std::size_t stride =
        std::max<std::size_t>(1, from.size() / static_cast<std::size_t>(params.registration_points));
    for (std::size_t k = 0; k < from.size(); k += stride) sample_.push_back(from[k]);
  }

  ClusterMotion alignedFrom(Eigen::Vector3f t) const {
    t.z() = 0;
    for (int iteration = 0; iteration < 15; ++iteration) {
      // Wide correspondences first to reach the object, then tight ones to settle on it.
      const auto gate = static_cast<float>(params_.registration_gate * (iteration < 5 ? 1.0 : 0.4));
      Eigen::Vector3f shift = Eigen::Vector3f::Zero();
      int used = 0;
      for (int i : sample_) {
        const Eigen::Vector3f p = fromCloud_[static_cast<std::size_t>(i)].getVector3fMap() + t;
        const PointIndex::Neighbour n = target_.nearestWithin(p, gate);
        if (n.index < 0) continue;
        shift += toCloud_[static_cast<std::size_t>(n.index)].getVector3fMap() - p;
        ++used;
      }
      if (used == 0) break;
      shift /= static_cast<float>(used);
      shift.z() = 0;
      t += shift;
      if (shift.norm() < 1e-3f) break;
    }
    return scored(t);
  }

  ClusterMotion scored(const Eigen::Vector3f& t) const {
    ClusterMotion m;
    m.translation = t;
    double sum = 0;
    int inliers = 0;
    for (int i : sample_) {
      const PointIndex::Neighbour n = target_.nearestWithin(
          fromCloud_[static_cast<std::size_t>(i)].getVector3fMap() + t, inlierDistance_);
      if (n.index < 0) continue;
      const Eigen::Vector3f residual = toCloud_[static_cast<std::size_t>(n.index)].getVector3fMap() -
                                       fromCloud_[static_cast<std::size_t>(i)].getVector3fMap() - t;
      sum += residual.head<2>().squaredNorm();
      ++inliers;
    }
    m.inlier_share = static_cast<double>(inliers) / static_cast<double>(sample_.size());
    m.rmse = inliers ? std::sqrt(sum / inliers) : 0;
    return m;
  }

 private:
  const Cloud& fromCloud_;
  const Cloud& toCloud_;
  Indices sample_;
  const PointIndex target_;
  float inlierDistance_;
  const TrackingParams& params_;
};

// A shift beats staying put when it aligns `minGain` more of the points, or at least as many at
// under half the residual: a slow mover shifts by less than the inlier distance, so staying put
// aligns its points too, only worse.
bool beatsStaying(double share, double rmse, double stillShare, double stillRmse, double minGain) {
  return share > stillShare + minGain || (share >= stillShare && rmse < 0.5 * stillRmse);
}

}  // namespace

ClusterMotion registerCluster(const Cloud& fromCloud, const Indices& from, const Cloud& toCloud,
                              const Indices& to, float inlierDistance, const TrackingParams& params,
                              bool apart) {
  if (from.empty() || to.empty()) return {};
  const Registration registration(fromCloud, from, toCloud, to, inlierDistance, params);
  // Staying put is the null hypothesis: a shift must align clearly more points than none does.
  const ClusterMotion still = registration.scored(Eigen::Vector3f::Zero());
  ClusterMotion best = still;
  const ClusterMotion settled = registration.alignedFrom(Eigen::Vector3f::Zero());
  std::vector<ClusterMotion> starts = {
      settled, registration.alignedFrom(centroidOf(toCloud, to) - centroidOf(fromCloud, from))};
  if (apart) {
    const auto [fromLo, fromHi] = horizontalExtent(fromCloud, from);
    const auto [toLo, toHi] = horizontalExtent(toCloud, to);
    for (const float dx : {toLo.x() - fromLo.x(), toHi.x() - fromHi.x()})
      for (const float dy : {toLo.y() - fromLo.y(), toHi.y() - fromHi.y()})
        starts.push_back(registration.alignedFrom(Eigen::Vector3f(dx, dy, 0)));
  }
  for (const ClusterMotion& moved : starts)
    if (moved.inlier_share >= best.inlier_share &&
        beatsStaying(moved.inlier_share, moved.rmse, still.inlier_share, still.rmse, params.min_gain))
      best = moved;
  best.settled = settled.translation;
  return best;
}

ClusterMotion registerClusterFrom(const ClusteredFrame& fromFrame, const Indices& from, const Cloud& toCloud,
                                  const Indices& to, const Eigen::Vector3f& start,
                                  const TrackingParams& params) {
  if (from.empty() || to.empty()) return {};
  const Registration registration(
      fromFrame.cloud, from, toCloud, to,
      inlierDistanceOf(fromFrame, from, centroidOf(fromFrame.cloud, from), params), params);
  return registration.alignedFrom(start);
}

bool trackable(const Cloud& cloud, const Indices& members, const TrackingParams& params) {
  return shapeOf(cloud, members, params).spread >= 0;
}

int nearestSimilarCluster(const std::vector<Indices>& clusters, const std::vector<Eigen::Vector3f>& centroids,
                          const std::vector<char>& candidate, const Eigen::Vector3f& centroid,
                          std::size_t points, double maxShift, const TrackingParams& params) {
  double best = maxShift;
  int nearest = -1;
  for (std::size_t j = 0; j < clusters.size(); ++j) {
    if (!candidate[j]) continue;
    const double ratio = static_cast<double>(clusters[j].size()) / static_cast<double>(points);
    const double distance = (centroids[j] - centroid).norm();
    if (ratio * params.max_size_ratio < 1 || ratio > params.max_size_ratio || distance >= best) continue;
    best = distance;
    nearest = static_cast<int>(j);
  }
  return nearest;
}

std::vector<int> clusterOfPoints(const std::vector<Indices>& clusters, std::size_t points) {
  std::vector<int> clusterOf(points, -1);
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k]) clusterOf[static_cast<std::size_t>(i)] = static_cast<int>(k);
  return clusterOf;
}

std::vector<ClusterTrack> trackClusters(const ClusteredFrame& self, const ClusteredFrame& other,
                                        double maxShift, const ChangeParams& params) {
  const TrackingParams& t = params.tracking;
  std::vector<char> otherTrackable;
  for (const auto& c : other.clusters) otherTrackable.push_back(trackable(other.cloud, c, t));
  std::vector<Eigen::Vector3f> theirs;
  for (const auto& c : other.clusters) theirs.push_back(centroidOf(other.cloud, c));
  // Which cluster of the other frame holds the points right where this cluster's points are.
  Indices clustered;
  for (const auto& c : other.clusters) clustered.insert(clustered.end(), c.begin(), c.end());
  const PointIndex index(other.cloud, clustered);
  const std::vector<int> clusterOf = clusterOfPoints(other.clusters, other.cloud.size());
  const auto tolerance = static_cast<float>(params.visibility.match_tolerance);
  // The cluster holding at least half of the members' points within the match tolerance.
  auto inPlacePartner = [&](const Indices& members) {
    std::map<int, int> votes;
    for (int i : members) {
      const PointIndex::Neighbour n =
          index.nearestWithin(self.cloud[static_cast<std::size_t>(i)].getVector3fMap(), tolerance);
      if (n.index >= 0) ++votes[clusterOf[static_cast<std::size_t>(n.index)]];
    }
    int best = -1, bestVotes = 0;
    for (const auto& [j, n] : votes)
      if (n > bestVotes) best = j, bestVotes = n;
    return 2 * bestVotes >= static_cast<int>(members.size()) ? best : -1;
  };
  std::vector<ClusterTrack> tracks(self.clusters.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, self.clusters.size()), [&](const auto& range) {
    for (std::size_t k = range.begin(); k < range.end(); ++k) {
      const Indices& members = self.clusters[k];
      const Shape shape = shapeOf(self.cloud, members, t);
      if (shape.spread < 0) continue;
      ClusterTrack& track = tracks[k];
      track.centroid = centroidOf(self.cloud, members);
      const Eigen::Vector3f& mine = track.centroid;
      if (shape.spread < t.min_thickness) track.face_normal = shape.minorAxis;
      // Mostly still in place: register against what is there (an object sliding along itself,
      // or the same object clustered differently); otherwise the nearest similar cluster.
      track.partner = inPlacePartner(members);
      const bool apart = track.partner < 0;
      if (apart)
        track.partner =
            nearestSimilarCluster(other.clusters, theirs, otherTrackable, mine, members.size(), maxShift, t);
      if (track.partner < 0) continue;
      track.motion = registerCluster(self.cloud, members, other.cloud,
                                     other.clusters[static_cast<std::size_t>(track.partner)],
                                     inlierDistanceOf(self, members, track.centroid, t), t, apart);
    }
  });
  return tracks;
}

namespace {

// A cluster chosen as partner by clusters of the other frame that it did not choose itself
// registers onto each of them too and keeps the one it aligns best with (a truck that the
// nearest centroid paired with the parked car it hides, while the truck of the other frame chose
// it); with `mutualPairsHold`, not when its own partner chose it back.
void chooseAmongChoosers(const ClusteredFrame& self, const ClusteredFrame& other,
                         std::vector<ClusterTrack>& tracks, const std::vector<ClusterTrack>& otherTracks,
                         const TrackingParams& t, bool mutualPairsHold) {
  std::vector<std::vector<int>> choosers(tracks.size());
  for (std::size_t k = 0; k < otherTracks.size(); ++k) {
    const int j = otherTracks[k].partner;
    if (j >= 0 && tracks[static_cast<std::size_t>(j)].partner >= 0 &&
        (!mutualPairsHold || !mutualPartner(tracks, otherTracks, static_cast<std::size_t>(j))))
      choosers[static_cast<std::size_t>(j)].push_back(static_cast<int>(k));
  }
  tbb::parallel_for(std::size_t{0}, tracks.size(), [&](std::size_t j) {
    if (choosers[j].empty()) return;
    ClusterTrack& track = tracks[j];
    const float inlierDistance = inlierDistanceOf(self, self.clusters[j], track.centroid, t);
    for (int k : choosers[j]) {
      const ClusterMotion motion =
          registerCluster(self.cloud, self.clusters[j], other.cloud,
                          other.clusters[static_cast<std::size_t>(k)], inlierDistance, t);
      // Only a registered shift: no shift aligning better says they overlap, not that they are one.
      const double beat = track.motion.inlier_share + (track.motion.translation.isZero() ? t.min_gain : 0.0);
      if (!motion.translation.isZero() && motion.inlier_share > beat)
        track.partner = k, track.motion = motion;
    }
  });
}

}  // namespace

void reconcileTracks(const ClusteredFrame& a, const ClusteredFrame& b, std::vector<ClusterTrack>& aTracks,
                     std::vector<ClusterTrack>& bTracks, const ChangeParams& params, bool mutualPairsHold) {
  const TrackingParams& t = params.tracking;
  const std::vector<ClusterTrack> aChose = aTracks;
  chooseAmongChoosers(a, b, aTracks, bTracks, t, mutualPairsHold);
  chooseAmongChoosers(b, a, bTracks, aChose, t, mutualPairsHold);
  std::vector<std::size_t> disagreeing;  // clusters of A
  for (std::size_t k = 0; k < aTracks.size(); ++k) {
    if (!mutualPartner(aTracks, bTracks, k)) continue;
    const Eigen::Vector3f sum = aTracks[k].motion.translation +
                                bTracks[static_cast<std::size_t>(aTracks[k].partner)].motion.translation;
    if (sum.norm() > t.min_inlier_distance) disagreeing.push_back(k);
  }
  tbb::parallel_for(std::size_t{0}, disagreeing.size(), [&](std::size_t n) {
    const std::size_t k = disagreeing[n];
    const auto j = static_cast<std::size_t>(aTracks[k].partner);
    const Registration forward(a.cloud, a.clusters[k], b.cloud, b.clusters[j],
                               inlierDistanceOf(a, a.clusters[k], aTracks[k].centroid, t), t);
    const Registration backward(b.cloud, b.clusters[j], a.cloud, a.clusters[k],
                                inlierDistanceOf(b, b.clusters[j], bTracks[j].centroid, t), t);
    // One rigid motion explains both frames: each side's answer is refined on both, the one that
    // aligns more of the two clusters' points together wins, and it must beat staying put as a
    // registration's shift must (beatsStaying).
    const ClusterMotion stillForward = forward.scored(Eigen::Vector3f::Zero());
    const ClusterMotion stillBackward = backward.scored(Eigen::Vector3f::Zero());
    const double stillShare = (stillForward.inlier_share + stillBackward.inlier_share) / 2;
    const double stillRmse = (stillForward.rmse + stillBackward.rmse) / 2;
    double bestShare = -1, bestRmse = 0;
    ClusterMotion bestForward = stillForward, bestBackward = stillBackward;
    for (const Eigen::Vector3f& motion :
         {Eigen::Vector3f(aTracks[k].motion.translation), Eigen::Vector3f(-bTracks[j].motion.translation)}) {
      if (motion.isZero()) continue;
      const ClusterMotion there = forward.alignedFrom(motion);
      const ClusterMotion back = backward.alignedFrom(-there.translation);
      const double share = (there.inlier_share + back.inlier_share) / 2;
      if (share > bestShare)
        bestShare = share, bestRmse = (there.rmse + back.rmse) / 2, bestForward = there, bestBackward = back;
    }
    if (!beatsStaying(bestShare, bestRmse, stillShare, stillRmse, t.min_gain))
      bestForward = stillForward, bestBackward = stillBackward;
    // Where each registration settles from no shift stays as it was: the transform's error.
    bestForward.settled = aTracks[k].motion.settled;
    bestBackward.settled = bTracks[j].motion.settled;
    aTracks[k].motion = bestForward;
    bTracks[j].motion = bestBackward;
  });
}

bool mutualPartner(const std::vector<ClusterTrack>& self, const std::vector<ClusterTrack>& other,
                   std::size_t k) {
  const int j = self[k].partner;
  return j >= 0 && other[static_cast<std::size_t>(j)].partner == static_cast<int>(k);
}

BackgroundMotion backgroundMotion(const std::vector<ClusterTrack>& a, const std::vector<ClusterTrack>& b) {
  std::vector<Eigen::Vector2f> shifts;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (mutualPartner(a, b, k)) shifts.push_back(a[k].motion.translation.head<2>());
  for (std::size_t k = 0; k < b.size(); ++k)
    if (mutualPartner(b, a, k)) shifts.push_back(-b[k].motion.translation.head<2>());
  BackgroundMotion m;
  if (shifts.empty()) return m;
  auto median = [](std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<float> values(shifts.size());
  for (int d = 0; d < 2; ++d) {
    for (std::size_t i = 0; i < shifts.size(); ++i) values[i] = shifts[i][d];
    m.shift[d] = median(values);
  }
  for (std::size_t i = 0; i < shifts.size(); ++i) values[i] = (shifts[i] - m.shift).norm();
  m.spread = median(values);
  return m;
}

Eigen::Matrix4d backgroundCorrection(const std::vector<ClusterTrack>& a, const std::vector<ClusterTrack>& b,
                                     double scale) {
  // Where each such cluster of A is in B (in A's frame, `from`) and where it is in A (`to`).
  std::vector<Eigen::Vector2d> from, to;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!mutualPartner(a, b, k)) continue;
    const Eigen::Vector2d forward = a[k].motion.settled.head<2>().cast<double>();
    const Eigen::Vector2d backward =
        b[static_cast<std::size_t>(a[k].partner)].motion.settled.head<2>().cast<double>();
    if ((forward + backward).norm() > std::max(0.5 * forward.norm(), scale)) continue;
    to.push_back(a[k].centroid.head<2>().cast<double>());
    from.push_back(to.back() + forward);
  }
  Eigen::Matrix4d correction = Eigen::Matrix4d::Identity();
  if (from.size() < 3) return correction;
  // Start from the median shift, then reweight: clusters far from the fit (movers) fade out.
  std::vector<double> dx, dy;
  for (std::size_t i = 0; i < from.size(); ++i)
    dx.push_back(to[i].x() - from[i].x()), dy.push_back(to[i].y() - from[i].y());
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  Eigen::Rotation2Dd rotation(0.0);
  Eigen::Vector2d shift(median(dx), median(dy));
  for (int iteration = 0; iteration < 10; ++iteration) {
    // Annealed: wide first to settle among the clusters, then tighter to leave the movers out.
    const double width = scale * std::max(0.25, std::pow(0.7, iteration));
    double total = 0;
    Eigen::Vector2d meanFrom = Eigen::Vector2d::Zero(), meanTo = Eigen::Vector2d::Zero();
    std::vector<double> w(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) {
      const double r2 = (rotation * from[i] + shift - to[i]).squaredNorm();
      w[i] = width * width / (width * width + r2);  // Geman-McClure
      total += w[i];
      meanFrom += w[i] * from[i];
      meanTo += w[i] * to[i];
    }
    meanFrom /= total;
    meanTo /= total;
    double sin = 0, cos = 0;
    for (std::size_t i = 0; i < from.size(); ++i) {
      const Eigen::Vector2d p = from[i] - meanFrom, q = to[i] - meanTo;
      cos += w[i] * p.dot(q);
      sin += w[i] * (p.x() * q.y() - p.y() * q.x());
    }
    // Too few clusters to tell a turn from noise: the shift alone.
    if (from.size() >= 8) rotation = Eigen::Rotation2Dd(std::atan2(sin, cos));
    shift = meanTo - rotation * meanFrom;
  }
  correction.topLeftCorner<2, 2>() = rotation.toRotationMatrix();
  correction.block<2, 1>(0, 3) = shift;
  return correction;
}

SweptPoints sweptPoints(const Cloud& cloud, const Indices& members, const std::vector<Evidence>& evidence,
                        const std::vector<Evidence>& fineEvidence, const Indices& carried,
                        const Eigen::Vector3f& translation, const Eigen::Vector3f& slide, float coverage,
                        float tolerance, const Cloud& otherCloud, const PointIndex& otherPoints,
                        const std::function<double(int, const Eigen::Vector3f&)>& standsThere) {
  SweptPoints swept;
  const bool slides = !fineEvidence.empty();
  if (translation.norm() <= tolerance && !slides) return swept;
  // The carried points where they are, asked about a place moved back by the shift: the same as
  // asking the moved points about the place.
  const PointIndex index(cloud, carried);
  const auto nearMoved = [&](const Eigen::Vector3f& q, const Eigen::Vector3f& shift, float within) {
    return index.nearestWithin(q - shift, within);
  };
  for (std::size_t k = 0; k < members.size(); ++k) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(members[k])].getVector3fMap();
    // Left by less than the tolerance: only the slide's trailing places, judged at the coverage.
    const bool withinTolerance = nearMoved(p, translation, tolerance).index >= 0;
    if (withinTolerance && (!slides || nearMoved(p, slide, coverage).index >= 0)) continue;
    const Evidence e = withinTolerance ? fineEvidence[k] : evidence[k];
    const float within = withinTolerance ? coverage : tolerance;
    if (e != Evidence::Matched && e != Evidence::Vacated) continue;
    if (e == Evidence::Matched) {
      const PointIndex::Neighbour seen = otherPoints.nearestWithin(p, within);
      if (seen.index >= 0) {
        const Eigen::Vector3f q = otherCloud[static_cast<std::size_t>(seen.index)].getVector3fMap();
        const PointIndex::Neighbour movedNear = nearMoved(q, translation, within);
        if (movedNear.index >= 0 && movedNear.distance2 < seen.distance2) continue;
        swept.held += standsThere(seen.index, p);
      }
    }
    ++swept.observed;
    swept.vacated += e == Evidence::Vacated;
  }
  return swept;
}

}  // namespace dor
