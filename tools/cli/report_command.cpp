// rtr report RUN_DIR... [-o OUT_DIR]: report.html and figures of runs (tools/cli/report.hpp).
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "tools/cli/command.hpp"
#include "tools/cli/report.hpp"

namespace rtr::cli {
namespace {

class ReportCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("run_dirs", run_dirs_, "run directories written by 'rtr run' (one per route)")
        ->required();
    app.add_option("-o,--output", output_,
                   "where report.html and figures/ go (default: the run directory, if only one)");
  }

  int run() override {
    if (output_.empty() && run_dirs_.size() > 1) {
      throw CommandFailure("with several run directories, -o OUT_DIR is required");
    }
    const std::filesystem::path out(output_.empty() ? run_dirs_.front() : output_);
    writeReport({run_dirs_.begin(), run_dirs_.end()}, out);
    std::cout << (out / "report.html").string() << "\n";
    return 0;
  }

 private:
  std::vector<std::string> run_dirs_;
  std::string output_;
};

}  // namespace

RTR_REGISTER_COMMAND(ReportCommand, "report", "write report.html and figures of run directories");

}  // namespace rtr::cli
