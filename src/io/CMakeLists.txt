meshcolors_add_layer(io
    SOURCES
        image.cpp
        image_backend.cpp
        mesh_file.cpp
        obj.cpp
        openmesh_reader.cpp
    PUBLIC_DEPENDS meshcolors::core meshcolors::nurbs
    PRIVATE_DEPENDS OpenMeshCore ${CMAKE_DL_LIBS})
# STEP and IGES: read_cage hands them to the cad component (io/cad.hpp) when it is built.
if(TARGET meshcolors_cad)
    target_link_libraries(meshcolors_io PRIVATE meshcolors::cad)
    target_compile_definitions(meshcolors_io PRIVATE MESHCOLORS_HAVE_CAD=1)
endif()

# OpenImageIO (~260 shared libraries, ~130 MB of start-up) lives in a module that io loads
# the first time an image or a bake texture needs it (io/detail/image_backend.hpp): build/bin
# beside the CLI, lib/meshcolors in an install. It links no meshcolors library.
add_library(meshcolors_oiio MODULE oiio/oiio_backend.cpp)
target_include_directories(meshcolors_oiio PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_features(meshcolors_oiio PRIVATE cxx_std_17)
target_compile_options(meshcolors_oiio PRIVATE ${MESHCOLORS_WARNINGS})
target_link_libraries(meshcolors_oiio PRIVATE OpenImageIO::OpenImageIO TBB::tbb)
set_target_properties(meshcolors_oiio PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(meshcolors_io meshcolors_oiio)
target_compile_definitions(meshcolors_io PRIVATE
    MESHCOLORS_OIIO_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/meshcolors"
    MESHCOLORS_OIIO_BUILD_PATH="$<TARGET_FILE:meshcolors_oiio>")
