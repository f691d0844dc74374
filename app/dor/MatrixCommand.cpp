// dor matrix: the pipeline scored on generated scenes of every sensor profile, traffic case and
// pose noise level (see docs/matrix.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "Commands.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/sim/Matrix.hpp"
#include "dor/sim/Scenarios.hpp"
#include "dor/sim/SensorProfile.hpp"

namespace {

struct MatrixOptions {
  std::vector<std::string> sensors, cases, noises, sets;
  std::string seeds;
  std::vector<double> gaps;
  std::string params_file;
  bool quick = false, list = false, sensitivity = false;
  std::vector<std::string> groups = {"change", "decision"};
  std::vector<double> factors = {0.8, 1.2};
  std::string out, json;
  int worst = 10;
};

std::vector<uint32_t> parseSeeds(const std::string& text, std::string& label) {
  if (text == "tuning" || text == "report") {
    label = text + " seeds";
    return text == "tuning" ? dor::sim::tuningSeeds() : dor::sim::reportSeeds();
  }
  std::vector<uint32_t> seeds;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    unsigned long value = 0;
    try {
      value = std::stoul(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw std::invalid_argument("--seeds: expected tuning, report or numbers, got '" + text + "'");
    seeds.push_back(static_cast<uint32_t>(value));
  }
  label = "seeds " + text;
  return seeds;
}

dor::sim::MatrixSpec toSpec(const MatrixOptions& o, std::string& seeds_label) {
  dor::sim::MatrixSpec spec = o.quick ? dor::sim::MatrixSpec::quick() : dor::sim::MatrixSpec::full();
  seeds_label = o.quick ? "quick" : "tuning seeds";
  if (!o.sensors.empty()) spec.sensors = o.sensors;
  if (!o.cases.empty()) spec.cases = o.cases;
  if (!o.noises.empty()) spec.noises = o.noises;
  if (!o.seeds.empty()) spec.seeds = parseSeeds(o.seeds, seeds_label);
  if (!o.gaps.empty()) spec.gaps = o.gaps;
  if (!o.params_file.empty()) spec.params = dor::loadParamsFile(o.params_file);
  for (const auto& item : o.sets) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--set: expected KEY=VALUE, got '" + item + "'");
    const std::string key = item.substr(0, eq), text = item.substr(eq + 1);
    double value = 0;
    if (text == "true" || text == "false") {
      value = text == "true";
    } else {
      std::size_t used = 0;
      try {
        value = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size())
        throw std::invalid_argument("--set " + key + ": '" + text + "' is not a number");
    }
    dor::setParam(spec.params, key, value);  // throws naming an unknown key
  }
  return spec;
}

std::string listing() {
  std::ostringstream s;
  s << "sensors:\n";
  for (const auto& p : dor::sim::sensorProfiles())
    s << "  " << std::left << std::setw(22) << p.name << p.description << "\n";
  s << "cases:\n";
  for (const auto& c : dor::sim::scenarios())
    s << "  " << std::left << std::setw(22) << c.name << c.description << "\n";
  s << "pose noise:\n";
  for (const auto& n : dor::sim::poseNoiseLevels())
    s << "  " << std::left << std::setw(22) << n.name << n.translation << " m, " << n.rotation_deg
      << " deg\n";
  auto seeds = [](const std::vector<uint32_t>& v) {
    std::string out;
    for (const auto x : v) out += (out.empty() ? "" : ",") + std::to_string(x);
    return out;
  };
  s << "seeds: tuning " << seeds(dor::sim::tuningSeeds()) << ", report " << seeds(dor::sim::reportSeeds())
    << "\n";
  return s.str();
}

// Progress on stderr: a line every 10 %, rewritten in place on a terminal.
dor::sim::MatrixProgress progressPrinter() {
  auto mutex = std::make_shared<std::mutex>();
  auto last = std::make_shared<std::size_t>(0);
  const bool terminal = isatty(STDERR_FILENO);
  return [mutex, last, terminal](std::size_t done, std::size_t total) {
    std::lock_guard<std::mutex> lock(*mutex);
    const std::size_t tenth = 10 * done / total;
    if (!terminal && tenth == *last && done != total) return;
    *last = tenth;
    std::cerr << "dor matrix: " << done << " of " << total << " runs"
              << (terminal && done != total ? "\r" : "\n") << std::flush;
  };
}

void write(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text;
    return;
  }
  dor::writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

void run(const MatrixOptions& o) {
  if (o.list) {
    std::cout << listing();
    return;
  }
  std::string seeds_label;
  const dor::sim::MatrixSpec spec = toSpec(o, seeds_label);
  if (o.sensitivity) {
    const auto result = dor::sim::runSensitivity(spec, o.groups, o.factors, progressPrinter());
    write(o.out, "# DOR parameter sensitivity (" + seeds_label + ")\n\n" +
                     dor::sim::sensitivityMarkdown(spec, result));
    return;
  }
  const auto result = dor::sim::runMatrix(spec, progressPrinter());
  write(o.out, "# DOR scenario matrix (" + seeds_label +
                   ")\n\nWritten by `dor matrix`; `scripts/matrix.sh` regenerates it on the report seeds. "
                   "`dor matrix --list` lists the sensors, cases and noise levels.\n\n" +
                   dor::sim::matrixMarkdown(result, o.worst));
  if (!o.json.empty()) write(o.json, dor::sim::matrixJson(result).dump(1) + "\n");
  const auto overall = dor::sim::summarize(result);
  std::cerr << std::fixed << std::setprecision(2) << "dor matrix: " << result.runs.size() << " runs in "
            << result.wall_seconds << " s; overall SA " << overall.sa << ", DA " << overall.da << ", objects "
            << overall.object_accuracy << " %\n";
}

}  // namespace

void addMatrixCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("matrix",
                         "score the pipeline on generated scenes: every sensor x traffic case x pose noise, "
                         "over seeds and frame gaps");
  auto o = std::make_shared<MatrixOptions>();
  cmd->add_flag("--list", o->list, "list the sensors, cases, pose noise levels and seed sets");
  cmd->add_flag("--quick", o->quick, "a few cells (2 sensors, 3 cases, no pose noise, 1 seed, gap 0.1 s)");
  cmd->add_option("--sensors", o->sensors, "sensor profiles (default: all)")->delimiter(',');
  cmd->add_option("--cases", o->cases, "traffic cases (default: all)")->delimiter(',');
  cmd->add_option("--noise", o->noises, "pose noise levels (default: all)")->delimiter(',');
  cmd->add_option("--seeds", o->seeds, "tuning (default), report, or a list of numbers");
  cmd->add_option("--gaps", o->gaps, "time between the frames (s, default 0.1,0.3,0.5)")->delimiter(',');
  cmd->add_option("--params", o->params_file, "parameter JSON (see `dor params`)");
  cmd->add_option("--set", o->sets, "override one parameter: KEY=VALUE (repeatable)");
  cmd->add_option("--out", o->out, "Markdown table (default: standard output)");
  cmd->add_option("--json", o->json, "every run's numbers and objects, as JSON");
  cmd->add_option("--worst", o->worst, "worst cells listed by DA and by SA")->capture_default_str();
  cmd->add_flag(
      "--sensitivity", o->sensitivity,
      "re-run the matrix with each numeric parameter of --groups at each of --factors times its value");
  cmd->add_option("--groups", o->groups, "parameter groups for --sensitivity")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--factors", o->factors, "factors for --sensitivity")
      ->delimiter(',')
      ->capture_default_str();
  cmd->callback([o] {
    try {
      run(*o);
    } catch (const std::exception& e) {
      std::cerr << "dor matrix: error: " << e.what() << std::endl;
      throw CLI::RuntimeError(2);
    }
  });
}
