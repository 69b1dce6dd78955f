#pragma once
// How a subcommand plugs into the `holdfast` program, and the exit codes every one shares.

#include <functional>

#include <CLI/CLI.hpp>

namespace holdfast::app {

/// Exit codes of the program. Bad input (unreadable or malformed files, unknown names, bad
/// values) is always 2 and prints a message naming the file, the key and the value.
enum ExitCode : int {
  kOk = 0,
  kFailed = 1,    // the input was good but the answer is negative: no plan, an unstable verify
  kBadInput = 2,  // the input could not be used
  kInternal = 3,  // a bug in holdfast: please report it
};

/// A subcommand's body. It runs after CLI11 has parsed the arguments into the variables the
/// subcommand bound, and returns the exit code. It may throw holdfast::InputError for bad input.
using CommandRun = std::function<int()>;

/// A registered subcommand: CLI11's node for it and what runs it.
struct Command {
  CLI::App* subcommand = nullptr;
  CommandRun run;
};

/// Each subcommand file defines one function of this type: it adds the subcommand to `app`,
/// binds its options to variables the returned `run` captures, and returns both.
using CommandRegistrar = Command (*)(CLI::App& app);

}  // namespace holdfast::app
