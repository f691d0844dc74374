// DOR side by side with the paper's pipeline written with PCL's classes and, where Open3D is
// installed, the same steps with Open3D: the same inputs and parameters in one process. Per input
// and method: each stage's median time, the total's median and min-max over the runs after a
// warm-up, its ratio to DOR's default, the process's CPU time, peak resident memory and SA / DA
// on frame A. Writes a Markdown table (stdout, or --out FILE); asserts nothing.
//   dor_compare_bench [--runs N] [--out FILE] [--data DIR] [--inputs kitti,demo,30k,120k,500k,2m]
//                     [--methods dor,dor-paper,pcl,open3d] [--budget SECONDS]
// --budget (default 600) caps the time of one method's runs on one input: a method whose warm-up
// shows that `runs` runs would take longer runs fewer times (at least once), said in the table.
#include <malloc.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "Reference.hpp"
#include "dor/core/Evaluation.hpp"
#include "dor/core/Inputs.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Presets.hpp"
#include "dor/sim/Sequence.hpp"

namespace {

using dor::bench::MethodResult;

struct Input {
  std::string name;
  dor::FramePair pair;
  std::vector<std::uint32_t> truthA;  // SemanticKITTI labels of A; empty: not scored
};

struct Method {
  std::string key, name;
  std::function<MethodResult(const dor::FramePair&)> run;
};

MethodResult fromPipeline(const dor::PipelineResult& r) {
  MethodResult m;
  m.labels = {r.a.labels, r.b.labels};
  for (const auto& s : r.stages) m.stages.push_back({s.name, s.ms});
  return m;
}

// Resident memory in MB: the peak since the last reset (VmHWM) or the current (VmRSS).
double residentMb(const char* field) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind(field, 0) == 0) return std::stod(line.substr(std::string(field).size())) / 1024.0;
  return 0;
}

// Returns freed heap to the system and restarts the peak from the current resident size, so that
// each method's peak is its own (plus the inputs and the program).
void resetPeak() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Figures {
  std::string method;
  std::vector<std::string> stageNames;
  std::vector<std::vector<double>> stageMs;  // per stage, per run
  std::vector<double> total, cpu;            // per run, ms
  double peakMb = 0;
  dor::Evaluation score;
  bool scored = false;
};

// `runs` runs after a warm-up; fewer (at least one) where that many would take longer than
// `budget` seconds, as the references do on the largest pairs.
Figures measure(const Method& method, const Input& input, int runs, double budget) {
  Figures f;
  f.method = method.name;
  resetPeak();
  const auto start = std::chrono::steady_clock::now();
  MethodResult last = method.run(input.pair);  // warm-up
  const double warmup = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  runs = std::clamp(static_cast<int>(budget / warmup), 1, runs);
  for (const auto& s : last.stages) f.stageNames.push_back(s.name);
  f.stageMs.resize(f.stageNames.size());
  for (int r = 0; r < runs; ++r) {
    const std::clock_t cpu = std::clock();
    last = method.run(input.pair);
    f.cpu.push_back(1000.0 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC);
    double total = 0;
    for (std::size_t s = 0; s < last.stages.size() && s < f.stageMs.size(); ++s)
      f.stageMs[s].push_back(last.stages[s].ms), total += last.stages[s].ms;
    f.total.push_back(total);
  }
  f.peakMb = residentMb("VmHWM:");
  if (!input.truthA.empty() && input.truthA.size() == last.labels[0].size()) {
    f.score = dor::evaluate(last.labels[0], input.truthA, input.pair.a.cloud.get());
    f.scored = true;
  }
  return f;
}

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// Milliseconds with the precision that matters at their size.
std::string ms(double v) {
  return fixed(v, v < 10 ? 1 : 0);
}

