#version 450 core
// Mesh color textures (Yuksel, HPG 2017): every atlas level sits in its own region of one
// 2D texture u_atlas (level 0 at the origin, the coarser levels in a strip beside it; each
// region as large as its level). The texel coordinate of level l is ts / 2^l + td (in
// texels, texel centres at +0.5), clamped to level l's own texel centres, moved by the
// level's origin and normalised by the texture size. No sampler arrays: indexing one with
// a non-constant index returns wrong texels on Mesa's llvmpipe (docs/design.md section 9);
// the level is a region of one texture here.
//
// Pages: u_atlas is a 2D array texture with one layer per atlas page, every layer holding
// its page's levels in the same regions. The fragment's page is its block's
// (AtlasBlock::page), looked up by (face, sub) in u_block_pages: constant across a face,
// so no vertex carries it. One page is layer 0.
//
// Several textures: where one texture cannot hold every page (llvmpipe allocates at most
// 2 GiB per texture), the renderer spreads the pages over MESHCOLORS_ATLAS_TEXTURES
// (at most 8) array textures u_atlas, u_atlas1, ..., u_layers_per_texture layers each:
// page p is layer p % u_layers_per_texture of texture p / u_layers_per_texture. Each
// texture is its own sampler, chosen by an if-chain of constant names (no sampler array,
// as above); the renderer compiles this file with the count it needs, 1 by default, so
// single-texture renders run the one lookup they always did.
#ifndef MESHCOLORS_ATLAS_TEXTURES
#define MESHCOLORS_ATLAS_TEXTURES 1
#endif

in vec3 v_position;
in vec3 v_normal;
in vec2 v_ts;
in vec2 v_td;
in vec2 v_uv;
in vec2 v_face_uv;
flat in uvec2 v_face_sub;
flat in float v_max_level;
flat in vec4 v_block;           // block origin (ts), resolution, open sides (bits)
flat in float v_lone_triangle;  // 1: also keep to u, v >= 0, u + v <= 1

uniform sampler2DArray u_atlas;
#if MESHCOLORS_ATLAS_TEXTURES > 1
uniform sampler2DArray u_atlas1, u_atlas2, u_atlas3, u_atlas4, u_atlas5, u_atlas6, u_atlas7;
uniform uint u_layers_per_texture;
int g_texture;  // the fragment's texture (main sets it)
#endif
// face_block of every face (u_num_faces entries), then the page of every block.
layout(std430, binding = 0) readonly buffer BlockPages {
    uint u_block_pages[];
};
uniform uint u_num_faces;
float g_layer;  // the fragment's page (main sets it)
uniform vec2 u_atlas_size;          // the whole texture in texels
uniform vec2 u_level_origin[16];    // each level's lower-left texel in the texture
uniform vec2 u_level_size[16];      // each level's own size in texels
uniform int u_num_levels;
uniform int u_filter;               // 0 nearest, 1 bilinear, 2 trilinear
uniform int u_level;                // the level of nearest and bilinear
uniform int u_anisotropy;           // MESHCOLORS_ANISOTROPIC: at most this many samples
uniform int u_shading;              // 0 unlit, 1 headlight
uniform vec3 u_eye;
uniform float u_ambient;  // headlight lighting as the rt layer shades (rt/shading.hpp)
uniform float u_diffuse;

layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_id;

// The fragment's texture at texel `texel` (its layer in z), or at `coord` (normalised).
#if MESHCOLORS_ATLAS_TEXTURES > 1
#define MESHCOLORS_PICK_TEXTURE(LOOKUP)                   \
    if (g_texture == 1) return LOOKUP(u_atlas1);          \
    if (g_texture == 2) return LOOKUP(u_atlas2);          \
    if (g_texture == 3) return LOOKUP(u_atlas3);          \
    if (g_texture == 4) return LOOKUP(u_atlas4);          \
    if (g_texture == 5) return LOOKUP(u_atlas5);          \
    if (g_texture == 6) return LOOKUP(u_atlas6);          \
    if (g_texture == 7) return LOOKUP(u_atlas7);          \
    return LOOKUP(u_atlas);
#else
#define MESHCOLORS_PICK_TEXTURE(LOOKUP) return LOOKUP(u_atlas);
#endif
vec4 atlas_fetch(ivec3 texel) {
#define MESHCOLORS_FETCH(S) texelFetch(S, texel, 0)
    MESHCOLORS_PICK_TEXTURE(MESHCOLORS_FETCH)
}
vec4 atlas_lod(vec3 coord) {
#define MESHCOLORS_LOD(S) textureLod(S, coord, 0.0)
    MESHCOLORS_PICK_TEXTURE(MESHCOLORS_LOD)
}

// Level l at level-0 coordinate ts: bilinear (or nearest) inside level l's own region.
vec4 sample_level(vec2 ts, int l) {
    vec2 t = ts / exp2(float(l)) + v_td;
    vec2 size = u_level_size[l];  // constant-size uniform arrays: ordinary indexing is fine
    vec2 origin = u_level_origin[l];
    if (u_filter == 0) {
        ivec2 texel = ivec2(clamp(floor(t), vec2(0.0), size - 1.0) + origin);
        return atlas_fetch(ivec3(texel, int(g_layer)));
    }
    t = clamp(t, vec2(0.5), size - 0.5);
    return atlas_lod(vec3((t + origin) / u_atlas_size, g_layer));
}

