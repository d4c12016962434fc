#version 450 core
// Mesh color textures (Yuksel, HPG 2017): every atlas level is one layer of u_atlas, each
// layer as large as level 0 with level l's texels in its lower-left corner. The texel
// coordinate of level l is ts / 2^l + td (in texels, texel centres at +0.5), normalised by
// the layer size. No sampler arrays: indexing one with a non-constant index returns wrong
// texels on Mesa's llvmpipe (docs/design.md section 9); the level is a texture coordinate here.

in vec3 v_position;
in vec3 v_normal;
in vec2 v_ts;
in vec2 v_td;
in vec2 v_uv;
in vec2 v_face_uv;
flat in uvec2 v_face_sub;
flat in float v_max_level;

uniform sampler2DArray u_atlas;
uniform vec2 u_layer_size;          // level 0 size in texels (every layer's size)
uniform vec2 u_level_size[16];      // each level's own size in texels
uniform int u_num_levels;
uniform int u_filter;               // 0 nearest, 1 bilinear, 2 trilinear
uniform int u_level;                // the level of nearest and bilinear
uniform int u_shading;              // 0 unlit, 1 headlight
uniform vec3 u_eye;
uniform float u_ambient;  // headlight lighting as the rt layer shades (rt/shading.hpp)
uniform float u_diffuse;

layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_id;

// Level l at the fragment: bilinear (or nearest) inside level l's own region.
vec4 sample_level(int l) {
    vec2 t = v_ts / exp2(float(l)) + v_td;
    vec2 size = u_level_size[l];  // constant-size uniform array: ordinary indexing is fine
    if (u_filter == 0) {
        ivec2 texel = ivec2(clamp(floor(t), vec2(0.0), size - 1.0));
        return texelFetch(u_atlas, ivec3(texel, l), 0);
    }
    t = clamp(t, vec2(0.5), size - 0.5);
    return textureLod(u_atlas, vec3(t / u_layer_size, float(l)), 0.0);
}

void main() {
    // Derivatives first, in uniform control flow.
    vec2 dx = dFdx(v_ts);
    vec2 dy = dFdy(v_ts);
    int coarsest = min(u_num_levels - 1, int(v_max_level));
    vec4 color;
    if (u_filter == 2) {
        float lambda = log2(max(max(length(dx), length(dy)), 1e-30));
        lambda = clamp(lambda, 0.0, float(coarsest));
        int l0 = int(floor(lambda));
        int l1 = min(l0 + 1, coarsest);
        float w = lambda - float(l0);
        color = mix(sample_level(l0), sample_level(l1), w);
    } else {
        color = sample_level(min(u_level, coarsest));
    }
    if (u_shading == 1) {
        vec3 n = normalize(v_normal);
        vec3 l = normalize(u_eye - v_position);
        color.rgb *= u_ambient + u_diffuse * abs(dot(n, l));
    }
    o_color = color;
    o_id = vec4(float(v_face_sub.x + 1u), float(v_face_sub.y), v_face_uv);
}
