#include "dor/bag/PoseBuffer.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace dor::bag {

PoseBuffer::Edge& PoseBuffer::edge(const std::string& parent, const std::string& child) {
  auto& e = edges_[child];
  if (e.parent.empty()) e.parent = parent;
  if (e.parent != parent)
    throw std::runtime_error("frame '" + child + "' has two parents, '" + e.parent + "' and '" + parent +
                             "'");
  return e;
}

void PoseBuffer::addStatic(const std::string& parent, const std::string& child,
                           const Eigen::Isometry3d& childToParent) {
  edge(parent, child).fixed = childToParent;
}

void PoseBuffer::addSample(const std::string& parent, const std::string& child, double time,
                           const Eigen::Isometry3d& childToParent) {
  auto& samples = edge(parent, child).samples;
  const Sample s{time, childToParent.translation(), Eigen::Quaterniond(childToParent.rotation())};
  // Bags are read in time order, so this is nearly always an append.
  const auto at = std::upper_bound(samples.begin(), samples.end(), time,
                                   [](double t, const Sample& other) { return t < other.time; });
  samples.insert(at, s);
}

std::optional<Eigen::Isometry3d> PoseBuffer::interpolate(const std::vector<Sample>& samples, double time) {
  if (samples.empty() || time < samples.front().time || time > samples.back().time) return std::nullopt;
  auto after = std::lower_bound(samples.begin(), samples.end(), time,
                                [](const Sample& s, double t) { return s.time < t; });
  const Sample& b = *after;
  const Sample& a = after == samples.begin() ? b : *(after - 1);
  const double w = b.time > a.time ? (time - a.time) / (b.time - a.time) : 0.0;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = a.rotation.slerp(w, b.rotation).normalized().toRotationMatrix();
  out.translation() = (1 - w) * a.translation + w * b.translation;
  return out;
}

std::optional<Eigen::Isometry3d> PoseBuffer::poseOf(const std::string& frame, double time) const {
  if (!has(frame)) return std::nullopt;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::set<std::string> seen;
  for (std::string f = frame; edges_.count(f); f = edges_.at(f).parent) {
    if (!seen.insert(f).second) return std::nullopt;  // a cycle: no root
    const Edge& e = edges_.at(f);
    const auto step = e.fixed ? e.fixed : interpolate(e.samples, time);
    if (!step) return std::nullopt;
    pose = *step * pose;
  }
  return pose;
}

}  // namespace dor::bag