std::string thousands(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

void table(std::ostream& out, const Input& input, const std::vector<Figures>& all, int runs) {
  out << "\n### " << input.name << " (" << thousands(input.pair.a.size()) << " / "
      << thousands(input.pair.b.size()) << " points)\n\n";
  const std::vector<std::string>& stages = all.front().stageNames;
  out << "| method | total ms, median (min–max) | × DOR default | CPU ms |";
  for (const auto& s : stages) out << " " << s << " |";
  out << " peak RSS MB | SA / DA (A) |\n|---|---|---|---|";
  for (std::size_t s = 0; s < stages.size(); ++s) out << "---|";
  out << "---|---|\n";
  double dor = 0;
  for (const auto& f : all)
    if (f.method == "DOR default") dor = median(f.total);
  for (const auto& f : all) {
    const double total = median(f.total);
    const std::string fewer =
        static_cast<int>(f.total.size()) < runs ? " (" + std::to_string(f.total.size()) + " runs)" : "";
    out << "| " << f.method << fewer << " | " << ms(total) << " ("
        << ms(*std::min_element(f.total.begin(), f.total.end())) << "–"
        << ms(*std::max_element(f.total.begin(), f.total.end())) << ") | "
        << (dor > 0 ? fixed(total / dor, total / dor < 10 ? 2 : 1) : "–") << " | " << ms(median(f.cpu))
        << " |";
    for (const auto& s : f.stageMs) out << " " << ms(median(s)) << " |";
    out << " " << fixed(f.peakMb, 0) << " | "
        << (f.scored ? fixed(f.score.sa, 2) + " / " + fixed(f.score.da, 2) : std::string("–")) << " |\n";
  }
  out << "\n"
      << runs
      << " runs after a warm-up (fewer where noted); × DOR default: the median total over DOR "
         "default's.\n";
}

Input generated(const std::string& name, std::uint32_t seed, double scale) {
  dor::sim::SceneConfig config;
  config.seed = seed;
  config.lidar.points_scale = scale;
  auto sequence = dor::sim::generateSequence(config);
  Input in{name, {}, sequence.frames[0].labels};
  in.pair.a = sequence.frames[0].frame;
  in.pair.b = sequence.frames[1].frame;
  in.pair.b_to_a = sequence.transformBToA(0, 1);
  return in;
}

bool wanted(const std::string& list, const std::string& key) {
  std::stringstream items(list);
  for (std::string item; std::getline(items, item, ',');)
    if (item == key) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  double budget = 600;
  std::string outPath, data = DOR_SHARED_DATA, inputs = "kitti,demo,30k,120k,500k,2m",
                       methodKeys = "dor,dor-paper,pcl,open3d";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool hasValue = i + 1 < argc;
    if (arg == "--runs" && hasValue)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--out" && hasValue)
      outPath = argv[++i];
    else if (arg == "--data" && hasValue)
      data = argv[++i];
    else if (arg == "--inputs" && hasValue)
      inputs = argv[++i];
    else if (arg == "--methods" && hasValue)
      methodKeys = argv[++i];
    else if (arg == "--budget" && hasValue)
      budget = std::atof(argv[++i]);
    else {
      std::cerr << "usage: dor_compare_bench [--runs N] [--out FILE] [--data DIR] [--inputs "
                   "kitti,demo,30k,120k,500k,2m] [--methods dor,dor-paper,pcl,open3d] [--budget SECONDS]\n";
      return 2;
    }
  }
  const dor::PipelineParams defaults;
  const dor::PipelineParams paper = dor::loadPreset("paper-faithful");
  std::vector<Method> methods = {
      {"dor", "DOR default",
       [&](const dor::FramePair& p) { return fromPipeline(dor::runPipeline(p, defaults)); }},
      {"dor-paper", "DOR paper-faithful",
       [&](const dor::FramePair& p) { return fromPipeline(dor::runPipeline(p, paper)); }},
      {"pcl", "PCL classes (paper)",
       [&](const dor::FramePair& p) { return dor::bench::runPclReference(p, defaults); }},
  };
#ifdef DOR_HAVE_OPEN3D
  methods.push_back({"open3d", "Open3D 0.16",
                     [&](const dor::FramePair& p) { return dor::bench::runOpen3dReference(p, defaults); }});
#endif

  // Each input is made when its turn comes, so that only one pair is in memory.
  std::vector<std::pair<std::string, std::function<Input()>>> makers;
  const std::string kitti = data + "/kitti-odometry/sequences/00";
  if (wanted(inputs, "kitti")) {
    if (std::filesystem::exists(kitti + "/velodyne/000001.bin"))
      makers.emplace_back("kitti", [&] {
        dor::InputSpec spec;
        spec.kitti = kitti;
        return Input{"KITTI 00, scans 0→1", dor::loadFramePair(spec),
                     dor::readSemanticKittiLabels(kitti + "/labels/000000.label")};
      });
    else
      std::cerr << "dor_compare_bench: KITTI skipped, no scans at " << kitti << "\n";
  }
  if (wanted(inputs, "demo"))
    makers.emplace_back("demo", [] { return generated("demo pair (dor demo)", 1, 1.0); });
  for (const auto& [key, scale] :
       std::vector<std::pair<std::string, double>>{{"30k", 0.25}, {"120k", 1.0}, {"500k", 4.0}, {"2m", 16.0}})
    if (wanted(inputs, key))
      makers.emplace_back(key, [key = key, scale = scale] {
        return generated("generated, seed 2, points × " + fixed(scale, 2), 2, scale);
      });

  std::ostringstream md;
  char host[256] = "?";
  gethostname(host, sizeof host);
  double load[1] = {0};
  getloadavg(load, 1);
  md << "## DOR, PCL and Open3D side by side\n\n"
     << "`dor_compare_bench --runs " << runs << "` on " << host << ": "
     << tbb::this_task_arena::max_concurrency() << " threads, load average " << fixed(load[0], 1)
     << " at the start. Times are the sum of the stages "
     << "(inputs read and converted before); CPU ms is the process's CPU time per run (all threads); peak "
        "RSS is the process's, inputs included; SA / DA on frame A as `dor eval` scores it.\n";
  std::cout << md.str() << std::flush;
  for (const auto& [key, make] : makers) {
    const Input input = make();
    std::vector<Figures> all;
    for (const Method& m : methods) {
      if (!wanted(methodKeys, m.key)) continue;
      std::cerr << "dor_compare_bench: " << input.name << ": " << m.name << "\n";
      all.push_back(measure(m, input, runs, budget));
    }
    if (all.empty()) continue;
    std::ostringstream part;
    table(part, input, all, runs);
    std::cout << part.str() << std::flush;
    md << part.str();
  }
  if (!outPath.empty()) {
    dor::writeFileAtomically(outPath, [&](std::ostream& out) { out << md.str(); });
    std::cerr << "dor_compare_bench: wrote " << outPath << "\n";
  }
  return 0;
}
