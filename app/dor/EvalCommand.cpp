#include <iomanip>
#include <iostream>
#include <memory>

#include "Commands.hpp"
#include "dor/core/Evaluation.hpp"
#include "dor/core/PointCloudIO.hpp"

void addEvalCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "score labels against SemanticKITTI ground truth");
  struct Args {
    std::string labels, gt, points;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--labels", args->labels, "labels_a.bin written by dor run")->required();
  cmd->add_option("--gt", args->gt, "SemanticKITTI .label file of the same frame")->required();
  cmd->add_option("--points", args->points, "the frame's points, to limit objects to 30 m");
  cmd->callback([args] {
    const auto labels = dor::readLabels(args->labels);
    const auto truth = dor::readSemanticKittiLabels(args->gt);
    if (labels.size() != truth.size())
      throw std::runtime_error(args->labels + ": " + std::to_string(labels.size()) + " labels, but " +
                               args->gt + " has " + std::to_string(truth.size()));
    dor::Frame frame;
    if (!args->points.empty()) {
      frame = dor::readFrame(args->points);
      if (frame.size() != labels.size())
        throw std::runtime_error(args->points + ": " + std::to_string(frame.size()) + " points, but " +
                                 std::to_string(labels.size()) + " labels");
    }
    const auto e = dor::evaluate(labels, truth, args->points.empty() ? nullptr : frame.cloud.get());
    std::cout << std::fixed << std::setprecision(2) << "SA " << e.sa << "  DA " << e.da << "  AA " << e.aa
              << "  IoU " << e.iou << "  objects " << e.objects_correct << "/" << e.objects << " ("
              << e.object_accuracy << "%)\n"
              << "static points " << e.gt_static << " (" << e.static_removed << " removed), dynamic points "
              << e.gt_dynamic << " (" << e.dynamic_found << " removed)\n";
  });
}
