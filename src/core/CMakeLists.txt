meshcolors_add_layer(core
    SOURCES
        atomic_file.cpp
        cage.cpp
        color_buffer.cpp
        error.cpp
        evaluate.cpp
        file_format.cpp
        fill.cpp
        half.cpp
        layout.cpp
        mesh_colors.cpp
        mipmap.cpp
        resample.cpp
        topology.cpp
        view.cpp
        wrap.cpp
    PUBLIC_DEPENDS glm::glm)
