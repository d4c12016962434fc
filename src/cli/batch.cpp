// `meshcolors batch`: a manifest of assets run through the Python package's batch tool
// (python/meshcolors/batch.py) on Dask or in a plain loop (docs/batch.md). The command checks
// its arguments and the interpreter, then hands over; the tool prints a line per finished
// asset and writes the results table.

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "meshcolors/core/error.hpp"
#include "usd_tool.hpp"

namespace meshcolors::cli {
namespace {

int run_batch(const Args& args) {
    const std::string& manifest = args.single_positional("MANIFEST");
    const std::string& out = args.required("out");
    if (args.has("scheduler") && args.has("workers"))
        throw UsageError(
            "batch: --scheduler and --workers exclude each other (a running cluster has its own "
            "workers)");
    std::vector<std::string> tool = {manifest, "--out", out};
    if (const std::string* address = args.value("scheduler")) {
        if (address->empty())
            throw UsageError("--scheduler: expected an address (tcp://host:8786)");
        tool.insert(tool.end(), {"--scheduler", *address});
    }
    if (const std::string* workers = args.value("workers")) {
        tool.insert(tool.end(),
                    {"--workers", std::to_string(parse_uint32("--workers", *workers, 0, 4096))});
    }
    if (const std::string* limit = args.value("memory-limit")) {
        if (args.has("scheduler"))
            throw UsageError(
                "batch: --memory-limit applies to the LocalCluster's workers, not to "
                "a running scheduler's");
        tool.insert(tool.end(), {"--memory-limit", *limit});
    }
    if (args.has("force")) tool.push_back("--force");
    if (args.has("quiet")) tool.push_back("--quiet");
    if (!std::ifstream(manifest))
        throw Error(ErrorCode::io,
                    manifest + ": cannot read the manifest: " + std::strerror(errno));
    check_output_directory("--out", out);
    return run_batch_tool(tool);
}

}  // namespace

Command batch_command() {
    CommandSpec spec;
    spec.name = "batch";
    spec.usage = "MANIFEST --out DIR [--workers N | --scheduler ADDRESS] [options]";
    spec.summary = "run bake, crackcheck, pack and export over a list of assets";
    spec.description =
        "Run the stages a manifest (JSON, docs/batch.md) lists for each of its assets (new or "
        "bake, crackcheck, pack, export), one task per asset, on Dask's distributed scheduler or "
        "in a plain loop, through the Python package (python3 -m meshcolors.batch, with "
        "$MESHCOLORS_PYTHON or python3). Writes DIR/results.json and DIR/results.csv (per asset: "
        "verdict, figures, timings, error), DIR/assets/NAME/ (the asset's outputs) and "
        "DIR/ledger.jsonl: a rerun skips the assets whose inputs (file contents, options, "
        "package version) did not change. A failing asset (a bad file, an error, cracks, a "
        "worker that dies under it) is reported in its row; the others go on. A line per "
        "finished asset on stderr unless --quiet. Exit status 0 when every asset is ok, 1 when "
        "one is not.";
    spec.options = {
        {"out", "DIR", "directory for the table, the ledger and the assets' outputs"},
        {"workers", "N",
         "worker processes of a Dask LocalCluster on this machine; 0: a plain loop in one "
         "process, no Dask (default: one per core with dask.distributed installed, else 0)"},
        {"scheduler", "ADDRESS", "a running Dask scheduler (tcp://host:8786) instead"},
        {"memory-limit", "BYTES",
         "memory limit of each LocalCluster worker (e.g. 2GiB): a worker above it is "
         "restarted and its asset reported as crashed"},
        {"force", "", "run every asset again, also those the ledger has unchanged"},
        quiet_option(),
    };
    spec.details =
        "Example:\n"
        "  meshcolors batch assets.json --out out/batch --workers 2\n";
    return {spec, run_batch};
}

}  // namespace meshcolors::cli
