// dor clean: every scan of a sequence cleaned with one set of parameters, and the static map.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "ParamOptions.hpp"
#include "SequenceOptions.hpp"
#include "dor/core/SequenceCleaner.hpp"

namespace {

struct CleanArgs {
  SequenceOptions input;
  ParamOptions parameters;
  std::string out, merge, shard = "0/1";
  std::size_t from = 0;
  std::optional<std::size_t> to;
  std::size_t gap = 1;
  double mapVoxel = 0.1;
  std::optional<double> mapVote, mapSeenThrough;  // defaults: dor::MergeOptions

  dor::MergeOptions mergeOptions() const {
    dor::MergeOptions m;
    if (mapVote) m.map_vote = *mapVote;
    if (mapSeenThrough) m.map_seen_through = *mapSeenThrough;
    return m;
  }
};

std::string clockTime(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  std::ostringstream out;
  if (s >= 3600) out << s / 3600 << ":" << std::setw(2) << std::setfill('0');
  out << (s % 3600) / 60 << ":" << std::setw(2) << std::setfill('0') << s % 60;
  return out.str();
}

// A progress bar with the time left on a terminal; one plain line per scan otherwise (logs).
class ProgressPrinter final : public dor::CleanObserver {
 public:
  ProgressPrinter() : terminal_(isatty(STDERR_FILENO) != 0), start_(Clock::now()) {}

  bool cancelRequested() const override { return interruptSignal() != 0; }
  // Ends the bar's line, so that a message after it starts on a line of its own.
  void endLine() const {
    if (terminal_) std::cerr << "\n";
  }

  void scanFinished(const dor::ScanRecord& record, bool skipped, std::size_t done,
                    std::size_t total) override {
    cleaned_ += !skipped;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    // Skipped scans cost nothing, so the rate comes from the cleaned ones.
    const double perScan = cleaned_ ? elapsed / static_cast<double>(cleaned_) : 0;
    const std::string left = cleaned_ ? clockTime(perScan * static_cast<double>(total - done)) + " left" : "";
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done / total);
      std::cerr << "\r[" << std::string(filled, '#') << std::string(kWidth - filled, ' ') << "] " << done
                << "/" << total << " scans, " << std::fixed << std::setprecision(2)
                << (perScan > 0 ? 1 / perScan : 0.0) << " scans/s, " << left << "   " << std::flush;
      if (done == total) std::cerr << "\n";
    } else {
      std::cerr << "dor clean: " << done << "/" << total << " scan " << record.name
                << (skipped ? " already complete" : " cleaned") << (left.empty() ? "" : ", " + left) << "\n";
    }
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool terminal_;
  Clock::time_point start_;
  std::size_t cleaned_ = 0;
};

void printThroughput(const dor::CleanSummary& summary, double seconds) {
  std::cout << "dor clean: " << summary.cleaned << " scans cleaned, " << summary.skipped
            << " already complete, in " << std::fixed << std::setprecision(1) << seconds << " s";
  if (summary.cleaned == 0) {
    std::cout << "\n";
    return;
  }
  std::cout << " (" << std::setprecision(2) << static_cast<double>(summary.cleaned) / seconds
            << " scans/s); mean per scan:";
  for (const auto& s : dor::sumStages(summary.records))
    std::cout << " " << s.name << " " << std::setprecision(1)
              << s.ms / static_cast<double>(summary.records.size()) << " ms";
  std::cout << "\n";
}

void merge(const std::string& out, const CleanArgs& args) {
  const auto options = dor::readCleanOptions(out);
  const auto input = SequenceOptions::fromJson(options.input);
  std::cerr << "dor clean: merging scans " << options.first << "-" << options.last << " into the maps\n";
  const auto summary = dor::mergeCleanedSequence(input.open(), out, args.mergeOptions());
  for (const auto& w : summary.warnings) std::cerr << "dor clean: warning: " << w << "\n";
  std::cout << "dor clean: merged " << summary.scans << " scans: map.pcd " << summary.map_points
            << " points (" << summary.voted_out << " voxels voted out, " << summary.seen_through
            << " seen through), dynamic_map.pcd " << summary.dynamic_map_points << " points, report.json in "
            << out << "\n";
}

void run(const CleanArgs& args) {
  if (!args.merge.empty()) {
    if (args.input.given() || !args.out.empty())
      throw std::runtime_error("--merge OUT takes no input or --out: the run's own are in OUT/clean.json");
    merge(args.merge, args);
    return;
  }
  const auto sequence = args.input.open();
  if (args.out.empty()) throw std::runtime_error("--out OUT is required");
  const auto params = args.parameters.params();
  dor::CleanOptions options;
  options.first = args.from;
  if (args.to) options.last = *args.to;
  options.gap = args.gap;
  options.map_voxel = args.mapVoxel;
  options.shard = dor::parseShard(args.shard);
  if (options.shard.count > 1 && (args.mapVote || args.mapSeenThrough))
    throw std::runtime_error(
        "--map-vote and --map-seen-through shape the map, which the merge builds: give them to dor clean "
        "--merge");
  options.input = args.input.toJson();

  ProgressPrinter progress;
  const auto start = std::chrono::steady_clock::now();
  dor::CleanSummary summary;
  try {
    summary = dor::cleanSequence(sequence, params, options, args.out, &progress);
  } catch (const dor::Cancelled&) {
    progress.endLine();
    std::cerr << "dor clean: interrupted; the same command resumes where it stopped\n";
    throw;
  }
  printThroughput(summary, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  for (const auto& r : summary.records)
    for (const auto& w : r.warnings) std::cerr << "dor clean: warning: scan " << r.name << ": " << w << "\n";
  if (options.shard.count == 1)
    merge(args.out, args);
  else
    std::cout << "dor clean: shard " << args.shard << " done; once every shard is, run: dor clean --merge "
              << args.out << "\n";
}

}  // namespace

void addCleanCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "clean", "clean every scan of a sequence against its neighbour and build the static map");
  auto args = std::make_shared<CleanArgs>();
  args->input.addKittiOption(*cmd);
  args->input.addBagOptions(*cmd);
  cmd->add_option("--out", args->out,
                  "output folder: velodyne/, labels/, map.pcd, dynamic_map.pcd, report.json");
  cmd->add_option("--from", args->from, "first scan (index)")->capture_default_str();
  cmd->add_option("--to", args->to, "last scan (index, inclusive; default: the last)");
  cmd->add_option("--gap", args->gap, "clean each scan against the one this many scans later")
      ->capture_default_str();
  args->parameters.addTo(*cmd);
  cmd->add_option("--map-voxel", args->mapVoxel, "voxel edge of map.pcd and dynamic_map.pcd (m)")
      ->capture_default_str();
  const dor::MergeOptions defaults;
  cmd->add_option("--map-vote", args->mapVote,
                  "leave out of map.pcd the voxels where at least this share of the points, over all "
                  "scans, were removed (0-1, 0: off)")
      ->default_str(std::to_string(defaults.map_vote).substr(0, 3));
  cmd->add_option("--map-seen-through", args->mapSeenThrough,
                  "leave out of map.pcd the voxels that at least two scans, and this share of those that "
                  "looked at them, saw through (0-1, 0: off)")
      ->default_str(std::to_string(defaults.map_seen_through).substr(0, 3));
  cmd->add_option("--shard", args->shard, "K/N: clean every N-th scan from the K-th (then --merge)")
      ->capture_default_str();
  cmd->add_option("--merge", args->merge,
                  "build map.pcd, dynamic_map.pcd and report.json of OUT once every "
                  "shard is done");
  cmd->callback([args] { run(*args); });
}
