#include <iomanip>
#include <iostream>
#include <memory>

#include "Commands.hpp"
#include "SequenceOptions.hpp"
#include "dor/core/Evaluation.hpp"
#include "dor/core/MapEvaluation.hpp"
#include "dor/core/PointCloudIO.hpp"
#include "dor/core/SequenceCleaner.hpp"

namespace {

struct EvalArgs {
  std::string labels, gt, points;
  std::string map;
  SequenceOptions sequence;
};

void evaluatePair(const EvalArgs& args) {
  if (args.labels.empty() || args.gt.empty())
    throw std::runtime_error("give --labels and --gt, or --map OUT --kitti SEQ");
  const auto labels = dor::readLabels(args.labels);
  const auto truth = dor::readSemanticKittiLabels(args.gt);
  if (labels.size() != truth.size())
    throw std::runtime_error(args.labels + ": " + std::to_string(labels.size()) + " labels, but " + args.gt +
                             " has " + std::to_string(truth.size()));
  dor::Frame frame;
  if (!args.points.empty()) {
    frame = dor::readFrame(args.points);
    if (frame.size() != labels.size())
      throw std::runtime_error(args.points + ": " + std::to_string(frame.size()) + " points, but " +
                               std::to_string(labels.size()) + " labels");
  }
  const auto e = dor::evaluate(labels, truth, args.points.empty() ? nullptr : frame.cloud.get());
  std::cout << std::fixed << std::setprecision(2) << "SA " << e.sa << "  DA " << e.da << "  AA " << e.aa
            << "  IoU " << e.iou << "  objects " << e.objects_correct << "/" << e.objects << " ("
            << e.object_accuracy << "%)\n"
            << "static points " << e.gt_static << " (" << e.static_removed << " removed), dynamic points "
            << e.gt_dynamic << " (" << e.dynamic_found << " removed)\n";
}

// dor eval --map OUT: the map of a `dor clean` run against the sequence's ground truth.
void evaluateMap(const EvalArgs& args) {
  if (!args.labels.empty() || !args.gt.empty() || !args.points.empty())
    throw std::runtime_error("--map takes the sequence (--kitti), not --labels, --gt or --points");
  const auto options = dor::readCleanOptions(args.map);
  const auto sequence =
      (args.sequence.given() ? args.sequence : SequenceOptions::fromJson(options.input)).open();
  const auto e = dor::evaluateCleanedSequence(sequence, args.map);
  std::cout << std::fixed << std::setprecision(2) << "map (scans " << options.first << "-" << options.last
            << ", " << options.map_voxel << " m voxels): SA " << e.map.sa << "  DA " << e.map.da << "  AA "
            << e.map.aa << "\n"
            << "  static points " << e.map.gt_static << " (" << e.map.gt_static - e.map.static_kept
            << " removed), dynamic points " << e.map.gt_dynamic << " (" << e.map.dynamic_removed
            << " removed)\n"
            << "per scan (mean of " << e.scans.size() << "; DA of the " << e.scans_with_dynamic
            << " with dynamic points): SA " << e.mean_sa << "  DA " << e.mean_da << "  AA " << e.mean_aa
            << "\n";
}

}  // namespace

void addEvalCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("eval", "score labels, or a cleaned map, against SemanticKITTI ground truth");
  auto args = std::make_shared<EvalArgs>();
  cmd->add_option("--labels", args->labels, "labels_a.bin written by dor run");
  cmd->add_option("--gt", args->gt, "SemanticKITTI .label file of the same frame");
  cmd->add_option("--points", args->points, "the frame's points, to limit objects to 30 m");
  cmd->add_option("--map", args->map, "output folder of dor clean: score its map.pcd as a map cleaner's");
  args->sequence.addKittiOption(*cmd);
  cmd->callback([args] { args->map.empty() ? evaluatePair(*args) : evaluateMap(*args); });
}
