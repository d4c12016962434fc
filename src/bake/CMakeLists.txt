meshcolors_add_layer(bake
    SOURCES
        uv_map.cpp
        bake.cpp
        unbake.cpp
        resolution.cpp
    PUBLIC_DEPENDS meshcolors::core meshcolors::io meshcolors::subdiv
    PRIVATE_DEPENDS TBB::tbb)
