// Limit evaluation: meshcolors' LimitSurface::evaluate against a bare loop over
// OpenSubdiv's own patch evaluation (PatchMap::FindPatch + PatchTable::EvaluateBasis) at
// the same points, on the same double-precision patch table options, single-threaded and
// with all threads. Numbers go to docs/performance.md.
//
//   build/bench/subdiv_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <tbb/global_control.h>

#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

#include "bench_torus.hpp"

using namespace meshcolors;
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

struct Fixture {
    Cage cage;
    subdiv::Scheme scheme;
    std::unique_ptr<subdiv::LimitSurface> surface;
    std::vector<FacePoint> points;
    // The bare OpenSubdiv path.
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::unique_ptr<Far::PatchTable> table;
    std::unique_ptr<Far::PatchMap> map;
    struct P3 {
        double x = 0, y = 0, z = 0;
        void Clear(void* = nullptr) { x = y = z = 0; }
        void AddWithWeight(const P3& p, double w) { x += w * p.x; y += w * p.y; z += w * p.z; }
    };
    std::vector<P3> verts;

    Fixture(Cage c, subdiv::Scheme s) : cage(std::move(c)), scheme(s) {
        subdiv::SurfaceOptions o;
        o.scheme = s;
        o.uvs = false;
        surface = std::make_unique<subdiv::LimitSurface>(subdiv::LimitSurface::build(cage, o));
        std::mt19937 rng(1);
        std::uniform_real_distribution<float> d(0.0f, 1.0f);
        const Topology& t = *surface->topology();
        points.resize(1 << 18);
        for (auto& p : points) {
            p = {uint32_t(rng() % t.num_faces()), 0, d(rng), d(rng)};
            p.sub = uint32_t(rng() % surface->num_subfaces(p.face));
            if (surface->num_subfaces(p.face) == 1 && t.face_size(p.face) == 3 && p.u + p.v > 1.0f)
                p = {p.face, 0, 1.0f - p.u, 1.0f - p.v};
        }
        std::vector<int> vpf(cage.face_sizes.begin(), cage.face_sizes.end());
        std::vector<int> fv(cage.face_vertices.begin(), cage.face_vertices.end());
        Far::TopologyDescriptor desc;
        desc.numVertices = int(cage.num_vertices());
        desc.numFaces = int(cage.num_faces());
        desc.numVertsPerFace = vpf.data();
        desc.vertIndicesPerFace = fv.data();
        Sdc::Options sdc;
        sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
        refiner.reset(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(
            desc, Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options(
                      s == subdiv::Scheme::loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, sdc)));
        Far::PatchTableFactory::Options po(6);
        po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
        po.SetPatchPrecision<double>();
        po.useInfSharpPatch = true;
        refiner->RefineAdaptive(po.GetRefineAdaptiveOptions());
        table.reset(Far::PatchTableFactory::Create(*refiner, po));
        map = std::make_unique<Far::PatchMap>(*table);
        verts.resize(size_t(refiner->GetNumVerticesTotal()) + size_t(table->GetNumLocalPoints()));
        for (uint32_t v = 0; v < cage.num_vertices(); ++v)
            verts[v] = {cage.positions[v].x, cage.positions[v].y, cage.positions[v].z};
        Far::PrimvarRefinerReal<double> pr(*refiner);
        P3* src = verts.data();
        for (int l = 1; l <= refiner->GetMaxLevel(); ++l) {
            P3* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
            pr.Interpolate(l, src, dst);
            src = dst;
        }
        if (table->GetLocalPointStencilTable<double>())
            table->GetLocalPointStencilTable<double>()->UpdateValues(
                verts.data(), verts.data() + refiner->GetNumVerticesTotal());
    }
};

Fixture& torus_fixture() {
    static Fixture f(bench::torus_cage(256, 256), subdiv::Scheme::catmark);
    return f;
}
Fixture& cow_fixture() {
    static Fixture f(io::read_cage(MESHCOLORS_DATA_DIR "/spot/cow.obj"), subdiv::Scheme::loop);
    return f;
}
Fixture& fixture(int64_t which) { return which ? cow_fixture() : torus_fixture(); }

void BM_BareOpenSubdiv(benchmark::State& state) {
    Fixture& f = fixture(state.range(0));
    std::vector<double> out(f.points.size() * 9);
    double wp[64], wu[64], wv[64];
    for (auto _ : state) {
        for (size_t i = 0; i < f.points.size(); ++i) {
            const subdiv::PtexPoint q = f.surface->to_ptex(f.points[i]);
            const auto* h = f.map->FindPatch(int(q.ptex_face), q.s, q.t);
            f.table->EvaluateBasis(*h, q.s, q.t, wp, wu, wv);
            const auto cvs = f.table->GetPatchVertices(*h);
            double acc[9] = {0};
            for (int k = 0; k < cvs.size(); ++k) {
                const auto& c = f.verts[size_t(cvs[k])];
                acc[0] += wp[k] * c.x; acc[1] += wp[k] * c.y; acc[2] += wp[k] * c.z;
                acc[3] += wu[k] * c.x; acc[4] += wu[k] * c.y; acc[5] += wu[k] * c.z;
                acc[6] += wv[k] * c.x; acc[7] += wv[k] * c.y; acc[8] += wv[k] * c.z;
            }
            std::copy(acc, acc + 9, out.data() + 9 * i);
        }
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["points/s"] = benchmark::Counter(double(f.points.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_LimitSurface(benchmark::State& state) {
    Fixture& f = fixture(state.range(0));
    const int threads = int(state.range(1));
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
    std::vector<subdiv::LimitPoint> out(f.points.size());
    for (auto _ : state) {
        f.surface->evaluate(f.points, out.data());
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["points/s"] = benchmark::Counter(double(f.points.size()), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_BareOpenSubdiv)->Arg(0)->Arg(1)->ArgNames({"cow"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LimitSurface)->Args({0, 1})->Args({1, 1})->Args({0, 0})->Args({1, 0})
    ->ArgNames({"cow", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
