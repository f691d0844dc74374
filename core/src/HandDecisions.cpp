#include "dor/core/HandDecisions.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unordered_map>

#include "dor/core/JsonInteger.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/Report.hpp"

namespace dor {
namespace {

constexpr const char* kFormat = "dor-hand-decisions";

const Cluster* clusterById(const PipelineResult& result, int id) {
  const auto it = std::find_if(result.clusters.begin(), result.clusters.end(),
                               [&](const Cluster& c) { return c.id == id; });
  return it == result.clusters.end() ? nullptr : &*it;
}

}  // namespace

HandDecision handDecisionFor(const Cluster& c, bool dynamic) {
  HandDecision d{c.frame, c.indices, dynamic};
  std::sort(d.indices.begin(), d.indices.end());
  return d;
}

int findDecidedCluster(const PipelineResult& result, const HandDecision& decision, double minOverlap) {
  const FrameLabels& frame = decision.frame == 0 ? result.a : result.b;
  std::unordered_map<int, std::size_t> shared;  // cluster id -> points in common
  for (int i : decision.indices)
    if (i >= 0 && static_cast<std::size_t>(i) < frame.cluster.size() &&
        frame.cluster[static_cast<std::size_t>(i)] >= 0)
      ++shared[frame.cluster[static_cast<std::size_t>(i)]];
  int best = -1;
  double bestOverlap = 0;
  for (const auto& [id, common] : shared) {
    const Cluster* c = clusterById(result, id);
    if (!c || c->frame != decision.frame) continue;
    const double overlap = static_cast<double>(common) /
                           static_cast<double>(decision.indices.size() + c->indices.size() - common);
    if (overlap > bestOverlap || (overlap == bestOverlap && id < best)) {
      best = id;
      bestOverlap = overlap;
    }
  }
  return bestOverlap >= minOverlap ? best : -1;
}

std::vector<int> applyHandDecisions(PipelineResult& result, const std::vector<HandDecision>& decisions) {
  std::vector<int> found(decisions.size(), -1);
  for (std::size_t k = 0; k < decisions.size(); ++k) found[k] = findDecidedCluster(result, decisions[k]);
  for (const bool parts : {false, true})
    for (std::size_t k = 0; k < decisions.size(); ++k) {
      const Cluster* c = found[k] < 0 ? nullptr : clusterById(result, found[k]);
      if (c && (c->part_of >= 0) == parts) overrideClusterDecision(result, c->id, decisions[k].dynamic);
    }
  return found;
}

nlohmann::json handDecisionsToJson(const std::vector<HandDecision>& decisions, const std::string& inputA,
                                   const std::string& inputB) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : decisions)
    list.push_back({{"frame", d.frame == 0 ? "A" : "B"},
                    {"decision", d.dynamic ? "dynamic" : "static"},
                    {"points", d.indices}});
  return {
      {"format", kFormat}, {"version", 1}, {"inputs", {{"a", inputA}, {"b", inputB}}}, {"decisions", list}};
}

HandDecisionFile handDecisionsFromJson(const nlohmann::json& json) {
  if (!json.is_object() || json.value("format", std::string()) != kFormat)
    throw std::invalid_argument(std::string("not a hand decision file (\"format\": \"") + kFormat +
                                "\" missing)");
  if (!json.contains("version") || !json.at("version").is_number_integer() || json.at("version") != 1)
    throw std::invalid_argument("unsupported version (this dor reads 1)");
  HandDecisionFile file;
  if (json.contains("inputs") && json.at("inputs").is_object()) {
    file.input_a = json.at("inputs").value("a", std::string());
    file.input_b = json.at("inputs").value("b", std::string());
  }
  if (!json.contains("decisions") || !json.at("decisions").is_array())
    throw std::invalid_argument("\"decisions\" must be a list");
  int n = 0;
  for (const auto& entry : json.at("decisions")) {
    const std::string where = "decision " + std::to_string(n++);
    try {
      HandDecision d;
      const auto frame = entry.at("frame").get<std::string>();
      const auto decision = entry.at("decision").get<std::string>();
      if (frame != "A" && frame != "B") throw std::invalid_argument("\"frame\" must be \"A\" or \"B\"");
      if (decision != "dynamic" && decision != "static")
        throw std::invalid_argument("\"decision\" must be \"dynamic\" or \"static\"");
      d.frame = frame == "A" ? 0 : 1;
      d.dynamic = decision == "dynamic";
      d.indices = integersFrom<int>(entry.at("points"), "\"points\"");
      if (d.indices.empty()) throw std::invalid_argument("\"points\" is empty");
      if (*std::min_element(d.indices.begin(), d.indices.end()) < 0)
        throw std::invalid_argument("\"points\" holds a negative index");
      std::sort(d.indices.begin(), d.indices.end());
      file.decisions.push_back(std::move(d));
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(where + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
  }
  return file;
}

void writeHandDecisionsFile(const std::string& path, const std::vector<HandDecision>& decisions,
                            const std::string& inputA, const std::string& inputB) {
  // One decision a line: a list of point indices, indented one a line, would run to pages.
  const nlohmann::json json = handDecisionsToJson(decisions, inputA, inputB);
  std::string text = "{\n";
  for (const char* key : {"format", "version", "inputs"})
    text += std::string("  \"") + key + "\": " + json.at(key).dump() + ",\n";
  text += "  \"decisions\": [";
  const auto& list = json.at("decisions");
  for (std::size_t k = 0; k < list.size(); ++k) text += (k ? ",\n    " : "\n    ") + list[k].dump();
  text += list.empty() ? "]\n}\n" : "\n  ]\n}\n";
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

HandDecisionFile loadHandDecisionsFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open hand decision file");
  nlohmann::json json;
  try {
    in >> json;
    return handDecisionsFromJson(json);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": invalid JSON: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace dor
