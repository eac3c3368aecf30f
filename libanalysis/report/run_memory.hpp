#pragma once
// RunInput from a run held in memory (a study's runs write no file): the
// same arrays read_run gives from that run's file, so a study and
// `granflow analyze` on the file decide the same (one analysis, analyze_run).

#include <string>
#include <vector>

#include "libanalysis/report/run_input.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::analysis::report {

/// Keeps the snapshot frames at or after `from` (x, y interleaved), as the
/// run file would hold them. Only what analyze reads after its transient is
/// kept: n x frames x 16 bytes (L = 2004, snapshots every 10 to t = 10000:
/// 31 MB).
class FrameStore final : public sim::RunSink {
 public:
  explicit FrameStore(double from) : from_(from) {}
  void snapshot(const sim::State& s, double t) override;
  void checkpoint() override {}
  std::vector<double> time;
  std::vector<std::vector<double>> frames;

 private:
  double from_;
};

/// `end` as sim::to_string gives it (completed, stopped: ..., failed),
/// `failure` why a failed run failed; `path` names the run in messages.
/// Crossings are put in time order (within one step the log holds them in
/// disk order) as read_run does. frames is moved from.
[[nodiscard]] RunInput memory_run_input(const std::string& path, const sim::Scene& scene, const sim::Run& run,
                                        const std::string& end, const std::string& failure, FrameStore&& frames);

}  // namespace granflow::analysis::report
