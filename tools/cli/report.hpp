#pragma once
// The report of runs: report.html and figures/*.png built from run directories (the layout `rtr
// run` writes). The work is done by tools/report/report.py (python3 with Debian's
// python3-matplotlib); this runs it from the source tree rtr was built from.
#include <filesystem>
#include <vector>

namespace rtr::cli {

/// Writes out/report.html and out/figures/*.png for run_dirs (out may be the single run directory).
/// The interpreter is $RTR_PYTHON if set, else /usr/bin/python3 (Debian's, which python3-matplotlib
/// is installed for), else python3 on PATH. Throws CommandFailure with the script's message (the
/// file and what is missing) when a run directory is incomplete or python3/matplotlib is missing.
void writeReport(const std::vector<std::filesystem::path>& run_dirs,
                 const std::filesystem::path& out);

}  // namespace rtr::cli
