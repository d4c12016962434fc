# The atlas layer: mesh color textures (docs/design.md section 8, docs/atlas.md). Core only:
# images are written by callers (meshcolors::io).
meshcolors_add_layer(atlas
    SOURCES
        block_geometry.cpp
        coordinates.cpp
        levels.cpp
        packer.cpp
        sampler.cpp
        shelves.cpp
        strips.cpp
        triangle_pairs.cpp
    PUBLIC_DEPENDS meshcolors::core)
