# Google Benchmark programs: every bench/*_bench.cpp becomes its own executable
# (build/bench/<name>_bench). Run one with e.g.
#   build/bench/layout_bench --benchmark_min_time=1
# Benchmarks are never CTest tests: timings are reported, not asserted (STYLE.md).
# A file without its own main() (BENCHMARK_MAIN) gets benchmark::benchmark_main.
find_package(benchmark CONFIG QUIET)
if(NOT benchmark_FOUND)
    message(STATUS "meshcolors: Google Benchmark not found (libbenchmark-dev); bench/ skipped")
    return()
endif()

file(GLOB _mc_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
# Benchmarks may exercise any layer; the list is complete here (src/ comes first).
get_property(_mc_bench_layers GLOBAL PROPERTY MESHCOLORS_LAYERS)
foreach(_source IN LISTS _mc_bench_sources)
    get_filename_component(_name "${_source}" NAME_WE)
    add_executable(${_name} "${_source}")
    target_link_libraries(${_name} PRIVATE ${_mc_bench_layers} benchmark::benchmark)
    file(STRINGS "${_source}" _has_main REGEX "BENCHMARK_MAIN|int[ \t]+main[ \t]*\\(")
    if(NOT _has_main)
        target_link_libraries(${_name} PRIVATE benchmark::benchmark_main)
    endif()
    target_compile_options(${_name} PRIVATE ${MESHCOLORS_WARNINGS})
    target_compile_definitions(${_name} PRIVATE MESHCOLORS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()

# nurbs_bench also times OpenCASCADE's evaluation of the same points (the cad component's
# reference; tests/cad/occt_patch.cpp converts the patches).
if(TARGET nurbs_bench AND TARGET meshcolors_cad)
    target_sources(nurbs_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/cad/occt_patch.cpp)
    target_include_directories(nurbs_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/cad)
    target_link_libraries(nurbs_bench PRIVATE ${MESHCOLORS_OCCT_TEST_LIBRARIES} TBB::tbb)
    target_compile_definitions(nurbs_bench PRIVATE MESHCOLORS_BENCH_OCCT=1)
endif()

# bake_bench times OpenImageIO's lookups alone beside the bake, on TBB like the bake.
if(TARGET bake_bench)
    target_link_libraries(bake_bench PRIVATE OpenImageIO::OpenImageIO TBB::tbb)
endif()
