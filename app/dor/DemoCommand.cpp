#include "Commands.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dor/sim/KittiWriter.hpp"
#include "dor/sim/Scenarios.hpp"
#include "dor/sim/Sequence.hpp"

namespace {

struct DemoOptions {
  std::string out;
  uint32_t seed = 1;
  int beams = 64;
  double points_scale = 1.0;
  double gap = 0.1;
  std::string motion = "straight";
  int frames = 2;
  std::string sensor;  // a profile instead of --beams
  std::string scenario;
};

dor::sim::SceneConfig toConfig(const DemoOptions& o) {
  if (o.out.empty()) throw std::invalid_argument("--out DIR is required");
  if (o.beams != 16 && o.beams != 64 && o.beams != 128)
    throw std::invalid_argument("--beams must be 16, 64 or 128, not " + std::to_string(o.beams));
  dor::sim::SceneConfig c;
  if (o.motion == "straight")
    c.motion = dor::sim::SceneConfig::Motion::Straight;
  else if (o.motion == "curve")
    c.motion = dor::sim::SceneConfig::Motion::Curve;
  else
    throw std::invalid_argument("--motion must be straight or curve, not '" + o.motion + "'");
  c.seed = o.seed;
  if (o.sensor.empty())
    c.lidar.beams = o.beams;
  else
    dor::sim::applyProfile(dor::sim::sensorProfile(o.sensor), c);
  c.lidar.points_scale = o.points_scale;
  for (auto& sensor : c.rig) sensor.lidar.points_scale = o.points_scale;
  c.gap = o.gap;
  c.frames = o.frames;
  dor::sim::validate(c);
  return c;
}

dor::sim::GeneratedSequence generate(const DemoOptions& o) {
  const dor::sim::SceneConfig config = toConfig(o);
  if (o.scenario.empty()) return dor::sim::generateSequence(config);
  dor::sim::SceneConfig c = config;
  dor::sim::Scene street = dor::sim::buildScenario(o.scenario, o.seed, c);
  std::vector<double> times;
  for (int i = 0; i < o.frames; ++i) times.push_back(i * o.gap);
  return dor::sim::generateSequence(c, std::move(street), times,
                                    o.scenario + " seed " + std::to_string(o.seed));
}

std::string summary(const dor::sim::GeneratedSequence& seq, const std::string& dir, const DemoOptions& o) {
  std::size_t lo = SIZE_MAX, hi = 0;
  for (const auto& f : seq.frames) {
    lo = std::min(lo, f.frame.size());
    hi = std::max(hi, f.frame.size());
  }
  std::ostringstream s;
  const auto& c = seq.config;
  s << "dor demo: wrote " << seq.frames.size() << " frames to " << dir << ": ";
  if (seq.frames.size() <= 4) {
    for (std::size_t i = 0; i < seq.frames.size(); ++i) s << (i ? " / " : "") << seq.frames[i].frame.size();
  } else {
    s << lo << ".." << hi;
  }
  s << " points per frame, " << seq.movingObjectCount() << " moving of " << seq.objects.size() << " objects ("
    << (o.scenario.empty() ? "demo street" : o.scenario) << ", seed " << c.seed << ", ";
  if (o.sensor.empty())
    s << c.lidar.beams << " beams";
  else
    s << o.sensor;
  s << ", scale " << c.lidar.points_scale << ", gap " << c.gap << " s, " << dor::sim::motionName(c.motion)
    << ")";
  return s.str();
}

std::string profileNames() {
  std::string out;
  for (const auto& p : dor::sim::sensorProfiles()) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo", "write the generated demo street scene, with ground truth, as a KITTI-style folder");
  auto opt = std::make_shared<DemoOptions>();
  cmd->add_option("--out", opt->out, "Output folder (created if missing)");
  cmd->add_option("--seed", opt->seed, "Scene seed")->capture_default_str();
  cmd->add_option("--beams", opt->beams, "LiDAR beams: 16, 64 or 128")->capture_default_str();
  cmd->add_option("--points-scale", opt->points_scale,
                  "Point density multiplier (0.25 ~ 30k, 16 ~ 2M points with 64 beams)")
      ->capture_default_str();
  cmd->add_option("--gap", opt->gap, "Time between frames (s)")->capture_default_str();
  cmd->add_option("--motion", opt->motion, "Ego motion: straight or curve")->capture_default_str();
  cmd->add_option("--frames", opt->frames, "Number of frames")->capture_default_str();
  cmd->add_option("--sensor", opt->sensor, "Sensor profile instead of --beams: " + profileNames());
  cmd->add_option("--case", opt->scenario,
                  "A traffic case of the scenario library instead of the demo street (its own ego motion; "
                  "see dor matrix --list)");
  cmd->callback([opt] {
    try {
      const auto seq = generate(*opt);
      dor::sim::writeKittiSequence(seq, opt->out);
      std::cout << summary(seq, opt->out, *opt) << std::endl;
    } catch (const std::exception& e) {
      std::cerr << "dor demo: error: " << e.what() << std::endl;
      throw CLI::RuntimeError(2);
    }
  });
}
