# The transfer layer: colors from an old colored cage onto a new cage, through the closest
# point on the old surface (Embree point queries seed it, the limit surface refines it).
# Depends on core and subdiv; Embree and TBB stay private.
meshcolors_add_layer(transfer
    SOURCES
        closest_point.cpp
        transfer.cpp
    PUBLIC_DEPENDS meshcolors::core meshcolors::subdiv
    PRIVATE_DEPENDS embree TBB::tbb)
