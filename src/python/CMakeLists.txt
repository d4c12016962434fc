# The Python module meshcolors._meshcolors (nanobind), a layer on top of every other one
# (docs/design.md, "18. The Python package"). The module, the pure-Python part of the package
# (python/meshcolors/) and the type stubs are assembled in ${PROJECT_BINARY_DIR}/python/meshcolors,
# so that PYTHONPATH=${PROJECT_BINARY_DIR}/python imports the package straight from the build
# tree (the pytest suite does). `python3 -m pip install .` builds the same directory through
# scikit-build-core (pyproject.toml) and installs it.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
# The interpreter the module is built for, for the pytest suite (tests/python).
set(MESHCOLORS_PYTHON_EXECUTABLE "${Python_EXECUTABLE}" CACHE INTERNAL "")
if(NOT nanobind_DIR)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                    OUTPUT_VARIABLE nanobind_DIR OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE nanobind_found)
    if(NOT nanobind_found EQUAL 0)
        message(FATAL_ERROR "MESHCOLORS_PYTHON needs nanobind for ${Python_EXECUTABLE}: "
                            "python3 -m pip install nanobind (scripts/setup.sh does)")
    endif()
endif()
find_package(nanobind CONFIG REQUIRED)

set(package_dir ${PROJECT_BINARY_DIR}/python/meshcolors)
nanobind_add_module(_meshcolors NB_STATIC
    module.cpp
    convert.cpp
    cage.cpp
    mesh_colors.cpp
    surface.cpp
    workflows.cpp
    edit.cpp
    usd_support.cpp)
target_link_libraries(_meshcolors PRIVATE meshcolors::core meshcolors::io meshcolors::subdiv
                      meshcolors::bake meshcolors::rt meshcolors::atlas meshcolors::gl
                      meshcolors::exchange meshcolors::transfer TBB::tbb)
target_compile_options(_meshcolors PRIVATE ${MESHCOLORS_WARNINGS})
target_compile_definitions(_meshcolors PRIVATE MESHCOLORS_VERSION="${PROJECT_VERSION}")
set_target_properties(_meshcolors PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python files beside the module (copied on every build: they are small).
file(GLOB python_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/meshcolors/*.py
     ${PROJECT_SOURCE_DIR}/python/meshcolors/py.typed)
set(copied)
foreach(source ${python_sources})
    get_filename_component(name ${source} NAME)
    add_custom_command(OUTPUT ${package_dir}/${name}
                       COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
                       DEPENDS ${source} VERBATIM)
    list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(meshcolors_python_files ALL DEPENDS ${copied})

# Type stubs from the compiled module (nanobind's stubgen imports it at build time).
nanobind_add_stub(_meshcolors_stub
    MODULE meshcolors._meshcolors
    OUTPUT ${package_dir}/_meshcolors.pyi
    PYTHON_PATH ${PROJECT_BINARY_DIR}/python
    DEPENDS _meshcolors meshcolors_python_files)

if(SKBUILD)
    install(TARGETS _meshcolors LIBRARY DESTINATION meshcolors)
    # io's OpenImageIO module, loaded on first use from beside the module holding io.
    install(TARGETS meshcolors_oiio LIBRARY DESTINATION meshcolors)
    install(FILES ${package_dir}/_meshcolors.pyi DESTINATION meshcolors)
endif()
