#pragma once
/// @file
/// @brief The CSV twins of outcomes.json and metrics.json that `eval` writes beside them, for
/// spreadsheets, pandas and R (docs/evaluation.md, "CSV files").
///
/// outcomes.csv: a header, then one row per results entry in results.json's order, columns
/// kOutcomeColumns. Booleans are 1/0; codes one letter, "-" for none; an unreachable distance and
/// a missing goal object are empty; numbers are written in the shortest form that reads back to
/// the same double; tags are joined by ';'. `spl_term` is the entry's S·ℓ/max(ℓ, p) in [0, 1]
/// (metrics.json's `spl` is 100 × their mean).
///
/// metrics.csv: `metric,value` rows — every number of metrics.json under its JSON name
/// (`episodes`, `sr`, …; an empty value where the JSON has null), then `tags.<tag>`,
/// `stop_confusion.<goal>.<stop>` and `slots.<slot>` rows. Long rather than wide, so runs with
/// different confusion cells stack with `cat` and pivot in one call.
///
/// Fields holding a comma, a quote or a line break are quoted (RFC 4180).
#include <filesystem>
#include <string>
#include <vector>

#include "engine/metrics.h"
#include "engine/results_io.h"

namespace toponav::engine {

/// @brief outcomes.csv's columns, in order.
extern const std::vector<std::string> kOutcomeColumns;

void save_outcomes_csv(const std::vector<Outcome>& outcomes, const std::filesystem::path& file);
/// @brief Reads an outcomes.csv back (the columns must be kOutcomeColumns).
/// @throws sim::Error(file, "line N: problem") on anything malformed
std::vector<Outcome> load_outcomes_csv(const std::filesystem::path& file);

void save_metrics_csv(const Metrics& metrics, const std::map<std::string, std::string>& slots,
                      const std::filesystem::path& file);
/// @brief Reads a metrics.csv back (per-episode prediction accuracies are not in it).
/// @throws sim::Error(file, "line N: problem") on anything malformed
MetricsFile load_metrics_csv(const std::filesystem::path& file);

/// @brief RFC 4180 rows of `text` (quoted fields may hold commas, quotes and line breaks).
/// @throws sim::Error(where, "line N: problem") on an unterminated quote or text after a closing one
std::vector<std::vector<std::string>> parse_csv(const std::string& text, const std::string& where);

}  // namespace toponav::engine
