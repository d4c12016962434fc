# Finds every third-party dependency of meshcolors (docs/design.md section 12) and papers over the
# known Debian 12 packaging problems. Included by the top-level CMakeLists.txt and, in a
# reduced form, by the installed meshcolorsConfig.cmake.
#
# Targets after inclusion:
#   glm::glm TBB::tbb             core (TBB private: parallel loops)
#   TBB::tbb                      nurbs (private: batch evaluation)
#   OpenMeshCore                  io
#   OpenImageIO::OpenImageIO      io
#   OpenSubdiv::osdCPU            subdiv
#   TBB::tbb                      also subdiv, atlas, rt, transfer, gl
#   embree                        rt, transfer
#   OpenGL::EGL OpenGL::OpenGL    gl
#   TinyGLTF::TinyGLTF            exchange (Debian's shared libtinygltf)
#   TKernel ... TKSTEP TKIGES     cad (OpenCASCADE 7.6; MESHCOLORS_OCCT_READ_LIBRARIES lists
#                                 what read_cad links, MESHCOLORS_OCCT_TEST_LIBRARIES what
#                                 the cad tests add: primitives and the STEP/IGES writers)
#   GTest::gtest benchmark::benchmark   tests / benchmarks (only when enabled)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_LIST_DIR}")

# Inside the installed meshcolorsConfig.cmake (MESHCOLORS_FIND_AS_DEPENDENCY set) a missing
# dependency must make find_package(meshcolors) fail cleanly (honouring QUIET and REQUIRED),
# not stop the consumer's configure: find_dependency does that. A macro, so that
# find_dependency's return() leaves this file.
macro(meshcolors_find_package)
    if(MESHCOLORS_FIND_AS_DEPENDENCY)
        include(CMakeFindDependencyMacro)
        find_dependency(${ARGN})
    else()
        find_package(${ARGN} REQUIRED)
    endif()
endmacro()

meshcolors_find_package(glm CONFIG)
if(NOT TARGET glm::glm AND TARGET glm)
    add_library(glm::glm ALIAS glm)
endif()
# Every layer's parallel loops (core's included) run on TBB.
meshcolors_find_package(TBB CONFIG)

if(MESHCOLORS_NEED_IO)
    # OpenMesh ships no version file, so find_package(OpenMesh 9.0) fails: ask without one
    # and check the version variable ourselves.
    meshcolors_find_package(OpenMesh CONFIG)
    if(DEFINED OpenMesh_VERSION AND OpenMesh_VERSION VERSION_LESS 9.0)
        message(FATAL_ERROR "meshcolors needs OpenMesh 9.0 or newer, found ${OpenMesh_VERSION}")
    endif()

    meshcolors_find_package(OpenImageIO 2.4 CONFIG)
    # Debian's OpenImageIO target lists /usr/include/opencv4 even without libopencv-dev:
    # keep only the include directories that exist.
    foreach(_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
        if(TARGET ${_oiio_target})
            foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
                get_target_property(_dirs ${_oiio_target} ${_prop})
                if(_dirs)
                    set(_kept "")
                    foreach(_dir IN LISTS _dirs)
                        if(EXISTS "${_dir}")
                            list(APPEND _kept "${_dir}")
                        endif()
                    endforeach()
                    set_target_properties(${_oiio_target} PROPERTIES ${_prop} "${_kept}")
                endif()
            endforeach()
        endif()
    endforeach()
endif()

if(MESHCOLORS_NEED_NURBS)
    meshcolors_find_package(TBB CONFIG)
endif()

if(MESHCOLORS_NEED_SUBDIV)
    meshcolors_find_package(OpenSubdiv 3.5 MODULE)
    meshcolors_find_package(TBB CONFIG)
endif()

if(MESHCOLORS_NEED_ATLAS)
    meshcolors_find_package(TBB CONFIG)
endif()

if(MESHCOLORS_NEED_RT)
    meshcolors_find_package(embree 3.13 CONFIG)
    meshcolors_find_package(TBB CONFIG)
endif()

if(MESHCOLORS_NEED_TRANSFER)
    meshcolors_find_package(embree 3.13 CONFIG)
    meshcolors_find_package(TBB CONFIG)
endif()

if(MESHCOLORS_NEED_GL)
    meshcolors_find_package(OpenGL MODULE COMPONENTS OpenGL EGL)
    meshcolors_find_package(TBB CONFIG)
endif()

if(MESHCOLORS_NEED_EXCHANGE)
    # Debian ships tinygltf as a shared library with a CMake config (README.Debian): no
    # TINYGLTF_IMPLEMENTATION, no nlohmann-json or stb headers needed here.
    meshcolors_find_package(TinyGLTF 2.7 CONFIG)
endif()

if(MESHCOLORS_NEED_CAD)
    # Debian's OpenCASCADE 7.6 config has an ExactVersion version file: find_package(
    # OpenCASCADE 7.6) rejects 7.6.3. Ask without a version and check it ourselves.
    meshcolors_find_package(OpenCASCADE CONFIG)
    if(DEFINED OpenCASCADE_VERSION AND OpenCASCADE_VERSION VERSION_LESS 7.6)
        message(FATAL_ERROR "meshcolors' cad component needs OpenCASCADE 7.6 or newer, "
                            "found ${OpenCASCADE_VERSION}")
    endif()
    # Its imported targets (TKernel, ...) carry no include directory: add
    # OpenCASCADE_INCLUDE_DIR to TKernel, which every other toolkit links.
    if(TARGET TKernel AND OpenCASCADE_INCLUDE_DIR)
        get_target_property(_occt_dirs TKernel INTERFACE_INCLUDE_DIRECTORIES)
        if(NOT _occt_dirs)
            set_target_properties(TKernel PROPERTIES
                                  INTERFACE_INCLUDE_DIRECTORIES "${OpenCASCADE_INCLUDE_DIR}")
        endif()
        unset(_occt_dirs)
    endif()
    set(MESHCOLORS_OCCT_READ_LIBRARIES TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo
        TKTopAlgo TKShHealing TKMesh TKXSBase TKSTEP TKIGES)
    set(MESHCOLORS_OCCT_TEST_LIBRARIES ${MESHCOLORS_OCCT_READ_LIBRARIES} TKPrim)
endif()
