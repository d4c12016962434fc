meshcolors_add_layer(core
    SOURCES
        atomic_file.cpp
        cage.cpp
        edit.cpp
        edit_ops.cpp
        color_buffer.cpp
        error.cpp
        evaluate.cpp
        file_format.cpp
        fill.cpp
        half.cpp
        layout.cpp
        memory.cpp
        mesh_colors.cpp
        mipmap.cpp
        paint.cpp
        point_index.cpp
        resample.cpp
        texture_filter.cpp
        topology.cpp
        view.cpp
        wrap.cpp
    PUBLIC_DEPENDS glm::glm
    PRIVATE_DEPENDS TBB::tbb)