// Levels floor(lambda) and floor(lambda) + 1 at ts, blended by the fraction.
vec4 sample_trilinear(vec2 ts, float lambda, int coarsest) {
    lambda = clamp(lambda, 0.0, float(coarsest));
    int l0 = int(floor(lambda));
    int l1 = min(l0 + 1, coarsest);
    return mix(sample_level(ts, l0), sample_level(ts, l1), lambda - float(l0));
}

// Largest s in [0, 1] with ts + s d inside where the fragment's samples may go: its
// block's square of texels, unbounded beyond a side where the neighbouring face continues
// in the atlas (v_block.w's bits 1, 2, 4, 8: x low, x high, y low, y high); a lone
// triangle also keeps to its (u, v) domain u, v >= 0, u + v <= 1 (duv: the same step in
// face coordinates). Samples beyond would read another face's block.
float inside_fraction(vec2 ts, vec2 d, vec2 uv, vec2 duv) {
    float s = 1.0;
    vec2 lo = v_block.xy, hi = v_block.xy + v_block.z;
    uint open = uint(v_block.w + 0.5);
    if ((open & 1u) == 0u && d.x < 0.0) s = min(s, (ts.x - lo.x) / -d.x);
    if ((open & 2u) == 0u && d.x > 0.0) s = min(s, (hi.x - ts.x) / d.x);
    if ((open & 4u) == 0u && d.y < 0.0) s = min(s, (ts.y - lo.y) / -d.y);
    if ((open & 8u) == 0u && d.y > 0.0) s = min(s, (hi.y - ts.y) / d.y);
    if (v_lone_triangle > 0.5) {
        if (duv.x < 0.0) s = min(s, uv.x / -duv.x);
        if (duv.y < 0.0) s = min(s, uv.y / -duv.y);
        float along = duv.x + duv.y;
        if (along > 0.0) s = min(s, (1.0 - uv.x - uv.y) / along);
    }
    return max(s, 0.0);
}

void main() {
    // Derivatives first, in uniform control flow. Within one render triangle ts is an
    // affine function of the face's (u, v), so a step of f (dx or dy) in screen space
    // moves ts by f dFdx(ts) and (u, v) by f dFdx(face_uv).
    vec2 dx = dFdx(v_ts);
    vec2 dy = dFdy(v_ts);
    vec2 duv_dx = dFdx(v_face_uv);
    vec2 duv_dy = dFdy(v_face_uv);
    uint page = u_block_pages[u_num_faces + u_block_pages[v_face_sub.x] + v_face_sub.y];
#if MESHCOLORS_ATLAS_TEXTURES > 1
    g_texture = int(page / u_layers_per_texture);
    page = page % u_layers_per_texture;
#endif
    g_layer = float(page);
    int coarsest = min(u_num_levels - 1, int(v_max_level));
    vec4 color;
    if (u_filter == 2) {
        float px = length(dx), py = length(dy);
        float major = max(px, py);
#ifndef MESHCOLORS_ANISOTROPIC
        // Isotropic trilinear: the level of the longer axis.
        color = sample_trilinear(v_ts, log2(max(major, 1e-30)), coarsest);
#else
        // Anisotropic (the EXT_texture_filter_anisotropic rule): n = min(ceil(major /
        // minor), N) samples spread over the major axis, each at level log2(major / n)
        // (about the minor axis). A program of its own (the renderer compiles this file
        // twice): llvmpipe runs both sides of a branch, even on a uniform, so the samples
        // would slow down trilinear renders.
        float n = min(ceil(major / max(min(px, py), 1e-30)), float(u_anisotropy));
        float lambda = log2(max(major / n, 1e-30));
        vec2 axis_ts = px >= py ? dx : dy;
        vec2 axis_uv = px >= py ? duv_dx : duv_dy;
        // Keep every sample where it reads this face or the neighbour that continues it in
        // the atlas: clamp the offsets to that part of the axis. Border texels are shared
        // with the neighbour, so a footprint clamped at a border stays seam-free.
        float reach_plus = 0.5 * inside_fraction(v_ts, 0.5 * axis_ts, v_face_uv, 0.5 * axis_uv);
        float reach_minus =
            0.5 * inside_fraction(v_ts, -0.5 * axis_ts, v_face_uv, -0.5 * axis_uv);
        color = vec4(0.0);
        int count = int(n);
        for (int i = 0; i < 16; ++i) {
            if (i >= count) break;
            float f = clamp((float(i) + 0.5) / n - 0.5, -reach_minus, reach_plus);
            color += sample_trilinear(v_ts + f * axis_ts, lambda, coarsest);
        }
        color /= n;
#endif
    } else {
        color = sample_level(v_ts, min(u_level, coarsest));
    }
    if (u_shading == 1) {
        vec3 n = normalize(v_normal);
        vec3 l = normalize(u_eye - v_position);
        color.rgb *= u_ambient + u_diffuse * abs(dot(n, l));
    }
    o_color = color;
    o_id = vec4(float(v_face_sub.x + 1u), float(v_face_sub.y), v_face_uv);
}
