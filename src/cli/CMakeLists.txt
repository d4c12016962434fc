# The `meshcolors` command (docs/design.md, "Layers": the cli layer may use every layer).
# Install rules live with the packaging (cmake/MeshcolorsInstall.cmake).
add_executable(meshcolors
    main.cpp
    args.cpp
    json.cpp
    shared_options.cpp
    info.cpp
    new.cpp
    sample.cpp
    bake.cpp
    unbake.cpp
    progress.cpp
    render.cpp
    crackcheck.cpp
    rt_inputs.cpp
    pack.cpp
    render_gl.cpp
    edit.cpp
    paint.cpp
    export.cpp
    transfer.cpp
    usd_tool.cpp
    batch.cpp)
target_link_libraries(meshcolors PRIVATE meshcolors::core meshcolors::io meshcolors::subdiv
                      meshcolors::bake meshcolors::rt meshcolors::atlas meshcolors::gl
                      meshcolors::exchange meshcolors::transfer meshcolors::nurbs)
target_compile_options(meshcolors PRIVATE ${MESHCOLORS_WARNINGS})
target_compile_definitions(meshcolors PRIVATE MESHCOLORS_VERSION="${PROJECT_VERSION}")
# A stable place for the command, whatever the generator: build/bin/meshcolors (README,
# docs/, scripts/main.sh and the docs test all use it).
set_target_properties(meshcolors PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
