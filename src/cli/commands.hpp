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
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/topology.hpp"
#include "meshcolors/core/wrap.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::cli {

/// Exit statuses (docs/cli.md, "Exit codes"). 1 is "the check found problems"
/// (crackcheck's cracks, a failed comparison); 3 is crackcheck's self-intersections under
/// --fail-on-self-intersection. exit_status_for() maps every ErrorCode to one of the others.
constexpr int kExitError = 2;     ///< invalid usage or input
constexpr int kExitIo = 4;        ///< a file cannot be read or written
constexpr int kExitBackend = 5;   ///< EGL/OpenGL/Embree runtime failure
constexpr int kExitInternal = 6;  ///< an invariant failed: a bug
constexpr int kExitCancelled = 130;

/// The exit status of a failure with `code`: the one table from error kinds to statuses.
int exit_status_for(ErrorCode code);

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
Command edit_command();
Command paint_command();
Command export_command();
Command transfer_command();
Command batch_command();

/// Every subcommand, in the order `meshcolors --help` lists them.
std::vector<Command> all_commands();

// --- options shared by several commands ---------------------------------------------

OptionSpec resolution_option();                      ///< --resolution R
OptionSpec positioning_option();                     ///< --positioning quad|triangle-pair
OptionSpec allow_non_manifold_option();              ///< --allow-non-manifold
OptionSpec allow_inconsistent_orientation_option();  ///< --allow-inconsistent-orientation
OptionSpec quiet_option();                           ///< --quiet
OptionSpec strict_option();                          ///< --strict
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
/// Reads the cage at `path` (.obj, .ply, .off; a USD file's only mesh through the Python
/// package, usd_tool.hpp) and builds its topology with the command's topology options;
/// errors name the file (and suggest the option that accepts a rejected irregularity).
/// Reader warnings (unknown OBJ statements) go to stderr unless --quiet; --strict makes
/// them errors.
LoadedCage load_cage(const std::string& path, const Args& args);

/// read_mesh_colors and write_mesh_colors (atomic) with a progress line ("load FILE: 42%",
/// "save FILE: ...") for files of 64 MiB or more, silenced by --quiet; reading refuses
/// colors that cannot fit in memory (core/memory.hpp) before allocating them.
MeshColors load_mesh_colors(const std::string& path, std::shared_ptr<const Topology> topology,
                            const Args& args);
/// `shown`: the name the progress line gives (default `path`; a temporary of an
/// AtomicFileSet shows its target).
void save_mesh_colors(const std::string& path, const MeshColors& colors, const Args& args,
                      const std::string& shown = std::string());

/// Prints "meshcolors: warning: <text>" on stderr unless the command has --quiet.
void warn(const Args& args, const std::string& text);

/// f32 for .exr, .hdr, .tif(f) and .pfm outputs, u8 otherwise.
io::PixelFormat pixel_format_for(const std::string& path);
/// Writes an output image in the format its extension takes (pixel_format_for), warning
/// (unless --quiet) when an 8-bit format clips samples outside [0, 1]; `set` as
/// write_image's.
void write_output_image(const Args& args, const std::string& path, const io::Image& image,
                        AtomicFileSet* set = nullptr);

/// The scheme a command works with, and why (docs/cli.md, "Scheme").
struct SchemeChoice {
    std::optional<subdiv::Scheme> scheme;  ///< none: the cage's own polygons
    std::string source;            ///< "the --scheme option", "the file name prefix 'loop_'", ...
    /// "catmark", "loop", "bilinear" or "none".
    std::string name() const;
    /// "scheme: loop (the file name prefix 'loop_')", for text output.
    std::string describe() const;
};

/// The one default rule of every command: --scheme when given ("none": the cage's own
/// polygons); else a USD cage's subdivisionScheme (usd_tool.hpp); else the prefix of the
/// cage's file name as OpenSubdiv's shapes are named (catmark_, loop_, bilinear_); else
/// none. Throws UsageError for an unknown --scheme.
SchemeChoice choose_scheme(const Args& args, const std::string& cage_path);
/// The same rule once the cage is read: a cage with NURBS surfaces always has its exact
/// surface, so without --scheme it takes catmark for its polygon faces (span faces ignore
/// the scheme; docs/nurbs.md), before the file name rule. Commands call the path form
/// first (to check --scheme before reading) and this one after load_cage.
SchemeChoice choose_scheme(const Args& args, const LoadedCage& cage);
/// Throws Error(invalid_argument) naming `path` when mesh colors of face division
/// `division` do not fit `scheme` (none: the cage's own polygons, natural division), with
/// the fix that fits: the --scheme that divides faces as the file does ("none" only where
/// `polygons` says the command can work on the cage's own polygons), or making the file
/// again with the scheme asked for.
void check_scheme_fits(const std::string& path, FaceDivision division,
                       const std::optional<subdiv::Scheme>& scheme, bool polygons);
/// The rule's text for --help (the `details` of the commands that take --scheme).
std::string scheme_rule_help();
/// True when the file at `path` starts with the .mcol magic (its header, not its name,
/// says what it is); false when it does not or cannot be read.
bool is_mesh_colors_file(const std::string& path);

/// The face division of layouts for `scheme` (natural without a scheme).
FaceDivision division_for(const std::optional<subdiv::Scheme>& scheme);
/// The limit surface of a loaded cage under `scheme`, with the command's topology options.
subdiv::LimitSurface build_surface(const LoadedCage& cage, subdiv::Scheme scheme, const Args& args);

/// Checks, before any work, that the file `path` (given by `option`, "--out") can be
/// written: its directory exists and is writable, and `path` is not a directory. Throws
/// Error(io) naming the option and the path. Every command calls it for every output.
void check_output_file(const std::string& option, const std::string& path);
/// The same for an output directory that the command creates if missing (pack --out):
/// it is a writable directory, or its nearest existing ancestor is one.
void check_output_directory(const std::string& option, const std::string& path);

/// Writes `text` to stdout.
void print(const std::string& text);
/// A number for text output: six significant digits ("%.6g").
std::string format_number(double x);

// --- texture wrap (core wrap.hpp) ----------------------------------------------------

OptionSpec wrap_option();  ///< --wrap repeat|clamp|mirror
/// --wrap's value (default repeat). Throws UsageError for another word.
WrapMode parse_wrap(const Args& args);

}  // namespace meshcolors::cli
