// jointdyn/cli/command_registry.hpp: each <name>_command.cpp registers itself, so adding a
// subcommand touches no other file. order sets the place in `jointdyn --help`.
#pragma once
#include <CLI/CLI.hpp>

#include <vector>

namespace jointdyn::cli {

//! Adds one subcommand to app; its callback stores the command's exit code in *exit_code.
using AddCommand = void (*)(CLI::App& app, int* exit_code);

struct CommandEntry {
  int order;
  AddCommand add;
};
std::vector<CommandEntry>& command_registry();

struct RegisterCommand {
  RegisterCommand(int order, AddCommand add) { command_registry().push_back({order, add}); }
};

}  // namespace jointdyn::cli

#define JOINTDYN_REGISTER_COMMAND(order, fn) \
  static const ::jointdyn::cli::RegisterCommand jointdyn_register_##fn((order), (fn))
