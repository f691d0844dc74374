#pragma once

#include <CLI/CLI.hpp>

// Each `dor` subcommand registers itself; its callback does the work and throws
// std::runtime_error / std::invalid_argument with a message naming the file or key.
void addRunCommand(CLI::App& app);
void addEvalCommand(CLI::App& app);
void addCleanCommand(CLI::App& app);
void addParamsCommand(CLI::App& app);
void addDemoCommand(CLI::App& app);
void addMatrixCommand(CLI::App& app);
