#version 450 core
// Render-mesh vertex shader shared by every meshcolors program (mesh color textures, 2D
// textures, ID pass). Attribute locations follow meshcolors::RenderVertex.

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_ts;         // 4D mesh color texture coordinate, scaling part
layout(location = 3) in vec2 a_td;         // and constant part: texel = ts / 2^l + td
layout(location = 4) in vec2 a_uv;         // face-varying UV for 2D textures
layout(location = 5) in vec2 a_face_uv;    // face point (u, v)
layout(location = 6) in uvec2 a_face_sub;  // face point (face, sub)
layout(location = 7) in float a_max_level; // coarsest level of the vertex's atlas block
layout(location = 8) in vec2 a_block_origin;      // RenderVertex: where anisotropic
layout(location = 9) in float a_block_resolution;  // samples may go (ts box, open sides,
layout(location = 10) in float a_open_sides;       // lone triangles' (u, v) domain)
layout(location = 11) in float a_lone_triangle;

uniform mat4 u_view;
uniform mat4 u_projection;

out vec3 v_position;  // world space
out vec3 v_normal;
out vec2 v_ts;
out vec2 v_td;
out vec2 v_uv;
out vec2 v_face_uv;
flat out uvec2 v_face_sub;
flat out float v_max_level;
flat out vec4 v_block;  // origin, resolution, open sides
flat out float v_lone_triangle;

void main() {
    v_position = a_position;
    v_normal = a_normal;
    v_ts = a_ts;
    v_td = a_td;
    v_uv = a_uv;
    v_face_uv = a_face_uv;
    v_face_sub = a_face_sub;
    v_max_level = a_max_level;
    v_block = vec4(a_block_origin, a_block_resolution, a_open_sides);
    v_lone_triangle = a_lone_triangle;
    gl_Position = u_projection * u_view * vec4(a_position, 1.0);
}
