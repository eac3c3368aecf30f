#pragma once
// The summary as JSON, written with the one JSON writer of granflow
// (libanalysis/present/json.hpp).

#include <span>
#include <string>

#include "libanalysis/report/analyze.hpp"

namespace granflow::analysis::report {

/// {"runs": [one object per run], "ensemble": {...}} ("ensemble" only when
/// given). Missing parts are objects with "available": false and "missing".
[[nodiscard]] std::string report_json(std::span<const RunSummary> runs, const EnsembleSummary* ensemble);

}  // namespace granflow::analysis::report
