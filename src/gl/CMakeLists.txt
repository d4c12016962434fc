# The gl layer (docs/design.md sections 8-9): headless EGL, the GLSL of shaders/, the render
# mesh and GPU renders. The shaders are compiled into the library as strings
# (embed_shaders.cmake writes shader_sources.cpp at build time), so an installed library
# needs no path to find them; the .vert/.frag files stay the single source.
file(GLOB _mc_shader_files CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag)
set(_mc_shader_cpp ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
add_custom_command(
    OUTPUT ${_mc_shader_cpp}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_mc_shader_cpp} "-DSHADERS=${_mc_shader_files}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
    DEPENDS ${_mc_shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
    COMMENT "Embedding shaders/ into the gl layer"
    VERBATIM)

meshcolors_add_layer(gl
    SOURCES
        camera.cpp
        context.cpp
        renderer.cpp
        shader.cpp
        tessellation.cpp
        ${_mc_shader_cpp}
    PUBLIC_DEPENDS meshcolors::core meshcolors::atlas meshcolors::subdiv
    PRIVATE_DEPENDS OpenGL::EGL OpenGL::OpenGL TBB::tbb)
target_include_directories(meshcolors_gl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
