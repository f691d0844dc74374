#pragma once

#include <string>
#include <vector>

#include "dor/core/Params.hpp"

// How the parameter panel presents each pipeline parameter. The core owns the parameters and
// their valid ranges (dor::paramInfos()); this table adds what only a GUI needs: a label, a
// slider range narrower than the valid one, a step, decimals, a log scale. A parameter the
// table does not know is shown with the core's range, so new parameters appear by themselves.
namespace dor::ui {

struct ParamUi {
  std::string key;    // "cluster.tolerance"
  std::string group;  // "cluster"; "" for top-level keys
  std::string label;  // "tolerance"
  ParamInfo::Type type = ParamInfo::Type::Double;
  double min = 0, max = 1;            // slider range, inside the core's valid range
  double validMin = 0, validMax = 1;  // the core's range, for typed values
  double step = 0.01;
  int decimals = 2;
  std::string unit;
  bool logScale = false;  // slider moves in equal ratios (wide ranges such as point counts)
  std::string tooltip;
};

// Every parameter of dor::paramInfos(), in its order, with the UI table applied.
std::vector<ParamUi> paramUiList();
ParamUi paramUi(const ParamInfo& info);
// "outliers" -> "kNN outliers"; unknown groups are returned as they are.
std::string groupTitle(const std::string& group);

// Slider position <-> value for a slider of `ticks` steps.
int sliderPosition(const ParamUi& p, double value, int ticks);
double sliderValue(const ParamUi& p, int position, int ticks);

}  // namespace dor::ui
