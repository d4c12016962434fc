# Install rules and the exported CMake package (included last by the top-level
# CMakeLists.txt, when MESHCOLORS_INSTALL is ON, so every layer has been declared).
#
#   cmake --install build --prefix /opt/meshcolors
#
# installs
#   include/meshcolors/<layer>/...            public headers of every built layer
#   lib/libmeshcolors_<layer>.{a,so}          the layer libraries
#   lib/meshcolors/libmeshcolors_oiio.so      io's OpenImageIO module, loaded on first use
#   bin/meshcolors                            the command-line tool (when built)
#   lib/cmake/meshcolors/                     meshcolorsConfig.cmake and friends
#
# and a consumer then writes
#   find_package(meshcolors 0.1 REQUIRED [COMPONENTS core io ...])
#   target_link_libraries(app PRIVATE meshcolors::core meshcolors::io)
# Only the dependencies of the requested components (all installed layers when none are
# named) are looked for, so a plugin that links meshcolors::core needs nothing but GLM.
include(CMakePackageConfigHelpers)

set(MESHCOLORS_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/meshcolors" CACHE STRING
    "Where meshcolorsConfig.cmake goes, relative to the install prefix")
mark_as_advanced(MESHCOLORS_INSTALL_CMAKEDIR)

get_property(_mc_layer_targets GLOBAL PROPERTY MESHCOLORS_LAYERS)

# Layer names (core, io, ...) and, for each, the other layers it links: the installed
# config needs them to find the dependencies of a requested component and of the layers
# under it.
set(_mc_installed_layers "")
set(_mc_library_targets "")
set(MESHCOLORS_CONFIG_LAYER_DEPENDS "")
foreach(_target IN LISTS _mc_layer_targets)
    get_target_property(_type ${_target} TYPE)
    if(NOT _type MATCHES "^(STATIC|SHARED|MODULE|OBJECT|INTERFACE)_LIBRARY$")
        continue()
    endif()
    get_target_property(_layer ${_target} EXPORT_NAME)
    list(APPEND _mc_installed_layers ${_layer})
    list(APPEND _mc_library_targets ${_target})

    set(_links "")
    foreach(_prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
        get_target_property(_libs ${_target} ${_prop})
        if(_libs)
            list(APPEND _links ${_libs})
        endif()
    endforeach()
    set(_uses "")
    foreach(_lib IN LISTS _links)
        if(_lib MATCHES "meshcolors(::|_)([A-Za-z0-9]+)" AND NOT CMAKE_MATCH_2 STREQUAL _layer)
            list(APPEND _uses ${CMAKE_MATCH_2})
        endif()
    endforeach()
    list(REMOVE_DUPLICATES _uses)
    string(APPEND MESHCOLORS_CONFIG_LAYER_DEPENDS
           "set(_meshcolors_layer_uses_${_layer} \"${_uses}\")\n")

    # Public headers of this layer.
    if(IS_DIRECTORY "${PROJECT_SOURCE_DIR}/include/meshcolors/${_layer}")
        install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/meshcolors/${_layer}"
                DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/meshcolors"
                COMPONENT development
                FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.inl")
    endif()
endforeach()
set(MESHCOLORS_CONFIG_LAYERS "${_mc_installed_layers}")

# Headers directly under include/meshcolors/ (umbrella or version headers), if any.
file(GLOB _mc_top_headers "${PROJECT_SOURCE_DIR}/include/meshcolors/*.hpp"
                          "${PROJECT_SOURCE_DIR}/include/meshcolors/*.h")
if(_mc_top_headers)
    install(FILES ${_mc_top_headers} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/meshcolors"
            COMPONENT development)
endif()

install(TARGETS ${_mc_library_targets}
        EXPORT meshcolorsTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT development
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT runtime
                NAMELINK_COMPONENT development
        RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT runtime)

# io's OpenImageIO module (src/io/CMakeLists.txt), where io looks for it in an install.
if(TARGET meshcolors_oiio)
    install(TARGETS meshcolors_oiio
            LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/meshcolors" COMPONENT runtime)
endif()

if(TARGET meshcolors)
    # With BUILD_SHARED_LIBS the installed tool finds its layer libraries beside it.
    file(RELATIVE_PATH _mc_bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
    set_target_properties(meshcolors PROPERTIES INSTALL_RPATH "$ORIGIN/${_mc_bin_to_lib}")
    install(TARGETS meshcolors RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT runtime)
endif()

install(EXPORT meshcolorsTargets
        NAMESPACE meshcolors::
        FILE meshcolorsTargets.cmake
        DESTINATION "${MESHCOLORS_INSTALL_CMAKEDIR}"
        COMPONENT development)

configure_package_config_file(
    "${CMAKE_CURRENT_LIST_DIR}/meshcolorsConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/cmake/meshcolorsConfig.cmake"
    INSTALL_DESTINATION "${MESHCOLORS_INSTALL_CMAKEDIR}")
write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/cmake/meshcolorsConfigVersion.cmake"
    VERSION "${PROJECT_VERSION}"
    COMPATIBILITY SameMajorVersion)
install(FILES
            "${PROJECT_BINARY_DIR}/cmake/meshcolorsConfig.cmake"
            "${PROJECT_BINARY_DIR}/cmake/meshcolorsConfigVersion.cmake"
            # The Debian 12 workarounds, shared with the build (see their comments).
            "${CMAKE_CURRENT_LIST_DIR}/MeshcolorsDependencies.cmake"
            "${CMAKE_CURRENT_LIST_DIR}/FindOpenSubdiv.cmake"
        DESTINATION "${MESHCOLORS_INSTALL_CMAKEDIR}"
        COMPONENT development)

unset(_mc_layer_targets)
unset(_mc_library_targets)
unset(_mc_installed_layers)
unset(_mc_top_headers)
