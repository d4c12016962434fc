# The exchange layer (docs/atlas.md, "Exporting"; docs/design.md, "Layers"): mesh colors as
# standard assets (OBJ + MTL + PNG, glTF binary). It uses the atlas for the texture, io for
# images and OBJ text, subdiv and the gl layer's CPU tessellation for the glTF render mesh,
# and Debian's shared tinygltf library (which keeps its JSON and stb dependencies inside).
meshcolors_add_layer(exchange
    SOURCES
        asset.cpp
        gltf_export.cpp
        obj_export.cpp
    PUBLIC_DEPENDS meshcolors::core meshcolors::atlas meshcolors::subdiv
    PRIVATE_DEPENDS meshcolors::io meshcolors::gl TinyGLTF::TinyGLTF TBB::tbb)
