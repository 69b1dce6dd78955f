// holdfast: plans the contacts, grasps and motions that keep an object stable while forceful
// operations are applied to it. Each subcommand lives in its own file; this file only wires
// them up, runs the chosen one and maps failures to exit codes.

#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "holdfast/command.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/version.hpp"

namespace holdfast::app {
// Registrars, one per subcommand file. Add new subcommands here and in kCommands below.
Command register_check_scene(CLI::App& app);
Command register_fk(CLI::App& app);
Command register_check_stability(CLI::App& app);
Command register_sample(CLI::App& app);
Command register_plan(CLI::App& app);
Command register_bench(CLI::App& app);
Command register_render(CLI::App& app);
Command register_verify(CLI::App& app);
Command register_serve(CLI::App& app);
}  // namespace holdfast::app

int main(int argc, char** argv) {
  using namespace holdfast::app;
  CLI::App app{"holdfast: keeps an object stable under forceful operations with a dual-arm robot, "
               "using its contacts with the environment and the robot's grippers."};
  app.set_version_flag("--version", "holdfast " + holdfast::version());
  app.require_subcommand(1);

  const std::vector<CommandRegistrar> kCommands = {
      // one registrar per subcommand, in the order `--help` lists them
      register_check_scene,
      register_fk,
      register_check_stability,
      register_sample,
      register_plan,
      register_bench,
      register_render,
      register_verify,
      register_serve,
  };
  std::map<const CLI::App*, CommandRun> runs;
  for (CommandRegistrar registrar : kCommands) {
    Command command = registrar(app);
    runs[command.subcommand] = std::move(command.run);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }

  try {
    for (CLI::App* sub : app.get_subcommands()) return runs.at(sub)();
  } catch (const holdfast::InputError& e) {
    std::cerr << "holdfast: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "holdfast: internal error: " << e.what() << "\n";
    return kInternal;
  }
  return kInternal;
}
