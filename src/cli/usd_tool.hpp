#pragma once
/// \file usd_tool.hpp
/// The Python package's tools, run by the command. USD: no C++ USD library is packaged for
/// Debian 12, so the command runs `PYTHON -m meshcolors.usd ...` (python/meshcolors/usd.py,
/// pxr from PyPI's usd-core) for what touches a USD file (docs/usd.md, "From the command
/// line"). Batches: `meshcolors batch` runs `PYTHON -m meshcolors.batch ...`
/// (python/meshcolors/batch.py, Dask from PyPI; docs/batch.md).
///
/// PYTHON is $MESHCOLORS_PYTHON when set (an interpreter's path or a name on PATH), else
/// `python3` on PATH. The child inherits the environment (PYTHONPATH included) and gets no
/// standard input; the USD tool's output is read from files in a temporary directory, the
/// batch tool writes to the command's own standard output and error.

#include <string>
#include <vector>

#include "meshcolors/core/cage.hpp"

namespace meshcolors::cli {

/// True for the extensions USD files have (.usda, .usdc, .usd; any case).
bool is_usd_path(const std::string& path);

/// The interpreter, after checking that it imports meshcolors.usd (and so pxr). Throws
/// Error(unsupported) saying exactly what to install, or which interpreter was not found,
/// before any work is done.
std::string usd_python();

/// A directory created beside `near` (a file path) for intermediate files, removed with
/// everything in it when the object goes.
class TemporaryDirectory {
  public:
    explicit TemporaryDirectory(const std::string& near);
    ~TemporaryDirectory();
    TemporaryDirectory(const TemporaryDirectory&) = delete;
    TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
    const std::string& path() const { return path_; }

  private:
    std::string path_;
};

/// Runs `python -m meshcolors.usd ARGS...` and returns its standard output. A failure
/// throws Error with the tool's one-line message: invalid_argument for its exit 2, io for
/// exit 4, internal for anything else (with the last line it printed).
std::string run_usd_tool(const std::string& python, const std::vector<std::string>& args);

/// Runs `python -m meshcolors.batch ARGS...` after checking that the interpreter imports it
/// (as usd_python, Error(unsupported) saying what to install), with this process's standard
/// output and error (its progress lines appear as assets finish), and returns its exit
/// status. The first SIGINT or SIGTERM is passed on to it as SIGINT, so that it stops
/// cleanly (its own status, 130; Error(cancelled) if the signal ended it before it could
/// catch it); a child that dies of another signal throws Error(internal).
int run_batch_tool(const std::vector<std::string>& args);

/// Reads the mesh at `prim` (empty: the file's only mesh) of a USD file into an OBJ cage
/// file at `obj_path` (positions, faces, UVs, tags) and returns the mesh's scheme as the
/// tool names it ("catmark", "loop", "bilinear", "none").
std::string usd_to_obj(const std::string& usd_path, const std::string& obj_path,
                       const std::string& prim = "");

/// A cage read from a USD file (its only mesh) and the mesh's scheme.
struct UsdCage {
    Cage cage;           ///< named after the USD file
    std::string scheme;  ///< "catmark", "loop", "bilinear" or "none"
};
/// The USD file's cage, converted once per run (choose_scheme and load_cage both ask).
const UsdCage& usd_cage(const std::string& path);

}  // namespace meshcolors::cli
