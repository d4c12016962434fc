# The rt layer: Embree 3 reference renders, displacement and the crack test
# (docs/design.md sections 9 and 10). Depends on core and subdiv; Embree and TBB stay private.
meshcolors_add_layer(rt
    SOURCES
        crack_check.cpp
        displacement.cpp
        grid_points.cpp
        render.cpp
        scene.cpp
        shading.cpp
        texture.cpp
    PUBLIC_DEPENDS meshcolors::core meshcolors::subdiv
    PRIVATE_DEPENDS embree TBB::tbb)
