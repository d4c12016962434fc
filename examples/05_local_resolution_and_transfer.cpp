// Example 05: raising the resolution where it is needed, and keeping the colors when the
// model changes.
//
// Mesh colors give each face its own resolution, so detail can be added locally after
// painting, and they live on the model itself, so a re-modelled cage can take them over
// without any UV re-mapping. This example, on the spot cow (Loop limit surface):
//   1. fills mesh colors at resolution 4 from a smooth function of position;
//   2. picks the faces of the head (x above a threshold) and gives them the resolution a
//      target density of colors per unit area of the limit surface asks for
//      (subdiv::resolutions_for_density), in one call (set_face_resolutions); faces away
//      from the head keep their colors bit for bit, and since the new resolution is a
//      refinement (8 = 2 x 4) the colored surface stays the same up to rounding;
//   3. re-models the cow (stretched by 2% along x, one face split into a fan of three)
//      and transfers the colors onto it (transfer::transfer_colors): every new color takes
//      the old colors at the closest point of the old limit surface.
// It returns non-zero when any of those claims fails.
//
// Build and run:  build/examples/05_local_resolution_and_transfer

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/resample.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/density.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "meshcolors/transfer/transfer.hpp"

int main() {
    namespace mc = meshcolors;
    try {
        // 1. The cow, its Loop limit surface, and colors f(position) at resolution 4.
        const mc::Cage cow = mc::io::read_cage(std::string(MESHCOLORS_DATA_DIR) + "/spot/cow.obj");
        mc::subdiv::SurfaceOptions so;
        so.scheme = mc::subdiv::Scheme::loop;
        const mc::subdiv::LimitSurface surface = mc::subdiv::LimitSurface::build(cow, so);
        const mc::ColorLayout layout = mc::ColorLayout::uniform(
            surface.topology(), 4, mc::Positioning::quad, surface.division());
        auto f = [](const glm::vec3& p) { return 0.5f + 0.5f * std::sin(6.0f * p.x + 3.0f * p.y); };
        mc::MeshColors colors(layout, 1, mc::ColorType::f32);
        const std::vector<glm::vec3> positions = surface.color_positions(layout);
        for (uint64_t i = 0; i < layout.num_colors(); ++i) {
            const float v = f(positions[i]);
            colors.colors().set_color(i, &v);
        }

        // 2. The head: faces whose first corner lies beyond x = 0.25. The density that
        //    gives a typical head face resolution 8 (4 times the colors per unit area it
        //    has now), then one call for the whole selection.
        std::vector<uint32_t> head;
        for (uint32_t face = 0, corner = 0; face < cow.num_faces();
             corner += cow.face_sizes[face++])
            if (cow.positions[cow.face_vertices[corner]].x > 0.25f) head.push_back(face);
        const std::vector<double> areas = mc::subdiv::face_areas(&surface, cow, layout, head);
        std::vector<double> sorted = areas;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        const double median_area = sorted[sorted.size() / 2];
        const double density = 32.0 / median_area;  // a triangle at R = 8 holds ~32 colors
        const std::vector<uint32_t> wanted =
            mc::subdiv::resolutions_for_density(&surface, cow, layout, head, density);
        const mc::MeshColors finer = mc::set_face_resolutions(colors, head, wanted);
        std::printf(
            "head: %zu of %u faces; density %.0f colors per unit area gives "
            "resolutions %u..%u; colors %llu -> %llu\n",
            head.size(), cow.num_faces(), density, *std::min_element(wanted.begin(), wanted.end()),
            *std::max_element(wanted.begin(), wanted.end()),
            (unsigned long long)colors.num_colors(), (unsigned long long)finer.num_colors());

        // Faces away from the head keep their inner colors bit for bit...
        std::vector<uint8_t> in_head(cow.num_faces(), 0);
        for (uint32_t face : head) in_head[face] = 1;
        uint64_t kept = 0, changed = 0;
        for (uint32_t face = 0; face < cow.num_faces(); ++face) {
            if (in_head[face]) continue;
            for (uint64_t q = 0; q < layout.face_color_count(face); ++q) {
                const bool same = colors.colors().get(layout.face_color_offset(face) + q, 0) ==
                                  finer.colors().get(finer.layout().face_color_offset(face) + q, 0);
                (same ? kept : changed) += 1;
            }
        }
        // ...and the colored surface is unchanged where the new lattice refines the old.
        float worst = 0.0f;
        for (uint32_t k = 0; k < head.size(); ++k) {
            if (wanted[k] != 8) continue;
            const std::vector<mc::FacePoint> p = {{head[k], 0, 0.3f, 0.2f},
                                                  {head[k], 0, 0.1f, 0.7f}};
            const std::vector<float> before = mc::evaluate(colors, p),
                                     after = mc::evaluate(finer, p);
            for (size_t i = 0; i < p.size(); ++i)
                worst = std::max(worst, std::abs(before[i] - after[i]));
        }
        std::printf(
            "away from the head: %llu inner colors kept, %llu changed; doubled faces: "
            "largest change of the surface %.2g\n",
            (unsigned long long)kept, (unsigned long long)changed, worst);

        // 3. A re-modelled cow: stretched by 2% along x, face 0 split into three triangles
        //    around a new vertex at its centroid.
        mc::Cage edited = cow;
        for (glm::vec3& p : edited.positions) p.x *= 1.02f;
        const uint32_t a = edited.face_vertices[0], b = edited.face_vertices[1],
                       c = edited.face_vertices[2];
        const uint32_t centre = edited.num_vertices();
        edited.positions.push_back(
            (edited.positions[a] + edited.positions[b] + edited.positions[c]) / 3.0f);
        edited.uvs.clear();
        edited.uv_indices.clear();
        edited.face_vertices[2] = centre;  // face 0 becomes a, b, centre
        edited.face_sizes.insert(edited.face_sizes.end(), {3, 3});
        edited.face_vertices.insert(edited.face_vertices.end(), {b, c, centre, c, a, centre});
        const mc::subdiv::LimitSurface edited_surface = mc::subdiv::LimitSurface::build(edited, so);
        const mc::ColorLayout edited_layout = mc::ColorLayout::uniform(
            edited_surface.topology(), 4, mc::Positioning::quad, edited_surface.division());
        const mc::transfer::TransferResult moved = mc::transfer::transfer_colors(
            colors, cow, &surface, edited_layout, edited, &edited_surface);
        const mc::transfer::TransferReport& r = moved.report;
        // How well do the transferred colors follow f on the new surface? The cow moved
        // by up to 2% of its x extent, so f (which changes by about 6 per unit) is off by
        // what that displacement and the interpolation allow.
        const std::vector<glm::vec3> new_positions = edited_surface.color_positions(edited_layout);
        float transfer_error = 0.0f;
        for (uint64_t i = 0; i < edited_layout.num_colors(); ++i)
            transfer_error = std::max(
                transfer_error, std::abs(moved.colors.colors().get(i, 0) - f(new_positions[i])));
        std::printf(
            "transfer onto the edited cow: %llu colors, %llu matched, %llu unmatched; "
            "largest distance %.3g (limit %.3g); largest |color - f| %.3f\n",
            (unsigned long long)r.colors, (unsigned long long)r.matched,
            (unsigned long long)r.unmatched, r.largest_distance, r.max_distance, transfer_error);

        const bool ok = changed == 0 && worst < 1e-5f && r.unmatched == 0 && transfer_error < 0.1f;
        std::printf("%s\n", ok ? "ok" : "FAILED");
        return ok ? 0 : 1;
    } catch (const mc::Error& e) {
        std::fprintf(stderr, "05_local_resolution_and_transfer: %s\n", e.what());
        return 1;
    }
}
