# The atlas layer: mesh color textures (docs/design.md section 8, docs/atlas.md). Core, and
# io (above it) for the atlas directory's images and cage (atlas_file.cpp); TBB fills levels.
meshcolors_add_layer(atlas
    SOURCES
        atlas_file.cpp
        block_geometry.cpp
        coordinates.cpp
        levels.cpp
        packer.cpp
        sampler.cpp
        shelves.cpp
        strips.cpp
        triangle_pairs.cpp
    PUBLIC_DEPENDS meshcolors::core
    PRIVATE_DEPENDS meshcolors::io TBB::tbb)
