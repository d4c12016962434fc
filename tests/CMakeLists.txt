find_package(GTest REQUIRED)

# meshcolors_add_test_binary(LAYER LIBS...): one GoogleTest binary per layer, built from
# tests/<layer>/*_test.cpp and the layer's test-only support sources (every other .cpp in
# tests/<layer>/: fixtures, measurements), each test registered with CTest and labelled
# with the layer.
function(meshcolors_add_test_binary layer)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
    if(NOT sources)
        return()
    endif()
    set(target ${layer}_tests)
    file(GLOB extra CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
    list(FILTER extra EXCLUDE REGEX "_test\\.cpp$")
    add_executable(${target} ${sources} ${extra} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_data.cpp)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    target_compile_options(${target} PRIVATE ${MESHCOLORS_WARNINGS})
    target_compile_definitions(${target} PRIVATE
        MESHCOLORS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
        MESHCOLORS_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${target} PROPERTIES LABELS ${layer} DISCOVERY_TIMEOUT 60)
endfunction()

include(GoogleTest)
# The core tests load the bundled cages through io (test-only dependency).
meshcolors_add_test_binary(core meshcolors::core meshcolors::io TBB::tbb)
meshcolors_add_test_binary(io meshcolors::io)
# The nurbs tests compare uniform B-splines with OpenSubdiv's Catmull-Clark limit (subdiv,
# test-only).
meshcolors_add_test_binary(nurbs meshcolors::nurbs meshcolors::subdiv TBB::tbb)
meshcolors_add_test_binary(subdiv meshcolors::subdiv meshcolors::nurbs meshcolors::io OpenSubdiv::osdCPU
                           TBB::tbb)
meshcolors_add_test_binary(atlas meshcolors::atlas meshcolors::io TBB::tbb)
# bake also links OpenImageIO: a test compares with scalar TextureSystem lookups.
meshcolors_add_test_binary(bake meshcolors::bake meshcolors::io meshcolors::subdiv TBB::tbb
                           OpenImageIO::OpenImageIO)
meshcolors_add_test_binary(rt meshcolors::rt meshcolors::io meshcolors::subdiv)
# gl also links rt and bake: the anisotropic test compares with a supersampled Embree
# reference (bake::psnr).
meshcolors_add_test_binary(gl meshcolors::gl meshcolors::rt meshcolors::bake meshcolors::io
    meshcolors::subdiv meshcolors::atlas)
# The exchange tests read exported assets back with their own OBJ reader, OpenImageIO (io)
# and tinygltf.
meshcolors_add_test_binary(exchange meshcolors::exchange meshcolors::io meshcolors::subdiv
                           meshcolors::atlas TinyGLTF::TinyGLTF TBB::tbb)
meshcolors_add_test_binary(transfer meshcolors::transfer meshcolors::io meshcolors::subdiv TBB::tbb)
# The cad tests use OpenCASCADE itself as the independent reference (evaluation, writers).
if(TARGET meshcolors_cad)
    meshcolors_add_test_binary(cad meshcolors::cad meshcolors::io meshcolors::nurbs
                               meshcolors::subdiv meshcolors::gl meshcolors::rt
                               ${MESHCOLORS_OCCT_TEST_LIBRARIES} TBB::tbb)
    # The nurbs tests' models (random patches, exact primitives) serve here too.
    target_sources(cad_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/nurbs/models.cpp)
    target_include_directories(cad_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/nurbs)
    if(TARGET cad_tests AND MESHCOLORS_BUILD_CLI)
        target_compile_definitions(cad_tests PRIVATE MESHCOLORS_CLI_PATH="$<TARGET_FILE:meshcolors>")
        add_dependencies(cad_tests meshcolors)
    endif()
endif()
if(MESHCOLORS_BUILD_CLI)
    add_subdirectory(cli)
    add_subdirectory(docs)
    if(MESHCOLORS_PYTHON)
        add_subdirectory(python)
    endif()
endif()
add_subdirectory(fuzz)
add_subdirectory(package)
