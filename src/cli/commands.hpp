#pragma once
/// \file commands.hpp
/// The subcommands of `meshcolors` and what they share: cage loading with topology
/// options, and the parsing of the options several commands accept. Each command runs
/// with parsed arguments, writes its output to stdout and returns the exit status; bad
/// input throws (meshcolors::Error or UsageError), which main turns into one line on
/// stderr and exit status 2.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/topology.hpp"
#include "meshcolors/core/wrap.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::cli {

/// Exit status of every error (usage and input alike). 1 is reserved for "the check
/// found problems" (crackcheck).
constexpr int kExitError = 2;

/// One subcommand: its options and help text, and how to run it.
struct Command {
    CommandSpec spec;
    int (*run)(const Args& args);
};

Command info_command();
Command new_command();
Command sample_command();
Command bake_command();
Command unbake_command();
Command render_command();
Command crackcheck_command();
Command pack_command();

/// Every subcommand, in the order `meshcolors --help` lists them.
std::vector<Command> all_commands();

// --- options shared by several commands ---------------------------------------------

OptionSpec resolution_option();                      ///< --resolution R
OptionSpec positioning_option();                     ///< --positioning quad|triangle-pair
OptionSpec allow_non_manifold_option();              ///< --allow-non-manifold
OptionSpec allow_inconsistent_orientation_option();  ///< --allow-inconsistent-orientation
OptionSpec quiet_option();                           ///< --quiet
OptionSpec scheme_option();                          ///< --scheme catmark|loop|bilinear|none

/// --resolution's value in [1, kMaxResolution].
uint32_t parse_resolution(const std::string& text);
/// --positioning's value.
Positioning parse_positioning(const std::string& text);
/// The command-line name of a positioning ("quad", "triangle-pair").
const char* positioning_name(Positioning positioning);
/// TopologyOptions from --allow-non-manifold and --allow-inconsistent-orientation.
TopologyOptions topology_options(const Args& args);

/// A cage read from a file and its topology.
struct LoadedCage {
    Cage cage;
    std::shared_ptr<const Topology> topology;
};
/// Reads the cage at `path` and builds its topology; errors name the file (and suggest
/// the option that accepts a rejected irregularity).
LoadedCage load_cage(const std::string& path, const TopologyOptions& options);

/// --scheme's value: a subdivision scheme, or none (the cage's own polygons) when the
/// option is absent or "none".
std::optional<Scheme> parse_scheme_option(const Args& args);
/// The face division of layouts for `scheme` (natural without a scheme).
FaceDivision division_for(const std::optional<Scheme>& scheme);
/// The limit surface of a loaded cage under `scheme`, with the command's topology options.
LimitSurface build_surface(const LoadedCage& cage, Scheme scheme, const Args& args);

/// Writes `text` to stdout.
void print(const std::string& text);

// --- texture wrap (core wrap.hpp) ----------------------------------------------------

OptionSpec wrap_option();  ///< --wrap repeat|clamp|mirror
/// --wrap's value (default repeat). Throws UsageError for another word.
WrapMode parse_wrap(const Args& args);

}  // namespace meshcolors::cli
