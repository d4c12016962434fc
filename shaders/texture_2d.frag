#version 450 core
// An ordinary UV-mapped 2D texture, for comparison with mesh color textures: the sampler's
// own filtering (nearest, bilinear, or trilinear over glGenerateMipmap's levels, anisotropic
// when the renderer sets GL_TEXTURE_MAX_ANISOTROPY) decides.

in vec3 v_position;
in vec3 v_normal;
in vec2 v_ts;
in vec2 v_td;
in vec2 v_uv;
in vec2 v_face_uv;
flat in uvec2 v_face_sub;
flat in float v_max_level;
flat in vec4 v_block;
flat in float v_lone_triangle;

uniform sampler2D u_texture;
uniform int u_filter;   // 0 nearest, 1 bilinear (level u_level), 2 trilinear
uniform int u_level;
uniform int u_shading;  // 0 unlit, 1 headlight
uniform vec3 u_eye;
uniform float u_ambient;  // headlight lighting as the rt layer shades (rt/shading.hpp)
uniform float u_diffuse;

layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_id;

void main() {
    vec4 color = u_filter == 2 ? texture(u_texture, v_uv)
                               : textureLod(u_texture, v_uv, float(u_level));
    if (u_shading == 1) {
        vec3 n = normalize(v_normal);
        vec3 l = normalize(u_eye - v_position);
        color.rgb *= u_ambient + u_diffuse * abs(dot(n, l));
    }
    o_color = color;
    o_id = vec4(float(v_face_sub.x + 1u), float(v_face_sub.y), v_face_uv);
}
