#include "uwb/dds/node_main.hpp"

#include <exception>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

namespace uwb::dds {

int run_node_main(int argc, char** argv, const NodeMainSpec& spec) {
  CLI::App cli(spec.description, spec.program);
  app::CommonOptions common;
  app::add_common_options(cli, common);
  if (spec.add_options) spec.add_options(cli);
  CLI11_PARSE(cli, argc, argv);
  try {
    app::setup_logging(spec.program, common.log_level);
  } catch (const std::exception& e) {
    app::fail(spec.program, e.what());
  }
  const config::Deployment deployment = app::load_deployment_or_exit(spec.program, common.config);
  app::install_signal_handlers();
  std::unique_ptr<Participant> participant;
  std::shared_ptr<void> node;
  try {
    participant = std::make_unique<Participant>(participant_options(deployment, spec.program));
    node = spec.make_node(*participant, deployment);
  } catch (const std::exception& e) {
    app::fail(spec.program, e.what());
  }
  spdlog::info("running on domain {} ({})", participant->domain_id(), deployment.file.string());
  auto next_summary = std::chrono::steady_clock::now() + spec.summary_period;
  while (app::sleep_unless_stopped(std::chrono::milliseconds(200))) {
    if (spec.summary && std::chrono::steady_clock::now() >= next_summary) {
      spdlog::info("{}", spec.summary());
      next_summary += spec.summary_period;
    }
  }
  spdlog::info("stopping");
  if (spec.summary) spdlog::info("{}", spec.summary());
  node.reset();
  participant.reset();
  return 0;
}

}  // namespace uwb::dds
