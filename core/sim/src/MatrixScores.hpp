#pragma once

// Pooling shared by the matrix runner and its reports.

#include <string>
#include <vector>

#include "dor/sim/Matrix.hpp"

namespace dor::sim {

struct MatrixCell {
  std::string sensor, scenario, noise;
  Score score;  // its runs pooled
  std::vector<const MatrixRun*> runs;
};
// In spec order; the runs point into `result`.
std::vector<MatrixCell> matrixCells(const MatrixResult& result);
// The mean over the scores of each figure, NaN ones left out.
Summary summarizeScores(const std::vector<const Score*>& scores);

}  // namespace dor::sim
