# meshcolors_add_layer(NAME SOURCES ... DEPENDS ...): one library target per layer of
# docs/design.md section 11, named meshcolors_<layer>, aliased meshcolors::<layer>, exported as
# meshcolors::<layer>. Public headers live in include/meshcolors/<layer>/.
set(MESHCOLORS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MESHCOLORS_WERROR)
    list(APPEND MESHCOLORS_WARNINGS -Werror)
endif()

set_property(GLOBAL PROPERTY MESHCOLORS_LAYERS "")

function(meshcolors_add_layer name)
    cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
    set(target meshcolors_${name})
    add_library(${target} ${ARG_SOURCES})
    add_library(meshcolors::${name} ALIAS ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME meshcolors_${name})
    target_include_directories(${target} PUBLIC
        $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_compile_features(${target} PUBLIC cxx_std_17)
    target_compile_options(${target} PRIVATE ${MESHCOLORS_WARNINGS})
    # Bit-identical evaluation on shared edges must not depend on the compiler fusing a*b+c.
    target_compile_options(${target} PRIVATE -ffp-contract=off)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
    set_property(GLOBAL APPEND PROPERTY MESHCOLORS_LAYERS ${target})
endfunction()
